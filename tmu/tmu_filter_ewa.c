/*
 * tmu_filter_ewa.c — Heckbert's elliptical weighted average (docs/math.md 4)
 * and the ideal reference.
 *
 * At level k the Jacobian is scaled to that level's texels, Heckbert's
 * minimum-radius fix adds 1 to A and C, and every texel whose centre lies
 * inside the conic (Q < F) is read with weight exp(-2 Q/F) (a Gaussian of
 * sigma 0.5 pixel truncated at 1 pixel); the weights are normalised. The
 * texels of each row are bounded by solving the conic for U (exact: every
 * texel is still tested with Q < F), so a thin diagonal ellipse costs its
 * area, not its bounding box. Only texels inside are read (Mesa does the
 * same); docs/decisions.md.
 */
#include <math.h>
#include <pthread.h>

#include "tmu_filters.h"

#define TABLE_SIZE 1024

static float weight_table[TABLE_SIZE];
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static void build_table(void)
{
	for (int i = 0; i < TABLE_SIZE; i++)
		weight_table[i] = (float)exp(-2.0 * i / (TABLE_SIZE - 1));
}

double tmu_ewa_weight(double q, enum tmu_ewa_weights kind)
{
	if (kind == TMU_EWA_WEIGHTS_EXACT)
		return exp(-2.0 * q);
	pthread_once(&table_once, build_table);
	int i = (int)(q * (TABLE_SIZE - 1));
	if (i < 0)
		i = 0;
	if (i > TABLE_SIZE - 1)
		i = TABLE_SIZE - 1;
	return weight_table[i];
}

/* Brings a texel-space centre coordinate into a range where int64 texel
 * indices around it are exact: repeat and mirrored repeat are periodic in
 * 2n, so the reduction changes nothing; clamp-to-edge only needs the centre
 * to stay beyond the same edge. */
static double reduce_centre(double c, uint32_t n, enum tmu_wrap mode)
{
	const double limit = 1e12;
	if (!(fabs(c) < limit)) {
		if (mode == TMU_WRAP_CLAMP || !isfinite(c))
			return c < 0 ? -limit : limit;
		return fmod(c, 2.0 * n);
	}
	return c;
}

struct conic {
	double A, B, C, F;
	double uc, vc;
};

static void level_conic(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			unsigned k, double s, double t, struct conic *q)
{
	const struct tmu_texture *tex = ctx->tex;
	const struct tmu_level *l = &tex->level[k];
	double sx = (double)l->width / tex->width, sy = (double)l->height / tex->height;
	double ux = fp->ux * sx, uy = fp->uy * sx, vx = fp->vx * sy, vy = fp->vy * sy;
	q->A = vx * vx + vy * vy + 1.0;
	q->B = -2.0 * (ux * vx + uy * vy);
	q->C = ux * ux + uy * uy + 1.0;
	q->F = q->A * q->C - q->B * q->B / 4.0;
	q->uc = reduce_centre(s * l->width - 0.5, l->width, ctx->smp->wrap_s);
	q->vc = reduce_centre(t * l->height - 0.5, l->height, ctx->smp->wrap_t);
}

/* Texels of the bounding box, an upper bound of the texels read. */
static double box_texels(const struct conic *q)
{
	return (2.0 * sqrt(q->C) + 2.0) * (2.0 * sqrt(q->A) + 2.0);
}

/* One level's EWA, normalised to `total`; falls back to bilinear if no
 * texel lies inside (cannot happen with the +1 fix, kept as a guard). */
static void ewa_level(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
		      unsigned k, double s, double t, double total,
		      enum tmu_ewa_weights kind, struct tmu_plan *plan)
{
	const struct tmu_level *l = &ctx->tex->level[k];
	struct conic q;
	level_conic(ctx, fp, k, s, t, &q);
	if (box_texels(&q) > TMU_EWA_HARD_CAP) {
		/* Even the coarsest level's ellipse covers the texture thousands of
		 * times over: its average is the level's texel (apply_cap has moved
		 * k to the coarsest level and counted the hit). */
		tmu_plan_bilinear(plan, ctx->tex, ctx->smp, k, s, t, (float)total, 0);
		return;
	}
	uint32_t first = plan->n_taps;
	double sum = 0.0, inv_f = 1.0 / q.F, ra = sqrt(q.A);
	int64_t v0 = (int64_t)floor(q.vc - ra), v1 = (int64_t)ceil(q.vc + ra);
	for (int64_t v = v0; v <= v1; v++) {
		double V = (double)v - q.vc;
		/* A U^2 + (B V) U + (C V^2 - F) < 0 */
		double bb = q.B * V, cc = q.C * V * V - q.F;
		double disc = bb * bb - 4.0 * q.A * cc;
		if (disc < 0)
			continue;
		double root = sqrt(disc);
		int64_t u0 = (int64_t)floor(q.uc + (-bb - root) / (2.0 * q.A));
		int64_t u1 = (int64_t)ceil(q.uc + (-bb + root) / (2.0 * q.A));
		for (int64_t u = u0; u <= u1; u++) {
			double U = (double)u - q.uc;
			double Q = (q.A * U + q.B * V) * U + q.C * V * V;
			if (!(Q < q.F))
				continue;
			double w = tmu_ewa_weight(Q * inv_f, kind);
			sum += w;
			tmu_plan_texel(plan, ctx->smp, l, k, u, v, (float)w, 0);
		}
	}
	if (plan->oom)
		return;
	if (!(sum > 0.0)) {
		plan->n_taps = first;   /* nothing was emitted; keep the plan clean */
		tmu_plan_bilinear(plan, ctx->tex, ctx->smp, k, s, t, (float)total, 0);
		return;
	}
	double scale = total / sum;
	for (uint32_t i = first; i < plan->n_taps; i++)
		plan->taps[i].weight = (float)(plan->taps[i].weight * scale);
}

/* Moves k coarser while the level's box exceeds the cap; counts each move,
 * and one more if even the coarsest level exceeds the hard cap. */
static unsigned apply_cap(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			  unsigned k, double s, double t, unsigned cap, struct tmu_plan *plan)
{
	double limit = cap && cap < TMU_EWA_HARD_CAP ? cap : TMU_EWA_HARD_CAP;
	while (k + 1 < ctx->tex->levels) {
		struct conic q;
		level_conic(ctx, fp, k, s, t, &q);
		if (box_texels(&q) <= limit)
			break;
		k++;
		plan->ewa_cap_hits++;
	}
	if (k + 1 == ctx->tex->levels) {
		struct conic q;
		level_conic(ctx, fp, k, s, t, &q);
		plan->ewa_cap_hits += box_texels(&q) > TMU_EWA_HARD_CAP;
	}
	return k;
}

void tmu_plan_ewa_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			 double s, double t, struct tmu_plan *plan)
{
	const struct tmu_sampler_config *smp = ctx->smp;
	double top = ctx->tex->levels - 1;
	double hi = smp->ewa.level == TMU_EWA_LEVEL_EIGEN ? fp->r_major : fp->pmax;
	double lo = smp->ewa.level == TMU_EWA_LEVEL_EIGEN ? fp->r_minor : fp->pmin;
	double clamp = hi / smp->ewa.max_aniso;
	double m = lo > clamp ? lo : clamp;
	double lambda = m > 0 ? log2(m) + smp->lod_bias : -1024.0;
	plan->n_probes = 1;
	plan->n_samples = 1;
	if (smp->ewa.levels == 1 || !(lambda > 0) || lambda >= top) {
		double l = lambda > 0 ? trunc(lambda) : 0;
		unsigned k = l >= top ? (unsigned)top : (unsigned)l;
		k = apply_cap(ctx, fp, k, s, t, smp->ewa.max_texels, plan);
		ewa_level(ctx, fp, k, s, t, 1.0, smp->ewa.weights, plan);
		return;
	}
	unsigned k = (unsigned)floor(lambda);
	double f = lambda - k;
	unsigned k0 = apply_cap(ctx, fp, k, s, t, smp->ewa.max_texels, plan);
	unsigned k1 = apply_cap(ctx, fp, k + 1, s, t, smp->ewa.max_texels, plan);
	ewa_level(ctx, fp, k0, s, t, 1.0 - f, smp->ewa.weights, plan);
	if (f > 0)
		ewa_level(ctx, fp, k1, s, t, f, smp->ewa.weights, plan);
}

void tmu_plan_ewa_ideal(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			double s, double t, struct tmu_plan *plan)
{
	/* level max(0, floor(log2(R_minor / 2))): the minor axis spans at least
	 * two texels of the level. Exact weights, no clamp, no cap (but the hard
	 * safety cap). */
	double top = ctx->tex->levels - 1;
	double l = fp->r_minor > 0 ? floor(log2(fp->r_minor / 2.0)) : 0.0;
	unsigned k = l > 0 ? (l >= top ? (unsigned)top : (unsigned)l) : 0;
	plan->n_probes = 1;
	plan->n_samples = 1;
	k = apply_cap(ctx, fp, k, s, t, 0, plan);
	ewa_level(ctx, fp, k, s, t, 1.0, TMU_EWA_WEIGHTS_EXACT, plan);
}

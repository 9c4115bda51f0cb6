/*
 * tmu_filter_me.c — the multi-ellipse filter (Mavridis & Papaioannou, I3D
 * 2011; docs/math.md 6).
 *
 * Multi-ellipse: an EWA footprint of eccentricity above alpha is covered by N
 * hardware anisotropic probes (tmu_plan_aniso_grad), each fed gradients
 * G_maj = A_hw r d_major and G_min = r d_minor so that it samples at
 * lambda = log2(r) and spans +-alpha r along the major axis; probe centres are
 * spaced Delta apart on the major axis and weighted by a Gaussian of their
 * distance from the centre, normalised. Variants: the authors' demo shader,
 * the spatial blend, the temporal 3-probe alternation.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tmu_filters.h"

#define ME_MIN_RADIUS 1e-3   /* texels: floor of R_minor (docs/math.md 6) */
#define MAX_PROBES 32

static double me_alpha(const struct tmu_sampler_config *smp)
{
	return smp->me.alpha > 0 ? smp->me.alpha : smp->max_aniso / 2.0;
}

void tmu_me_geometry(const struct tmu_sampler_config *smp, const struct tmu_footprint *fp,
		     unsigned n_max, enum tmu_me_mode mode, struct tmu_me_geometry *g)
{
	double alpha = me_alpha(smp);
	double rmaj = fp->r_major, rmin = fp->r_minor > ME_MIN_RADIUS ? fp->r_minor : ME_MIN_RADIUS;
	g->r_major = rmaj;
	g->single = !(rmaj > alpha * rmin);
	g->n = 1;
	g->r = rmin;
	g->delta = 0;
	g->n_f = 1;
	if (g->single)
		return;
	g->n_f = 2.0 * rmaj / (alpha * rmin) - 1.0;
	unsigned n = n_max;
	if (mode == TMU_ME_MODE_ADAPTIVE && g->n_f < n_max) {
		n = (unsigned)ceil(g->n_f);
		if (!(n & 1))
			n++;
		if (n > n_max)
			n = n_max;
	}
	g->n = n;
	if (n < g->n_f)
		g->r = 2.0 * rmaj / ((n + 1) * alpha);   /* too few probes: blur, don't alias */
	double l = 2.0 * (rmaj - alpha * g->r);
	g->delta = n > 1 ? l / (n - 1) : 0.0;
}

/* Emits probe k of a geometry: centre + k Delta d_major, gradients
 * (A_hw r d_major, r d_minor), weight w. */
static void me_probe(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
		     const struct tmu_me_geometry *g, double s, double t, double k,
		     double w, struct tmu_plan *plan)
{
	double c = cos(fp->theta), sn = sin(fp->theta);
	double a_hw = ctx->smp->max_aniso;
	double off = k * g->delta;
	tmu_plan_aniso_grad(ctx, s + off * c / ctx->tex->width, t + off * sn / ctx->tex->height,
			    a_hw * g->r * c, a_hw * g->r * sn, -g->r * sn, g->r * c, w, plan);
}

/* The standard filter with a total weight (1 alone, b in the spatial blend). */
static void me_standard(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			double s, double t, double total, struct tmu_plan *plan)
{
	struct tmu_me_geometry g;
	tmu_me_geometry(ctx->smp, fp, ctx->smp->me.n_max, ctx->smp->me.mode, &g);
	if (g.single) {
		if (ctx->smp->me.below == TMU_ME_BELOW_OWN) {
			tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, total, plan);
			return;
		}
		/* the probe the N probes of the multi-ellipse branch collapse to at
		 * e = alpha, scaled to the ellipse: it spans +-R_major */
		double c = cos(fp->theta), sn = sin(fp->theta);
		double gmaj = ctx->smp->max_aniso / me_alpha(ctx->smp) * g.r_major;
		tmu_plan_aniso_grad(ctx, s, t, gmaj * c, gmaj * sn, -g.r * sn, g.r * c, total, plan);
		return;
	}
	double w[MAX_PROBES], sum = 0;
	int half = (int)(g.n - 1) / 2;
	for (int k = -half; k <= half; k++) {
		double x = k * g.delta / g.r_major;
		w[k + half] = exp(-2.0 * x * x);
		sum += w[k + half];
	}
	for (int k = -half; k <= half; k++)
		me_probe(ctx, fp, &g, s, t, k, total * w[k + half] / sum, plan);
}

/* The authors' demo shader: own derivatives for every probe, alpha fixed at
 * 8, P = N + 1, positions k L/(P-1), pair weights exp(-2 i / (2 (P-1))). */
static void me_demo(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
		    double s, double t, struct tmu_plan *plan)
{
	double rmin = fp->r_minor > ME_MIN_RADIUS ? fp->r_minor : ME_MIN_RADIUS;
	unsigned n = ctx->smp->me.n_max;
	double l = 2.0 * (fp->r_major - 8.0 * rmin);
	if (!(l > 0) || n == 1) {
		tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0, plan);
		return;
	}
	double p1 = (double)n;   /* P - 1 */
	double c = cos(fp->theta), sn = sin(fp->theta);
	double w[MAX_PROBES], sum = 0;
	int half = (int)(n - 1) / 2;
	for (int k = -half; k <= half; k++) {
		w[k + half] = exp(-2.0 * abs(k) / (2.0 * p1));
		sum += w[k + half];
	}
	for (int k = -half; k <= half; k++) {
		double off = k * l / p1;
		tmu_plan_aniso_grad(ctx, s + off * c / ctx->tex->width, t + off * sn / ctx->tex->height,
				    fp->ux, fp->vx, fp->uy, fp->vy, w[k + half] / sum, plan);
	}
}

static double smoothstep01(double x)
{
	x = x < 0 ? 0 : x > 1 ? 1 : x;
	return x * x * (3.0 - 2.0 * x);
}

static void tmu_plan_me_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			       double s, double t, struct tmu_plan *plan)
{
	const struct tmu_sampler_config *smp = ctx->smp;
	double rmin = fp->r_minor > ME_MIN_RADIUS ? fp->r_minor : ME_MIN_RADIUS;
	double e = fp->r_major / rmin;
	switch (smp->me.variant) {
	case TMU_ME_VARIANT_DEMO:
		me_demo(ctx, fp, s, t, plan);
		return;
	case TMU_ME_VARIANT_SPATIAL: {
		if (e < 12.0) {
			tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0, plan);
			return;
		}
		double b = smoothstep01((e - 8.0) / 13.0);
		if (b < 1.0)
			tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0 - b, plan);
		me_standard(ctx, fp, s, t, b, plan);
		return;
	}
	case TMU_ME_VARIANT_TEMPORAL: {
		/* The 5-probe geometry; 3 of its probes per frame, alternating. */
		struct tmu_me_geometry g;
		tmu_me_geometry(smp, fp, 5, TMU_ME_MODE_FIXED, &g);
		if (g.single) {
			tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0, plan);
			return;
		}
		static const int ks[2][3] = { { 0, -1, 2 }, { 0, 1, -2 } };
		for (int i = 0; i < 3; i++)
			me_probe(ctx, fp, &g, s, t, ks[ctx->frame & 1][i], 1.0 / 3.0, plan);
		return;
	}
	default:
		me_standard(ctx, fp, s, t, 1.0, plan);
		return;
	}
}

static void me_defaults(struct tmu_sampler_config *cfg)
{
	cfg->me.n_max = 5;
	cfg->me.mode = TMU_ME_MODE_FIXED;
	cfg->me.alpha = 0.0;
	cfg->me.variant = TMU_ME_VARIANT_STANDARD;
	cfg->me.below = TMU_ME_BELOW_ELLIPSE;
}

static int me_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen)
{
	if ((unsigned)cfg->me.mode >= TMU_ME_MODE_COUNT ||
	    (unsigned)cfg->me.variant >= TMU_ME_VARIANT_COUNT ||
	    (unsigned)cfg->me.below >= TMU_ME_BELOW_COUNT) {
		snprintf(err, errlen, "sampler: unknown enum value");
		return -1;
	}
	if (cfg->me.n_max < 1 || cfg->me.n_max > 9 || !(cfg->me.n_max & 1)) {
		snprintf(err, errlen, "me.n_max: bad value (got %u, expected 1, 3, 5, 7 or 9)",
			 cfg->me.n_max);
		return -1;
	}
	if (!(cfg->me.alpha == 0.0 || (cfg->me.alpha >= 0.5 && cfg->me.alpha <= 64.0))) {
		snprintf(err, errlen, "me.alpha: out of range (got %g, expected 0 (= max_aniso/2) or 0.5..64)",
			 cfg->me.alpha);
		return -1;
	}
	return 0;
}

static void me_count(struct tmu_sampler_config *cfg, unsigned n)
{
	cfg->me.n_max = n;
	cfg->me.mode = TMU_ME_MODE_FIXED;
}

/* Its own options, and the hardware probe's (pow2, ext, eigen). */
static bool me_option(struct tmu_sampler_config *cfg, const char *opt)
{
	int v;
	if ((v = tmu_name_find(tmu_me_mode_names, TMU_ME_MODE_COUNT, opt)) >= 0) {
		cfg->me.mode = (enum tmu_me_mode)v;
		return true;
	}
	if ((v = tmu_name_find(tmu_me_variant_names, TMU_ME_VARIANT_COUNT, opt)) >= 0) {
		cfg->me.variant = (enum tmu_me_variant)v;
		return true;
	}
	if ((v = tmu_name_find(tmu_me_below_names, TMU_ME_BELOW_COUNT, opt)) >= 0) {
		cfg->me.below = (enum tmu_me_below)v;
		return true;
	}
	return tmu_aniso_option(cfg, opt);
}

static void me_label(const struct tmu_sampler_config *cfg, char *buf, size_t n)
{
	snprintf(buf, n, "me%u%s%s%s%s", cfg->me.n_max,
		 cfg->me.mode == TMU_ME_MODE_ADAPTIVE ? ":adaptive" : "",
		 cfg->me.variant != TMU_ME_VARIANT_STANDARD ? ":" : "",
		 cfg->me.variant != TMU_ME_VARIANT_STANDARD ? tmu_me_variant_names[cfg->me.variant] : "",
		 cfg->me.below == TMU_ME_BELOW_OWN ? ":own" : "");
}

#define OFF(field) offsetof(struct tmu_sampler_config, field)
static const struct tmu_filter_key me_keys[] = {
	{ "me.n_max", TMU_KEY_U32, OFF(me.n_max), 1, 9, NULL, 0,
	  "multi-ellipse: probes (1, 3, 5, 7, 9)" },
	{ "me.mode", TMU_KEY_ENUM, OFF(me.mode), 0, 0, tmu_me_mode_names, TMU_ME_MODE_COUNT,
	  "multi-ellipse: fixed (always n_max probes) or adaptive (fewest odd that cover)" },
	{ "me.alpha", TMU_KEY_DOUBLE, OFF(me.alpha), 0, 64, NULL, 0,
	  "multi-ellipse: probe half-length per unit minor radius; 0 = max_aniso/2" },
	{ "me.variant", TMU_KEY_ENUM, OFF(me.variant), 0, 0, tmu_me_variant_names,
	  TMU_ME_VARIANT_COUNT, "multi-ellipse: standard, demo (the authors' shader), spatial, temporal" },
	{ "me.below", TMU_KEY_ENUM, OFF(me.below), 0, 0, tmu_me_below_names, TMU_ME_BELOW_COUNT,
	  "multi-ellipse below e = alpha (standard variant): ellipse (one probe fed (A_hw/alpha R_major, R_minor): continuous in e) or own (the pixel's own derivatives, = aniso16, a seam at e = alpha; option :own)" },
};

const struct tmu_filter_row tmu_filter_row_me = {
	.plan = tmu_plan_me_filter,
	.defaults = me_defaults,
	.check = me_check,
	.count = me_count,
	.option = me_option,
	.label = me_label,
	.keys = me_keys,
	.n_keys = sizeof(me_keys) / sizeof(me_keys[0]),
	.one_pass = true,
};

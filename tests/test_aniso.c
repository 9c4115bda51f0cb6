/* test_aniso.c — docs/math.md section 9 for the anisotropic filters: EXT
 * probe, multi-ellipse geometry and weights, Feline, EWA, transposition,
 * isotropic reduction to trilinear, the temporal variant. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test.h"
#include "tmu_filters.h"
#include "tmu_procedural.h"
#include "tmu_unit.h"

static struct tmu_texture *noise(uint32_t w, uint32_t h, unsigned seed)
{
	char err[200];
	struct tmu_texture *t = tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, w, h, 0, err, sizeof(err));
	if (!t)
		return NULL;
	uint64_t x = seed * 0x9e3779b97f4a7c15ull + 1;
	for (size_t i = 0; i < (size_t)w * h * 4; i++) {
		x ^= x << 13;
		x ^= x >> 7;
		x ^= x << 17;
		t->level[0].data[i] = (uint8_t)(x >> 24);
	}
	tmu_texture_build_mips(t);
	return t;
}

/* The transpose of a texture, every level. */
static struct tmu_texture *transpose(const struct tmu_texture *a)
{
	char err[200];
	struct tmu_texture *t = tmu_texture_create(a->format, a->height, a->width, 0, err, sizeof(err));
	if (!t)
		return NULL;
	for (unsigned k = 0; k < a->levels; k++)
		for (uint32_t y = 0; y < a->level[k].height; y++)
			for (uint32_t x = 0; x < a->level[k].width; x++)
				memcpy(t->level[k].data + 4 * ((size_t)x * t->level[k].width + y),
				       a->level[k].data + 4 * ((size_t)y * a->level[k].width + x), 4);
	return t;
}

struct probe_sum {
	unsigned n;
	double w[64];
};

/* Samples one request; returns the plan's per-probe weight sums too. */
static const struct tmu_plan *run(struct tmu_unit **u, const char *spec,
				  const struct tmu_texture *tex, const struct tmu_request *r,
				  float out[4], struct probe_sum *ps)
{
	char err[300];
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	if (tmu_sampler_apply_spec(&smp, spec, err, sizeof(err)) < 0) {
		fprintf(stderr, "  %s\n", err);
		return NULL;
	}
	tmu_unit_destroy(*u);
	*u = tmu_unit_create(&smp, tex, err, sizeof(err));
	if (!*u || tmu_unit_sample(*u, r, out) < 0)
		return NULL;
	const struct tmu_plan *p = tmu_unit_last_plan(*u);
	if (ps) {
		memset(ps, 0, sizeof(*ps));
		ps->n = p->n_probes;
		for (uint32_t i = 0; i < p->n_ops; i++)
			for (unsigned k = 0; k < p->ops[i].count; k++)
				ps->w[p->ops[i].probe] += p->taps[p->ops[i].first + k].weight;
	}
	return p;
}

/* A request whose level-0 texel Jacobian is (ux, vx, uy, vy). */
static struct tmu_request req_j(const struct tmu_texture *t, double s, double tt,
				double ux, double vx, double uy, double vy)
{
	return (struct tmu_request){ .s = s, .t = tt, .dsdx = ux / t->width, .dtdx = vx / t->height,
				     .dsdy = uy / t->width, .dtdy = vy / t->height };
}

TEST(aniso_ext_u_major_and_sheared)
{
	struct tmu_texture *tex = noise(256, 256, 1);
	struct tmu_unit *u = NULL;
	float out[4];
	if (!CHECK(tex))
		return;
	struct tmu_request r = req_j(tex, 0.5, 0.5, 64, 0, 0, 1);
	const struct tmu_plan *p = run(&u, "aniso16", tex, &r, out, NULL);
	if (CHECK(p)) {
		CHECK_EQ(p->n_samples, 16);
		CHECK_EQ(p->n_bilinear, 16);        /* lambda = log2(64/16) = 2 exactly */
		int bad = 0;
		for (uint32_t i = 0; i < p->n_taps; i++)
			bad |= p->taps[i].level != 2;
		CHECK(!bad);
		/* the taps spread along u over D (1 - 2/17) = 56.5 level-0 texels */
		uint32_t xmin = 1000, xmax = 0;
		for (uint32_t i = 0; i < p->n_taps; i++) {
			xmin = p->taps[i].x < xmin ? p->taps[i].x : xmin;
			xmax = p->taps[i].x > xmax ? p->taps[i].x : xmax;
			bad |= p->taps[i].y < 30 || p->taps[i].y > 33;
		}
		CHECK(!bad);
		CHECK_NEAR((xmax - xmin) * 4.0, 56.5, 4.0 * 1.5);
	}
	/* max_aniso 8 and power-of-two rounding */
	p = run(&u, "aniso8", tex, &r, out, NULL);
	if (CHECK(p))
		CHECK_EQ(p->n_samples, 8);
	struct tmu_request r3 = req_j(tex, 0.5, 0.5, 5, 0, 0, 1);
	p = run(&u, "aniso16:pow2", tex, &r3, out, NULL);
	if (CHECK(p))
		CHECK_EQ(p->n_samples, 8);
	p = run(&u, "aniso16", tex, &r3, out, NULL);
	if (CHECK(p))
		CHECK_EQ(p->n_samples, 5);
	/* sheared: Px = 8, Py = 11.31, N = 2, lambda = 2.5 along the y derivative */
	struct tmu_request rs = req_j(tex, 0.5, 0.5, 8, 0, 8, 8);
	p = run(&u, "aniso16", tex, &rs, out, NULL);
	if (CHECK(p)) {
		CHECK_EQ(p->n_samples, 2);
		CHECK_EQ(p->n_bilinear, 4);
		CHECK_EQ(p->taps[0].level, 2);
		CHECK_EQ(p->taps[4].level, 3);
		CHECK_NEAR(p->taps[0].weight + p->taps[1].weight + p->taps[2].weight + p->taps[3].weight,
			   0.5 * 0.5, 1e-6);  /* 1/N times (1 - frac(2.5)) */
		/* the two probes sit at -+D/6 along D = (8, 8): -+1.333 level-0 texels
		 * on both axes, u = (128 -+ 1.333) / 4 - 0.5 = 31.5 -+ 0.333 at level 2,
		 * so the (x1, y1) weights are 0.25 * 0.167^2 and 0.25 * 0.833^2 */
		CHECK_NEAR(p->taps[3].weight, 0.25 * (1.0 / 6) * (1.0 / 6), 1e-5);
		CHECK_NEAR(p->taps[11].weight, 0.25 * (5.0 / 6) * (5.0 / 6), 1e-5);
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(me_geometry_closed_forms)
{
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	struct tmu_footprint fp;
	struct tmu_me_geometry g;
	tmu_footprint_from_jacobian(64, 0, 0, 1, &fp);
	tmu_me_geometry(&smp, &fp, 5, TMU_ME_MODE_FIXED, &g);
	CHECK(!g.single);
	CHECK_NEAR(g.n_f, 15, 1e-9);
	CHECK_EQ(g.n, 5);
	CHECK_NEAR(g.r, 2.6667, 1e-4);
	CHECK_NEAR(log2(g.r), 1.415, 1e-3);
	CHECK_NEAR(2 * (g.r_major - 8 * g.r), 85.333, 1e-3);
	CHECK_NEAR(g.delta, 21.333, 1e-3);
	tmu_me_geometry(&smp, &fp, 7, TMU_ME_MODE_FIXED, &g);
	CHECK_NEAR(g.r, 2, 1e-9);
	tmu_me_geometry(&smp, &fp, 9, TMU_ME_MODE_ADAPTIVE, &g);
	CHECK_EQ(g.n, 9);
	/* 45 degrees, e = 32 */
	double c = cos(M_PI / 4), s = sin(M_PI / 4);
	tmu_footprint_from_jacobian(32 * c, 32 * s, -s, c, &fp);
	tmu_me_geometry(&smp, &fp, 5, TMU_ME_MODE_FIXED, &g);
	CHECK_EQ(g.n, 5);
	CHECK_NEAR(g.r, 1.3333, 1e-4);
	CHECK_NEAR(g.delta, 10.667, 1e-3);
	/* adaptive: e = 20 needs N_f = 4 -> 5; e = 12 needs 2 -> 3; odd always */
	for (double e = 8.5; e < 200; e *= 1.3) {
		tmu_footprint_from_jacobian(e, 0, 0, 1, &fp);
		tmu_me_geometry(&smp, &fp, 7, TMU_ME_MODE_ADAPTIVE, &g);
		CHECK(g.n & 1);
		CHECK(g.n >= 3 && g.n <= 7);
		CHECK(g.n >= g.n_f || g.n == 7);
		/* without the clamp, neighbours are alpha R_minor apart and the outer
		 * probes end exactly at +-R_major */
		if (g.n >= g.n_f)
			CHECK_NEAR((g.n - 1) / 2 * g.delta + 8 * g.r, e, 1e-9);
	}
	tmu_footprint_from_jacobian(8, 0, 0, 1, &fp);
	tmu_me_geometry(&smp, &fp, 5, TMU_ME_MODE_FIXED, &g);
	CHECK(g.single);
}

TEST(me_plan_weights_symmetric_normalised)
{
	struct tmu_texture *tex = noise(256, 256, 2);
	struct tmu_unit *u = NULL;
	float out[4];
	struct probe_sum ps;
	if (!CHECK(tex))
		return;
	struct tmu_request r = req_j(tex, 0.3, 0.6, 64, 0, 0, 1);
	const struct tmu_plan *p = run(&u, "me5", tex, &r, out, &ps);
	if (CHECK(p)) {
		CHECK_EQ(ps.n, 5);
		CHECK_NEAR(ps.w[2], 0.2921, 1e-4);
		CHECK_NEAR(ps.w[1], 0.2339, 1e-4);
		CHECK_NEAR(ps.w[3], 0.2339, 1e-4);
		CHECK_NEAR(ps.w[0], 0.1201, 1e-4);
		CHECK_NEAR(ps.w[4], 0.1201, 1e-4);
		CHECK_EQ(p->n_samples, 80);          /* 5 probes x 16 taps */
		CHECK_EQ(p->n_bilinear, 160);        /* lambda 1.415: two levels each */
		CHECK_EQ(p->n_taps, 640);
	}
	p = run(&u, "me7", tex, &r, out, &ps);
	if (CHECK(p)) {
		CHECK_EQ(p->n_bilinear, 7 * 16);     /* r = 2: lambda = 1, one level */
		CHECK_EQ(p->taps[0].level, 1);
	}
	/* every odd n: N odd, symmetric weights summing to 1, zero first moment */
	static const char *const specs[] = { "me3", "me5", "me7", "me9", "me5:adaptive",
					     "me5:demo", "feline7", "feline15" };
	for (size_t i = 0; i < sizeof(specs) / sizeof(specs[0]); i++) {
		for (double e = 10; e < 300; e *= 2.1) {
			double a = 0.4 + i * 0.3, c = cos(a), s = sin(a);
			struct tmu_request re = req_j(tex, 0.5, 0.5, e * c, e * s, -s, c);
			p = run(&u, specs[i], tex, &re, out, &ps);
			if (!CHECK(p))
				continue;
			CHECK(ps.n & 1);
			double sum = 0, moment = 0;
			for (unsigned k = 0; k < ps.n; k++) {
				sum += ps.w[k];
				moment += ((double)k - (ps.n - 1) / 2.0) * ps.w[k];
				CHECK_NEAR(ps.w[k], ps.w[ps.n - 1 - k], 1e-6);
			}
			CHECK_NEAR(sum, 1, 1e-5);
			CHECK_NEAR(moment, 0, 1e-5);
		}
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(isotropic_footprint_reduces_to_trilinear_exactly)
{
	struct tmu_texture *tex = noise(128, 128, 3);
	struct tmu_unit *u = NULL;
	if (!CHECK(tex))
		return;
	/* the multi-ellipse filter with me.below = own: the paper's single
	 * probe of the pixel's own derivatives (the default's is the next test) */
	static const char *const specs[] = { "aniso2", "aniso16", "aniso16:pow2", "me3:own",
					     "me5:own", "me7:own", "me9:own", "me5:adaptive:own",
					     "me5:demo", "me5:spatial", "me5:temporal", "feline",
					     "feline3" };
	int bad = 0;
	for (double d = 0.3; d < 300; d *= 1.37) {
		float want[4], got[4];
		struct tmu_request r = req_j(tex, 0.41, 0.77, d, 0, 0, d);
		if (!CHECK(run(&u, "trilinear", tex, &r, want, NULL)))
			break;
		for (size_t i = 0; i < sizeof(specs) / sizeof(specs[0]); i++) {
			if (!run(&u, specs[i], tex, &r, got, NULL) || memcmp(got, want, sizeof(got)) != 0) {
				fprintf(stderr, "  %s differs from trilinear at d = %g\n", specs[i], d);
				bad = 1;
			}
		}
		/* rotated isotropic: the EXT-based filters still use one probe of
		 * the pixel's own derivatives, so they stay bit-identical */
		double c = cos(0.7), s = sin(0.7);
		r = req_j(tex, 0.41, 0.77, d * c, d * s, -d * s, d * c);
		run(&u, "trilinear", tex, &r, want, NULL);
		for (size_t i = 0; i < 11; i++) {
			if (!run(&u, specs[i], tex, &r, got, NULL) || memcmp(got, want, sizeof(got)) != 0) {
				fprintf(stderr, "  %s differs from trilinear at d = %g rotated\n", specs[i], d);
				bad = 1;
			}
		}
	}
	CHECK(!bad);
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

/* me.below = ellipse (the default): below e = alpha one probe fed
 * (A_hw/alpha R_major d_major, R_minor d_minor); an isotropic footprint
 * (theta = 0) is the probe of gradients (2 d, 0), (0, d), bit for bit */
TEST(me_below_alpha_is_the_ellipse_probe)
{
	struct tmu_texture *tex = noise(128, 128, 3);
	struct tmu_unit *u = NULL;
	if (!CHECK(tex))
		return;
	int bad = 0;
	for (double d = 0.3; d < 300; d *= 1.37) {
		float want[4], got[4];
		struct tmu_request r = req_j(tex, 0.41, 0.77, 2 * d, 0, 0, d);
		if (!CHECK(run(&u, "aniso16", tex, &r, want, NULL)))
			break;
		double c = cos(0.7), s = sin(0.7);
		struct tmu_request iso[2] = { req_j(tex, 0.41, 0.77, d, 0, 0, d),
					      req_j(tex, 0.41, 0.77, d * c, d * s, -d * s, d * c) };
		for (int k = 0; k < 2; k++) {
			if (!run(&u, "me5", tex, &iso[k], got, NULL) || memcmp(got, want, sizeof(got)) != 0) {
				fprintf(stderr, "  me5 differs from the (2d, d) probe at d = %g (%d)\n", d, k);
				bad = 1;
			}
		}
		/* e = 4 along u: gradients 2 R_major d_major, R_minor d_minor of
		 * the footprint (the radii and angle as tmu_footprint rounds them) */
		struct tmu_footprint fp;
		tmu_footprint_from_jacobian(4 * d, 0, 0, d, &fp);
		double fc = cos(fp.theta), fs = sin(fp.theta), gm = 2 * fp.r_major;
		r = req_j(tex, 0.41, 0.77, gm * fc, gm * fs, -fp.r_minor * fs, fp.r_minor * fc);
		run(&u, "aniso16", tex, &r, want, NULL);
		struct tmu_request r4 = req_j(tex, 0.41, 0.77, 4 * d, 0, 0, d);
		if (!run(&u, "me5", tex, &r4, got, NULL) || memcmp(got, want, sizeof(got)) != 0) {
			fprintf(stderr, "  me5 differs from the (8d, d) probe at d = %g\n", d);
			bad = 1;
		}
	}
	CHECK(!bad);
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(transposed_texture_and_footprint_transpose_the_answer)
{
	struct tmu_texture *a = noise(128, 64, 4), *b = a ? transpose(a) : NULL;
	struct tmu_unit *u = NULL;
	if (!CHECK(a && b))
		return;
	static const char *const specs[] = { "trilinear", "aniso16", "me5", "me7", "me5:adaptive",
					     "feline", "ewa", "ewa:exact:2", "ewa_ideal" };
	for (size_t i = 0; i < sizeof(specs) / sizeof(specs[0]); i++) {
		for (double e = 3; e < 100; e *= 2.3) {
			float x[4], y[4];
			/* a: major axis along u; b: the same along v */
			struct tmu_request ra = { .s = 0.3, .t = 0.65, .dsdx = e / 128, .dtdx = 0.2 / 64,
						  .dsdy = 0.1 / 128, .dtdy = 1.0 / 64 };
			struct tmu_request rb = { .s = 0.65, .t = 0.3, .dsdx = 0.2 / 64, .dtdx = e / 128,
						  .dsdy = 1.0 / 64, .dtdy = 0.1 / 128 };
			if (!CHECK(run(&u, specs[i], a, &ra, x, NULL)) || !CHECK(run(&u, specs[i], b, &rb, y, NULL)))
				continue;
			for (int c = 0; c < 4; c++)
				if (!CHECK_NEAR(x[c], y[c], 2e-5))
					fprintf(stderr, "  filter %s e %g\n", specs[i], e);
		}
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(a);
	tmu_texture_destroy(b);
}

TEST(temporal_two_frames_average_to_five_probes)
{
	struct tmu_texture *tex = noise(256, 256, 5);
	if (!CHECK(tex))
		return;
	char err[200];
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	tmu_sampler_apply_spec(&smp, "me5:temporal", err, sizeof(err));
	struct tmu_unit *u = tmu_unit_create(&smp, tex, err, sizeof(err));
	double c = cos(0.3), s = sin(0.3);
	struct tmu_request r = req_j(tex, 0.2, 0.7, 40 * c, 40 * s, -1.5 * s, 1.5 * c);
	float f0[4], f1[4];
	CHECK(u && tmu_unit_sample(u, &r, f0) == 0);
	CHECK_EQ(tmu_unit_last_plan(u)->n_probes, 3);
	r.frame = 1;
	CHECK(u && tmu_unit_sample(u, &r, f1) == 0);
	/* the (1,1,2,1,1)/6 filter from the same geometry */
	struct tmu_footprint fp;
	tmu_footprint_from_derivs(r.dsdx, r.dtdx, r.dsdy, r.dtdy, tex->width, tex->height, &fp);
	struct tmu_me_geometry g;
	tmu_me_geometry(&smp, &fp, 5, TMU_ME_MODE_FIXED, &g);
	struct tmu_plan plan;
	tmu_plan_init(&plan);
	struct tmu_plan_ctx ctx = { &smp, tex, 0 };
	static const double w[5] = { 1, 1, 2, 1, 1 };
	double dc = cos(fp.theta), ds = sin(fp.theta);
	for (int k = -2; k <= 2; k++) {
		double off = k * g.delta;
		tmu_plan_aniso_grad(&ctx, r.s + off * dc / 256, r.t + off * ds / 256, 16 * g.r * dc,
				    16 * g.r * ds, -g.r * ds, g.r * dc, w[k + 2] / 6, &plan);
	}
	float want[4];
	tmu_plan_execute(&plan, tex, want);
	for (int k = 0; k < 4; k++)
		CHECK_NEAR(0.5 * (f0[k] + f1[k]), want[k], 1e-6);
	CHECK(memcmp(f0, f1, sizeof(f0)) != 0);
	tmu_plan_free(&plan);
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(ewa_table_matches_exact_within_bound)
{
	/* table[i] = exp(-2 i / 1023) with i = floor(1023 q): never below the
	 * exact weight and at most exp(2/1023) - 1 = 0.196% above it. */
	double bound = exp(2.0 / 1023) - 1;
	int bad = 0;
	for (double q = 0; q < 1; q += 1.0 / 8191) {
		double t = tmu_ewa_weight(q, TMU_EWA_WEIGHTS_TABLE), e = tmu_ewa_weight(q, TMU_EWA_WEIGHTS_EXACT);
		bad |= t < e * (1 - 1e-7) || t > e * (1 + bound) * (1 + 1e-7);
	}
	CHECK(!bad);
	/* filtered results: within 0.002 of each other (linear units) */
	struct tmu_texture *tex = noise(128, 128, 6);
	struct tmu_unit *u = NULL;
	if (!CHECK(tex))
		return;
	for (double e = 1; e < 64; e *= 1.8) {
		float a[4], b[4];
		double c = cos(e), s = sin(e);
		struct tmu_request r = req_j(tex, 0.37, 0.52, e * c, e * s, -2 * s, 2 * c);
		CHECK(run(&u, "ewa:table", tex, &r, a, NULL) && run(&u, "ewa:exact", tex, &r, b, NULL));
		for (int k = 0; k < 4; k++)
			CHECK_NEAR(a[k], b[k], 2e-3);
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(ewa_levels_and_cap)
{
	struct tmu_texture *tex = noise(256, 256, 7);
	struct tmu_unit *u = NULL;
	float out[4];
	if (!CHECK(tex))
		return;
	/* u-major 64:1: Mesa's clamp gives Pmin = 64/16 = 4 -> level 2 */
	struct tmu_request r = req_j(tex, 0.5, 0.5, 64, 0, 0, 1);
	const struct tmu_plan *p = run(&u, "ewa", tex, &r, out, NULL);
	if (CHECK(p)) {
		CHECK_EQ(p->taps[0].level, 2);
		CHECK_EQ(p->n_bilinear, 0);
		CHECK_EQ(p->n_point, p->n_taps);
		/* at level 2: semi-axes sqrt(16^2 + 1) and sqrt(0.25^2 + 1): about
		 * pi * 16 * 1.03 = 52 texels inside */
		CHECK(p->n_taps > 40 && p->n_taps < 70);
	}
	/* the ideal reference: level max(0, floor(log2(1/2))) = 0, no clamp */
	p = run(&u, "ewa_ideal", tex, &r, out, NULL);
	if (CHECK(p)) {
		CHECK_EQ(p->taps[0].level, 0);
		/* semi-axes sqrt(4096 + 1) along u and sqrt(2) along v, centred
		 * between rows: rows +-0.5 lie inside (|V| < 1.41), each for
		 * |U| < 64 sqrt(1 - 0.25/2) = 59.9, so 2 x 120 texels */
		CHECK_EQ(p->n_taps, 240);
	}
	/* two levels blend by the fraction: weights of each level sum to it */
	struct tmu_request r2 = req_j(tex, 0.5, 0.5, 6, 0, 0, 6);   /* lambda 2.585 */
	p = run(&u, "ewa:2", tex, &r2, out, NULL);
	if (CHECK(p)) {
		double w2 = 0, w3 = 0;
		for (uint32_t i = 0; i < p->n_taps; i++)
			*(p->taps[i].level == 2 ? &w2 : &w3) += p->taps[i].weight;
		CHECK_NEAR(w3, log2(6) - 2, 1e-5);
		CHECK_NEAR(w2 + w3, 1, 1e-5);
	}
	/* a texel cap moves coarser and counts the hit */
	char err[200];
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	smp.filter = TMU_FILTER_EWA;
	smp.ewa.max_texels = 20;
	tmu_unit_destroy(u);
	u = tmu_unit_create(&smp, tex, err, sizeof(err));
	if (CHECK(u) && CHECK(tmu_unit_sample(u, &r, out) == 0)) {
		p = tmu_unit_last_plan(u);
		CHECK(p->taps[0].level > 2);
		CHECK(p->ewa_cap_hits >= 1);
		CHECK(tmu_unit_stats(u)->ewa_cap_hits >= 1);
	}
	/* an absurd footprint stays finite and bounded */
	struct tmu_request huge = req_j(tex, 0.5, 0.5, 1e11, 0, 0, 1e-3);
	p = run(&u, "ewa_ideal", tex, &huge, out, NULL);
	if (CHECK(p))
		CHECK(p->n_taps <= 4 * TMU_EWA_HARD_CAP);
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

/* test_lod.c — docs/math.md 2a: the LOD formulas (exact, maxcomp, mesa, hw)
 * on closed-form derivative sets, Mesa's fast log2 and EWA level from their
 * definitions, the formulas in the trilinear and probe plans, the spec
 * option, and EWA's Mesa edge (Q < F 1024/1023 inside the box). */
#include <math.h>
#include <string.h>

#include "test.h"
#include "tmu_filters.h"
#include "tmu_lod.h"
#include "tmu_unit.h"

/* log2(1 + i/256) as softpipe's table holds it (float) */
static double table(int i)
{
	return (float)log2(1.0 + i / 256.0);
}

TEST(lod_mesa_fast_log2_matches_its_definition)
{
	CHECK(tmu_log2_mesa(1.0f) == 0.0f);
	CHECK(tmu_log2_mesa(4.0f) == 2.0f);
	CHECK(tmu_log2_mesa(0.25f) == -2.0f);
	CHECK(tmu_log2_mesa(0.0f) == -127.0f);
	/* 5 = 1.25 * 4: table[64]; 3 = 1.5 * 2: table[128] */
	CHECK(tmu_log2_mesa(5.0f) == (float)(2.0f + (float)table(64)));
	CHECK(tmu_log2_mesa(3.0f) == (float)(1.0f + (float)table(128)));
	/* the mantissa is rounded to 8 bits, half up: 100.25/256 -> 100,
	 * 100.75/256 -> 101, 100.5/256 -> 101, 255.75/256 -> 256 (= 1) */
	CHECK(tmu_log2_mesa(1.0f + 100.25f / 256) == (float)table(100));
	CHECK(tmu_log2_mesa(1.0f + 100.75f / 256) == (float)table(101));
	CHECK(tmu_log2_mesa(1.0f + 100.5f / 256) == (float)table(101));
	CHECK(tmu_log2_mesa(8.0f * (1.0f + 255.75f / 256)) == 4.0f);
	/* its error is below half a table step times the slope: 1/512 / ln 2 */
	double worst = 0;
	for (float x = 1.0f; x < 2.0f; x += 1.0f / 4096) {
		double d = fabs(tmu_log2_mesa(x) - log2(x));
		worst = d > worst ? d : worst;
	}
	CHECK(worst < 1.0 / 512 / log(2.0) + 1e-7);
	CHECK(worst > 1.0 / 512 / log(2.0) * 0.9);
}

TEST(lod_mitchell_log2_and_quantisation)
{
	CHECK(tmu_log2_mitchell(1) == 0);
	CHECK(tmu_log2_mitchell(3) == 1.5);
	CHECK(tmu_log2_mitchell(25) == 4.5625);     /* 16 (1 + 0.5625) */
	CHECK(tmu_log2_mitchell(0.75) == -0.5);     /* 0.5 (1 + 0.5) */
	CHECK(tmu_log2_mitchell(0) == -1024);
	/* at most log2(1/ln 2) - 1/ln 2 + 1 = 0.0861 low, at m = 1/ln 2 - 1 */
	double m = 1 / log(2.0) - 1;
	CHECK_NEAR(log2(1 + m) - tmu_log2_mitchell(1 + m), 0.0860713, 1e-6);
	CHECK(tmu_lod_quantise_hw(0.694444) == 177.0 / 256);
	CHECK(tmu_lod_quantise_hw(-0.001) == -1.0 / 256);
	CHECK(tmu_lod_quantise_hw(2.28125) == 2.28125);
}

/* lambda of each formula on closed-form derivative sets */
TEST(lod_formulas_on_closed_form_derivatives)
{
	const enum tmu_lod_formula E = TMU_LOD_EXACT, M = TMU_LOD_MAXCOMP, S = TMU_LOD_MESA,
				   H = TMU_LOD_HW;
	/* d/dx = (3, 4), d/dy = (0, 1): rho = 5, the largest component 4 */
	CHECK(tmu_lod_rho_log2(E, 3, 4, 0, 1) == log2(5.0));
	CHECK(tmu_lod_rho_log2(M, 3, 4, 0, 1) == 2);
	CHECK(tmu_lod_rho_log2(S, 3, 4, 0, 1) == 2);
	CHECK(tmu_lod_rho_log2(H, 3, 4, 0, 1) == 2.28125);   /* 25 = 16 * 1.5625 */
	/* axis-aligned d/dx = (5, 0), d/dy = (0, 3): every bound meets rho */
	CHECK(tmu_lod_rho_log2(E, 5, 0, 0, 3) == log2(5.0));
	CHECK(tmu_lod_rho_log2(M, 5, 0, 0, 3) == log2(5.0));
	CHECK(tmu_lod_rho_log2(S, 5, 0, 0, 3) == (float)(2.0f + (float)table(64)));
	CHECK(tmu_lod_rho_log2(H, 5, 0, 0, 3) == 2.28125);
	/* isotropic 4 rotated by 45 degrees: rho = 4, the components 2 sqrt 2:
	 * maxcomp is half a level low; mesa's 2.828427 = 2 (1 + 106.04/256) */
	double c = 4 * cos(M_PI / 4), s = 4 * sin(M_PI / 4);
	CHECK_NEAR(tmu_lod_rho_log2(E, c, s, -s, c), 2, 1e-12);
	CHECK_NEAR(tmu_lod_rho_log2(M, c, s, -s, c), 1.5, 1e-12);
	CHECK(tmu_lod_rho_log2(S, c, s, -s, c) == (float)(1.0f + (float)table(106)));
	CHECK(tmu_lod_rho_log2(H, c, s, -s, c) == 2);        /* 16 exactly */
	/* zero derivatives: magnification */
	CHECK(tmu_lod_rho_log2(E, 0, 0, 0, 0) == -1024);
	CHECK(tmu_lod_rho_log2(S, 0, 0, 0, 0) == -127);
	/* the GL bounds: max(m_u, m_v) <= rho <= m_u + m_v for any set */
	for (int i = 0; i < 200; i++) {
		double ux = sin(i * 1.3) * 9, vx = cos(i * 0.7) * 5, uy = sin(i * 2.1) * 3,
		       vy = cos(i * 0.3 + 1) * 7;
		double e = tmu_lod_rho_log2(E, ux, vx, uy, vy), m = tmu_lod_rho_log2(M, ux, vx, uy, vy);
		double mu = fmax(fabs(ux), fabs(uy)), mv = fmax(fabs(vx), fabs(vy));
		CHECK(m <= e + 1e-12 && e <= log2(mu + mv) + 1e-12 && m >= e - 0.5 - 1e-12);
		double h = tmu_lod_rho_log2(H, ux, vx, uy, vy);
		CHECK(h <= e + 1e-12 && h >= e - 0.0431 - 1.0 / 256);
	}
	/* 3D: the w terms; without them the 2D value bit for bit */
	CHECK(tmu_lod_rho_log2_3d(M, 1, 2, 8, 0, 0, 3) == 3);
	CHECK(tmu_lod_rho_log2_3d(S, 1, 2, 8, 0, 0, 3) == 3);
	CHECK(tmu_lod_rho_log2_3d(E, 2, 3, 6, 0, 0, 0) == log2(7.0));
	CHECK(tmu_lod_rho_log2_3d(E, 3, 4, 0, 0, 1, 0) == tmu_lod_rho_log2(E, 3, 4, 0, 1));
}

/* softpipe's EWA level: 0.5 * fast_log2(Pmin2), Pmin2 >= Pmax2 / 16^2 */
TEST(lod_ewa_mesa_level_matches_softpipe_definition)
{
	/* Pmax2 = 16, Pmin2 = 1 + 1/1024 (mantissa 0.25/256 -> table[0]) */
	CHECK(tmu_lod_ewa_mesa(4, 0, 1, 1.0 / 32, 16) == 0);
	/* Pmin2 = 1 + 9/4096 (0.5625/256 -> table[1]) */
	CHECK(tmu_lod_ewa_mesa(4, 0, 1, 3.0 / 64, 16) == 0.5f * (float)table(1));
	/* the eccentricity clamp: 4096 / 256 = 16 */
	CHECK(tmu_lod_ewa_mesa(64, 0, 0, 1, 16) == 2);
	CHECK(tmu_lod_ewa_mesa(0, 0, 0, 0, 16) == 0.5f * -127.0f);
	/* through the filter: the formula picks it; trunc gives the level */
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	char err[200];
	CHECK(tmu_sampler_apply_spec(&smp, "ewa:lod=mesa", err, sizeof(err)) == 0);
	struct tmu_footprint fp;
	tmu_footprint_from_jacobian(4, 0, 1, 3.0 / 64, &fp);
	CHECK(tmu_ewa_lambda(&smp, &fp) == 0.5f * (float)table(1));
	smp.lod_formula = TMU_LOD_EXACT;
	CHECK(tmu_ewa_lambda(&smp, &fp) == log2(fp.pmin));
	/* maxcomp measures Pmin by its larger component: 1 */
	smp.lod_formula = TMU_LOD_MAXCOMP;
	CHECK(tmu_ewa_lambda(&smp, &fp) == 0);
}

static struct tmu_texture *flat(uint32_t n)
{
	char err[200];
	struct tmu_texture *t = tmu_texture_create(TMU_FORMAT_R8_UNORM, n, n, 0, err, sizeof(err));
	if (t) {
		for (size_t i = 0; i < (size_t)n * n; i++)
			t->level[0].data[i] = (uint8_t)(i * 37);
		tmu_texture_build_mips(t);
	}
	return t;
}

/* the plan's total weight at `level` */
static double level_weight(const struct tmu_plan *p, unsigned level)
{
	double w = 0;
	for (uint32_t i = 0; i < p->n_taps; i++)
		if (p->taps[i].level == level)
			w += p->taps[i].weight;
	return w;
}

static const struct tmu_plan *plan_of(struct tmu_unit **u, const char *spec,
				      const struct tmu_texture *tex, double ux, double vx,
				      double uy, double vy)
{
	char err[300];
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	if (tmu_sampler_apply_spec(&smp, spec, err, sizeof(err)) < 0)
		return NULL;
	tmu_unit_destroy(*u);
	*u = tmu_unit_create(&smp, tex, err, sizeof(err));
	struct tmu_request r = { .s = 0.5, .t = 0.5, .dsdx = ux / tex->width,
				 .dtdx = vx / tex->height, .dsdy = uy / tex->width,
				 .dtdy = vy / tex->height };
	float out[4];
	if (!*u || tmu_unit_sample(*u, &r, out) < 0)
		return NULL;
	return tmu_unit_last_plan(*u);
}

TEST(lod_formulas_in_trilinear_and_probe_plans)
{
	struct tmu_texture *tex = flat(64);
	struct tmu_unit *u = NULL;
	if (!CHECK(tex != NULL))
		return;
	/* trilinear, d/dx = (3, 4), d/dy = (0, 1) */
	const struct tmu_plan *p = plan_of(&u, "trilinear", tex, 3, 4, 0, 1);
	if (CHECK(p != NULL))
		CHECK_NEAR(level_weight(p, 3), log2(5.0) - 2, 1e-6);
	p = plan_of(&u, "trilinear:lod=maxcomp", tex, 3, 4, 0, 1);
	if (CHECK(p != NULL))
		CHECK(p->n_ops == 1 && p->taps[0].level == 2);   /* lambda = 2 exactly */
	p = plan_of(&u, "trilinear:lod=mesa", tex, 3, 4, 0, 1);
	if (CHECK(p != NULL))
		CHECK(p->n_ops == 1 && p->taps[0].level == 2);
	p = plan_of(&u, "trilinear:lod=hw", tex, 3, 4, 0, 1);
	if (CHECK(p != NULL))
		CHECK_NEAR(level_weight(p, 3), 0.28125, 1e-6);
	/* the probe, d/dx = (3, 4), d/dy = (0, 2): exact Pmax = 5, N = 3,
	 * lambda = log2(5/3); maxcomp Pmax = 4, Pmin = 2, N = 2, lambda = 1;
	 * mesa 0.5 fast_log2(25/9) = 0.5 (1 + table[100]) (25/9 = 2 (1 +
	 * 99.56/256)); hw 0.5 (1 + 0.38889) truncated to 177/256 */
	p = plan_of(&u, "aniso16", tex, 3, 4, 0, 2);
	if (CHECK(p != NULL)) {
		CHECK_EQ(p->n_ops, 6);
		CHECK_NEAR(level_weight(p, 1), log2(5.0 / 3), 1e-6);
	}
	p = plan_of(&u, "aniso16:lod=maxcomp", tex, 3, 4, 0, 2);
	if (CHECK(p != NULL))
		CHECK(p->n_ops == 2 && p->taps[0].level == 1);
	p = plan_of(&u, "aniso16:lod=mesa", tex, 3, 4, 0, 2);
	if (CHECK(p != NULL)) {
		CHECK_EQ(p->n_ops, 6);
		CHECK_NEAR(level_weight(p, 1), 0.5 * (1 + table(100)), 1e-6);
	}
	p = plan_of(&u, "aniso16:lod=hw", tex, 3, 4, 0, 2);
	if (CHECK(p != NULL)) {
		CHECK_EQ(p->n_ops, 6);
		CHECK_NEAR(level_weight(p, 1), 177.0 / 256, 1e-6);
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

TEST(lod_formula_spec_option_key_and_label)
{
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	CHECK(smp.lod_formula == TMU_LOD_EXACT);
	char err[300], label[64];
	CHECK(tmu_sampler_apply_spec(&smp, "me5:adaptive:lod=hw", err, sizeof(err)) == 0);
	CHECK(smp.lod_formula == TMU_LOD_HW);
	tmu_sampler_label(&smp, label, sizeof(label));
	CHECK(strcmp(label, "me5:adaptive:lod=hw") == 0);
	CHECK(tmu_sampler_apply_spec(&smp, "trilinear:lod=fast", err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "lod=exact|maxcomp|mesa|hw");
	smp.lod_formula = TMU_LOD_FORMULA_COUNT;
	CHECK(tmu_sampler_config_check(&smp, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "sampler.lod_formula");
}

/* EWA's edge: a magnified footprint (A = C = F = 1 after the +1 fix) centred
 * so that texels sit just outside Q = F: (11, 20) at Q = 1.0005 and (10, 19),
 * (10, 21) at Q = 1 + 6.25e-8, all below 1024/1023 = 1.000978 and in the box */
TEST(ewa_mesa_edge_reads_the_table_rim)
{
	struct tmu_texture *tex = flat(64);
	struct tmu_unit *u = NULL;
	if (!CHECK(tex != NULL))
		return;
	char err[300];
	const char *specs[2] = { "ewa", "ewa:mesa_edge" };
	unsigned want[2] = { 2, 5 };
	for (int k = 0; k < 2; k++) {
		struct tmu_sampler_config smp;
		tmu_sampler_config_default(&smp);
		if (!CHECK(tmu_sampler_apply_spec(&smp, specs[k], err, sizeof(err)) == 0))
			continue;
		CHECK(smp.ewa.edge == (k ? TMU_EWA_EDGE_MESA : TMU_EWA_EDGE_INSIDE));
		tmu_unit_destroy(u);
		u = tmu_unit_create(&smp, tex, err, sizeof(err));
		struct tmu_request r = { .s = (9.99975 + 0.5) / 64, .t = 20.5 / 64 };
		float out[4];
		if (!CHECK(u != NULL) || !CHECK(tmu_unit_sample(u, &r, out) == 0))
			continue;
		const struct tmu_plan *p = tmu_unit_last_plan(u);
		CHECK_EQ(p->n_taps, want[k]);
		double w_centre = 0, w_rim = 0;
		for (uint32_t i = 0; i < p->n_taps; i++) {
			if (p->taps[i].x == 10 && p->taps[i].y == 20)
				w_centre = p->taps[i].weight;
			if (p->taps[i].x == 11 && p->taps[i].y == 20)
				w_rim = p->taps[i].weight;
		}
		/* the rim's weight is table[1023] = expf(-2), the centre's table[0] */
		if (k == 1)
			CHECK_NEAR(w_rim / w_centre, expf(-2.0f), 1e-6);
	}
	tmu_unit_destroy(u);
	tmu_texture_destroy(tex);
}

/*
 * tmu_filter_aniso.c — the EXT_texture_filter_anisotropic probe
 * (docs/math.md 3): N trilinear lookups along the longer derivative (or the
 * ellipse's major axis with the eigen LOD), N = min(ceil(Pmax/Pmin), max_aniso),
 * lambda = log2(Pmax/N), each weighted 1/N.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tmu_filters.h"

/* Tap count from a ratio, clamped before any integer conversion. */
static unsigned tap_count(double ratio, const struct tmu_sampler_config *smp)
{
	unsigned n;
	if (!(ratio < (double)smp->max_aniso))
		n = smp->max_aniso;
	else
		n = (unsigned)ceil(ratio);
	if (n < 1)
		n = 1;
	if (smp->aniso_pow2) {
		unsigned p = 1;
		while (p < n)
			p <<= 1;
		n = p < smp->max_aniso ? p : smp->max_aniso;
	}
	return n;
}

void tmu_plan_aniso_grad(const struct tmu_plan_ctx *ctx, double s, double t,
			 double gxu, double gxv, double gyu, double gyv,
			 double weight, struct tmu_plan *plan)
{
	const struct tmu_sampler_config *smp = ctx->smp;
	const struct tmu_texture *tex = ctx->tex;
	double du, dv, lambda;
	unsigned n;
	if (smp->aniso_lod == TMU_ANISO_LOD_EIGEN) {
		struct tmu_footprint fp;
		tmu_footprint_from_jacobian(gxu, gxv, gyu, gyv, &fp);
		n = fp.r_minor > 0 ? tap_count(fp.r_major / fp.r_minor, smp) : smp->max_aniso;
		double rl = fp.r_major / smp->max_aniso;
		double r = fp.r_minor > rl ? fp.r_minor : rl;
		lambda = tmu_lod_clamp(smp, r > 0 ? log2(r) + smp->lod_bias : -1024.0);
		du = fp.r_major * cos(fp.theta);
		dv = fp.r_major * sin(fp.theta);
	} else {
		/* Exact: the same expressions as tmu_footprint, so an isotropic
		 * probe is bit-identical to the trilinear filter. The other
		 * formulas measure the lengths and take the log as tmu_lod.h
		 * says. */
		double px, py;
		tmu_lod_lengths(smp->lod_formula, gxu, gxv, gyu, gyv, &px, &py);
		double pmax = px > py ? px : py, pmin = px > py ? py : px;
		du = px >= py ? gxu : gyu;
		dv = px >= py ? gxv : gyv;
		if (!(pmax > 0.0)) {
			n = 1;
			lambda = tmu_lod_clamp(smp, tmu_lod_log2_len(smp->lod_formula, 0.0));
		} else {
			n = pmin > 0 ? tap_count(pmax / pmin, smp) : smp->max_aniso;
			lambda = tmu_lod_clamp(smp, tmu_lod_log2_len(smp->lod_formula, pmax / n) +
						       smp->lod_bias);
		}
	}
	uint16_t probe = (uint16_t)plan->n_probes++;
	double ds = du / tex->width, dt = dv / tex->height;
	tmu_plan_trilinear_line(plan, tex, smp, lambda, s, t, ds, dt, n, (float)(weight / n), probe);
}

static void tmu_plan_aniso_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
				  double s, double t, struct tmu_plan *plan)
{
	tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0, plan);
}

bool tmu_aniso_option(struct tmu_sampler_config *cfg, const char *opt)
{
	int v;
	if (strcmp(opt, "pow2") == 0) {
		cfg->aniso_pow2 = true;
		return true;
	}
	if ((v = tmu_name_find(tmu_aniso_lod_names, TMU_ANISO_LOD_COUNT, opt)) >= 0) {
		cfg->aniso_lod = (enum tmu_aniso_lod)v;
		return true;
	}
	return false;
}

static void aniso_defaults(struct tmu_sampler_config *cfg)
{
	cfg->max_aniso = 16;
	cfg->aniso_pow2 = false;
	cfg->aniso_lod = TMU_ANISO_LOD_EXT;
}

static int aniso_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen)
{
	if (cfg->max_aniso < 1 || cfg->max_aniso > 16) {
		snprintf(err, errlen, "sampler.max_aniso: out of range (got %u, expected 1..16)",
			 cfg->max_aniso);
		return -1;
	}
	if ((unsigned)cfg->aniso_lod >= TMU_ANISO_LOD_COUNT) {
		snprintf(err, errlen, "sampler: unknown enum value");
		return -1;
	}
	return 0;
}

static void aniso_count(struct tmu_sampler_config *cfg, unsigned n)
{
	cfg->max_aniso = n;
}

static void aniso_label(const struct tmu_sampler_config *cfg, char *buf, size_t n)
{
	snprintf(buf, n, "aniso%u%s%s", cfg->max_aniso, cfg->aniso_pow2 ? ":pow2" : "",
		 cfg->aniso_lod == TMU_ANISO_LOD_EIGEN ? ":eigen" : "");
}

#define OFF(field) offsetof(struct tmu_sampler_config, field)
/* The hardware probe's keys: the multi-ellipse filter uses them too. */
static const struct tmu_filter_key aniso_keys[] = {
	{ "sampler.max_aniso", TMU_KEY_U32, OFF(max_aniso), 1, 16, NULL, 0,
	  "hardware probe: largest tap count (A_hw of the multi-ellipse filter)" },
	{ "sampler.aniso_pow2", TMU_KEY_BOOL, OFF(aniso_pow2), 0, 0, NULL, 0,
	  "hardware probe: round the tap count up to a power of two" },
	{ "sampler.aniso_lod", TMU_KEY_ENUM, OFF(aniso_lod), 0, 0, tmu_aniso_lod_names,
	  TMU_ANISO_LOD_COUNT,
	  "hardware probe LOD: ext (EXT spec, longer derivative) or eigen (ellipse radii)" },
};

const struct tmu_filter_row tmu_filter_row_aniso = {
	.plan = tmu_plan_aniso_filter,
	.defaults = aniso_defaults,
	.check = aniso_check,
	.count = aniso_count,
	.option = tmu_aniso_option,
	.label = aniso_label,
	.keys = aniso_keys,
	.n_keys = sizeof(aniso_keys) / sizeof(aniso_keys[0]),
	.one_pass = true,
};

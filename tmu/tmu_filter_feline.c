/*
 * tmu_filter_feline.c — Feline (McCormack et al. 1999; docs/math.md 5): N
 * isotropic trilinear probes along the footprint's major axis, Gaussian
 * weighted (the multi-ellipse method with alpha = 1). The whole filter is
 * this file's row plus its line in the registry (TMU_FILTERS in
 * tmu/tmu_sampler.h): its parameter block, spec count, check, label and its
 * one key feline.n_max.
 */
#include <math.h>
#include <stdio.h>

#include "tmu_filters.h"

#define MAX_PROBES 32

static void feline_plan(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			double s, double t, struct tmu_plan *plan)
{
	const struct tmu_sampler_config *smp = ctx->smp;
	double a = fp->r_major > 1 ? fp->r_major : 1;
	double b = fp->r_minor > 1 ? fp->r_minor : 1;
	double n_f = 2.0 * a / b - 1.0;
	unsigned n_max = smp->feline.n_max;
	unsigned n = n_f >= n_max ? n_max : 2u * (unsigned)floor(n_f / 2.0) + 1u;
	if (n > n_max)
		n = n_max;
	if (n < n_f)
		b = 2.0 * a / (n + 1);
	double lambda = tmu_lod_clamp(smp, log2(b) + smp->lod_bias);
	double spacing = n > 1 ? 2.0 * (a - b) / (n - 1) : 0.0;
	double c = cos(fp->theta), sn = sin(fp->theta);
	double w[MAX_PROBES], sum = 0;
	int half = (int)(n - 1) / 2;
	for (int k = -half; k <= half; k++) {
		double x = k * spacing / a;   /* (m/2) spacing / a with m = 2k */
		w[k + half] = exp(-2.0 * x * x);
		sum += w[k + half];
	}
	plan->n_probes = n;
	for (int k = -half; k <= half; k++) {
		double off = k * spacing;
		tmu_plan_trilinear(plan, ctx->tex, smp, lambda, s + off * c / ctx->tex->width,
				   t + off * sn / ctx->tex->height, (float)(w[k + half] / sum),
				   (uint16_t)(k + half));
	}
}

static void feline_defaults(struct tmu_sampler_config *cfg)
{
	cfg->feline.n_max = 15;
}

static int feline_check(const struct tmu_sampler_config *cfg, char *err, size_t errlen)
{
	if (cfg->feline.n_max < 1 || cfg->feline.n_max > 31 || !(cfg->feline.n_max & 1)) {
		snprintf(err, errlen, "feline.n_max: bad value (got %u, expected an odd number 1..31)",
			 cfg->feline.n_max);
		return -1;
	}
	return 0;
}

/* "felineN" */
static void feline_count(struct tmu_sampler_config *cfg, unsigned n)
{
	cfg->feline.n_max = n;
}

static void feline_label(const struct tmu_sampler_config *cfg, char *buf, size_t n)
{
	snprintf(buf, n, "feline%u", cfg->feline.n_max);
}

static const struct tmu_filter_key feline_keys[] = {
	{ "feline.n_max", TMU_KEY_U32, offsetof(struct tmu_sampler_config, feline.n_max), 1, 31,
	  NULL, 0, "Feline: largest probe count, odd" },
};

const struct tmu_filter_row tmu_filter_row_feline = {
	.plan = feline_plan,
	.defaults = feline_defaults,
	.check = feline_check,
	.count = feline_count,
	.label = feline_label,
	.keys = feline_keys,
	.n_keys = sizeof(feline_keys) / sizeof(feline_keys[0]),
	.one_pass = true,
};

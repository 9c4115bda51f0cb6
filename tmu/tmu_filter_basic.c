/*
 * tmu_filter_basic.c — nearest, bilinear and trilinear planners
 * (docs/math.md section 2).
 */
#include "tmu_filters.h"

#include <math.h>

double tmu_lod_isotropic(const struct tmu_footprint *fp, const struct tmu_sampler_config *smp)
{
	if (smp->lod_formula == TMU_LOD_EXACT) {
		if (!(fp->pmax > 0.0))
			return -1024.0;
		return log2(fp->pmax) + smp->lod_bias;
	}
	return tmu_lod_rho_log2(smp->lod_formula, fp->ux, fp->vx, fp->uy, fp->vy) + smp->lod_bias;
}

unsigned tmu_level_nearest(double lambda, unsigned levels)
{
	if (!(lambda > 0.5))
		return 0;
	double l = ceil(lambda + 0.5) - 1.0;
	if (l >= (double)(levels - 1))
		return levels - 1;
	return (unsigned)l;
}

static unsigned select_level(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp)
{
	if (ctx->smp->mip == TMU_MIP_NONE)
		return 0;
	return tmu_level_nearest(tmu_lod_clamp(ctx->smp, tmu_lod_isotropic(fp, ctx->smp)),
				 ctx->tex->levels);
}

/* The same for a given lambda (bias applied): an explicit-LOD request. */
static unsigned select_level_lod(const struct tmu_plan_ctx *ctx, double lambda)
{
	if (ctx->smp->mip == TMU_MIP_NONE)
		return 0;
	return tmu_level_nearest(lambda, ctx->tex->levels);
}

static void tmu_plan_nearest(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			     double s, double t, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_point(plan, ctx->tex, ctx->smp, select_level(ctx, fp), s, t, 1.0f, 0);
}

static void tmu_plan_bilinear_filter(const struct tmu_plan_ctx *ctx,
				     const struct tmu_footprint *fp, double s, double t, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_bilinear(plan, ctx->tex, ctx->smp, select_level(ctx, fp), s, t, 1.0f, 0);
}

static void tmu_plan_trilinear_filter(const struct tmu_plan_ctx *ctx,
				      const struct tmu_footprint *fp, double s, double t, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	tmu_plan_trilinear(plan, ctx->tex, ctx->smp,
			   tmu_lod_clamp(ctx->smp, tmu_lod_isotropic(fp, ctx->smp)), s, t, 1.0f, 0);
}

/* Explicit LOD (docs/math.md 10): the same lookups at the given lambda. */
static void nearest_lod(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_point(plan, ctx->tex, ctx->smp, select_level_lod(ctx, lambda), s, t, 1.0f, 0);
}

static void bilinear_lod(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			 struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_bilinear(plan, ctx->tex, ctx->smp, select_level_lod(ctx, lambda), s, t, 1.0f, 0);
}

void tmu_plan_lod_trilinear(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			    struct tmu_plan *plan)
{
	plan->n_probes = 1;
	tmu_plan_trilinear(plan, ctx->tex, ctx->smp, lambda, s, t, 1.0f, 0);
}

/* 3D textures (docs/math.md 11): the same level choice, lookups in 3D. */
static void nearest_3d(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
		       double r, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_point_3d(plan, ctx->tex, ctx->smp, select_level_lod(ctx, lambda), s, t, r, 1.0f, 0);
}

static void bilinear_3d(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			double r, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	plan->n_samples = 1;
	tmu_plan_linear_3d(plan, ctx->tex, ctx->smp, select_level_lod(ctx, lambda), s, t, r, 1.0f, 0);
}

static void trilinear_3d(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			 double r, struct tmu_plan *plan)
{
	plan->n_probes = 1;
	tmu_plan_trilinear_3d(plan, ctx->tex, ctx->smp, lambda, s, t, r, 1.0f, 0);
}

/* The isotropic filters' keys (sampler.mip, sampler.lod_bias) are the
 * sampler's own, not theirs. */
const struct tmu_filter_row tmu_filter_row_nearest = {
	.plan = tmu_plan_nearest, .plan_lod = nearest_lod, .plan_3d = nearest_3d,
};
const struct tmu_filter_row tmu_filter_row_bilinear = {
	.plan = tmu_plan_bilinear_filter, .plan_lod = bilinear_lod, .plan_3d = bilinear_3d,
	.one_pass = true,
};
const struct tmu_filter_row tmu_filter_row_trilinear = {
	.plan = tmu_plan_trilinear_filter, .plan_lod = tmu_plan_lod_trilinear,
	.plan_3d = trilinear_3d,
	.one_pass = true,
};

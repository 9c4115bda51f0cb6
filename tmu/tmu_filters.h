/*
 * tmu_filters.h — the filters as tap planners.
 *
 * Each planner turns one footprint at (s, t) into a tap plan; it never reads
 * texel values (that is the executor's job) and never touches memory models.
 * The texture unit picks one planner per sampler at create time.
 * Reference: FILTERS.md section 2 (point, bilinear, trilinear).
 */
#ifndef TMU_FILTERS_H
#define TMU_FILTERS_H

#include "tmu_footprint.h"
#include "tmu_plan.h"
#include "tmu_sampler.h"
#include "tmu_texture.h"

struct tmu_plan_ctx {
	const struct tmu_sampler_config *smp;
	const struct tmu_texture *tex;
};

typedef void (*tmu_planner_fn)(const struct tmu_plan_ctx *ctx,
			       const struct tmu_footprint *fp,
			       double s, double t, struct tmu_plan *plan);

/* LOD of the isotropic filters: log2(max(Px, Py)) + lod_bias, unclamped
 * (-inf-free: a zero footprint gives -1024). */
double tmu_lod_isotropic(const struct tmu_footprint *fp, double lod_bias);
/* Level for nearest-mip selection (GL 4.6 eq. 8.6), clamped to the chain:
 * 0 if lambda <= 1/2, else ceil(lambda + 1/2) - 1. */
unsigned tmu_level_nearest(double lambda, unsigned levels);

void tmu_plan_nearest(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
		      double s, double t, struct tmu_plan *plan);
void tmu_plan_bilinear_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			      double s, double t, struct tmu_plan *plan);
void tmu_plan_trilinear_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			       double s, double t, struct tmu_plan *plan);

#endif

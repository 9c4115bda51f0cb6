/*
 * tmu_filters.h — the filters as tap planners.
 *
 * Each planner turns one footprint at (s, t) into a tap plan; it never reads
 * texel values (that is the executor's job) and never touches memory models.
 * Each filter's planner is its row's (struct tmu_filter_row, tmu_sampler.h);
 * the texture unit picks one per sampler at create time. What is declared
 * here is shared between filters. References: docs/math.md, the section
 * each filter's file names (2 point, bilinear, trilinear; 3 EXT anisotropic
 * probe; 4 EWA and the ideal reference; 6 multi-ellipse).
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
	uint32_t frame;         /* frame index (temporal multi-ellipse) */
};

/* Largest EWA box (texels) a level may have before the planner moves one
 * level coarser, whatever ewa.max_texels says: keeps the ideal reference and
 * absurd footprints finite. Counted in tmu.ewa_cap_hits. */
#define TMU_EWA_HARD_CAP (1u << 22)

typedef void (*tmu_planner_fn)(const struct tmu_plan_ctx *ctx,
			       const struct tmu_footprint *fp,
			       double s, double t, struct tmu_plan *plan);

/* An explicit-LOD planner (a filter row's plan_lod): lambda is the
 * request's lod plus lod_bias, unclamped. */
typedef void (*tmu_lod_planner_fn)(const struct tmu_plan_ctx *ctx, double lambda,
				   double s, double t, struct tmu_plan *plan);

/* A 3D planner (a filter row's plan_3d): lambda with bias and min/max LOD
 * applied, from the 3D footprint or an explicit LOD. */
typedef void (*tmu_3d_planner_fn)(const struct tmu_plan_ctx *ctx, double lambda, double s,
				  double t, double r, struct tmu_plan *plan);

/* LOD of the isotropic filters: log2(rho) + lod_bias, unclamped, rho as
 * sampler.lod_formula computes it (exact: max(Px, Py); tmu_lod.h);
 * -inf-free: a zero footprint gives -1024 (-127 under mesa). */
double tmu_lod_isotropic(const struct tmu_footprint *fp, const struct tmu_sampler_config *smp);
/* GL 4.6 8.14's clamp of a biased lambda to [min_lod, max_lod] (NaN stays
 * NaN). Every filter applies it where it adds lod_bias, and so do explicit-LOD
 * requests; the defaults (-1000, 1000) leave every lambda a filter computes
 * at the same level. */
static inline double tmu_lod_clamp(const struct tmu_sampler_config *smp, double lambda)
{
	return lambda < smp->min_lod ? smp->min_lod : lambda > smp->max_lod ? smp->max_lod : lambda;
}
/* An explicit-LOD request's default plan (a filter row's plan_lod NULL):
 * one trilinear lookup at lambda (GL's LINEAR_MIPMAP_LINEAR), one probe. */
void tmu_plan_lod_trilinear(const struct tmu_plan_ctx *ctx, double lambda, double s, double t,
			    struct tmu_plan *plan);
/* Level for nearest-mip selection (GL 4.6 eq. 8.6), clamped to the chain:
 * 0 if lambda <= 1/2, else ceil(lambda + 1/2) - 1. */
unsigned tmu_level_nearest(double lambda, unsigned levels);

/*
 * One EXT hardware anisotropic probe with explicit gradients (textureGrad
 * semantics): gx = (gxu, gxv) and gy = (gyu, gyv) are the screen-x and
 * screen-y derivative vectors in level-0 texels. Emits N trilinear lookups of
 * weight `weight / N` and counts one probe.
 */
void tmu_plan_aniso_grad(const struct tmu_plan_ctx *ctx, double s, double t,
			 double gxu, double gxv, double gyu, double gyv,
			 double weight, struct tmu_plan *plan);

/* The hardware probe's spec options (pow2, ext, eigen), which the
 * multi-ellipse filter's spec accepts too. */
bool tmu_aniso_option(struct tmu_sampler_config *cfg, const char *opt);

/* The multi-ellipse geometry of docs/math.md 6 for a footprint (exposed for
 * tests): probe count, minor radius used, spacing along the major axis. */
struct tmu_me_geometry {
	bool single;            /* R_major <= alpha R_minor: one ordinary probe */
	unsigned n;             /* probes */
	double n_f;             /* probes needed to cover without blurring */
	double r;               /* minor radius of each probe, level-0 texels */
	double delta;           /* spacing of the probe centres, level-0 texels */
	double r_major;
};
void tmu_me_geometry(const struct tmu_sampler_config *smp, const struct tmu_footprint *fp,
		     unsigned n_max, enum tmu_me_mode mode, struct tmu_me_geometry *g);

/* EWA's lambda (bias added, not clamped) from ewa.level, ewa.max_aniso and
 * sampler.lod_formula: log2(max(lo, hi / max_aniso)) with (hi, lo) the
 * formula's (Pmax, Pmin) or the radii (eigen); Mesa's level with the mesa
 * formula is softpipe's computation bit for bit (tmu_lod_ewa_mesa). */
double tmu_ewa_lambda(const struct tmu_sampler_config *smp, const struct tmu_footprint *fp);

/* EWA Gaussian weight of a normalised radius q = Q/F in [0, 1): exp(-2 q)
 * exactly, or from Mesa's 1024-entry table. */
double tmu_ewa_weight(double q, enum tmu_ewa_weights kind);

#endif

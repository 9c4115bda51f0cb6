/*
 * tmu_plan.h — the tap plan: the fixed sequence of texel reads a filter turns
 * one request into, grouped into operations.
 *
 * A tap is one weighted texel read (level, x, y, weight), with x and y already
 * wrapped into the level. Taps are grouped into ops: a bilinear op is the 2x2
 * quad of one bilinear lookup (4 taps, order (x0,y0) (x1,y0) (x0,y1) (x1,y1));
 * a point op is one texel (nearest filtering, EWA, a texel fetch); a gather is
 * a bilinear op executed by tmu_plan_execute_gather. Ops are what the memory
 * model coalesces and what the timed pipeline issues at its rate. Weights of a
 * plan sum to 1 (within float rounding); the executor needs no normalisation.
 * A lookup (sample) is one nearest/bilinear/trilinear evaluation at one
 * position; a probe is one anisotropic probe (a line of lookups). The same plan
 * drives the image and the memory traffic.
 */
#ifndef TMU_PLAN_H
#define TMU_PLAN_H

#include <stdbool.h>
#include <stdint.h>

#include "tmu_sampler.h"
#include "tmu_texture.h"

struct tmu_tap {
	uint32_t x, y;      /* texel, wrapped: x < level width, y < level height */
	float weight;       /* >= 0 for the box and tent filters */
	uint16_t level;     /* mip level */
	uint16_t z;         /* slice of the level: array layer, cube face, 3D slice; 0 for 2D */
};

struct tmu_op {
	uint32_t first;     /* index of the first tap */
	uint16_t count;     /* 4 (bilinear op) or 1 (point op) */
	uint16_t probe;     /* probe the op belongs to, 0-based */
};

struct tmu_plan {
	struct tmu_tap *taps;
	struct tmu_op *ops;
	uint32_t n_taps, cap_taps;
	uint32_t n_ops, cap_ops;
	uint32_t n_samples;     /* nearest/bilinear/trilinear lookups */
	uint32_t n_probes;      /* anisotropic probes (1 for isotropic filters) */
	uint32_t n_bilinear;    /* ops with 4 taps */
	uint32_t n_point;       /* ops with 1 tap */
	uint32_t ewa_cap_hits;  /* EWA levels moved coarser by the texel cap */
	bool oom;               /* a push failed to grow the arrays */
};

void tmu_plan_init(struct tmu_plan *p);
void tmu_plan_free(struct tmu_plan *p);
/* Empties the plan, keeping its storage. */
void tmu_plan_reset(struct tmu_plan *p);

/* Wraps a texel index into [0, n) by the wrap mode. */
uint32_t tmu_wrap_coord_any(int64_t i, uint32_t n, enum tmu_wrap mode);
static inline uint32_t tmu_wrap_coord(int64_t i, uint32_t n, enum tmu_wrap mode)
{
	if (mode == TMU_WRAP_REPEAT && !(n & (n - 1)))
		return (uint32_t)(i & (int64_t)(n - 1));   /* two's complement: a power of two wraps by mask */
	return tmu_wrap_coord_any(i, n, mode);
}

/* Emits one point op: the texel of the level that contains normalised
 * (s, t), i.e. (floor(s * width_k), floor(t * height_k)) wrapped, times weight. */
void tmu_plan_point(struct tmu_plan *p, const struct tmu_texture *tex,
		    const struct tmu_sampler_config *smp, unsigned level,
		    double s, double t, float weight, uint16_t probe);
/* Emits one point op reading texel (x, y) of a level (wrapped here). */
void tmu_plan_texel(struct tmu_plan *p, const struct tmu_sampler_config *smp,
		    const struct tmu_level *l, unsigned level, int64_t x, int64_t y,
		    float weight, uint16_t probe);
/* Emits one bilinear op at normalised (s, t) on a level, times weight. */
void tmu_plan_bilinear(struct tmu_plan *p, const struct tmu_texture *tex,
		       const struct tmu_sampler_config *smp, unsigned level,
		       double s, double t, float weight, uint16_t probe);
/* Emits a trilinear lookup at LOD lambda (bias already applied; clamped here):
 * one bilinear op when lambda <= 0, lambda >= levels - 1 or its fraction is 0,
 * otherwise two blended by the fraction. Counts one sample. */
void tmu_plan_trilinear(struct tmu_plan *p, const struct tmu_texture *tex,
			const struct tmu_sampler_config *smp, double lambda,
			double s, double t, float weight, uint16_t probe);

/* The same as n tmu_plan_trilinear calls at (s + ds * off, t + dt * off),
 * off = i / (n + 1) - 0.5 for i = 1..n (an anisotropic probe's line of
 * lookups), with the level choice made once. */
void tmu_plan_trilinear_line(struct tmu_plan *p, const struct tmu_texture *tex,
			     const struct tmu_sampler_config *smp, double lambda, double s,
			     double t, double ds, double dt, unsigned n, float weight, uint16_t probe);

/* Accumulates a plan: sum of weight * decoded texel, in double. */
void tmu_plan_execute(const struct tmu_plan *p, const struct tmu_texture *tex,
		      float rgba[4]);

/*
 * A gather op (textureGather, docs/math.md 10) is planned as a bilinear op —
 * the same 4 taps in quad order, the same bilinear weights, counted as one
 * bilinear op — but executed by this function instead of being blended: it
 * writes component comp (0..3) of the plan's first op's four decoded texels,
 * in GL's order (i0j1, i1j1, i1j0, i0j0), i.e. taps 2, 3, 1, 0. The weights
 * are not used (tmu_plan_execute on the same plan gives the bilinear value).
 */
void tmu_plan_execute_gather(const struct tmu_plan *p, const struct tmu_texture *tex,
			     unsigned comp, float out[4]);

#endif

/*
 * tmu_plan.h — the tap plan: the fixed sequence of texel reads a filter turns
 * one request into, grouped into operations.
 *
 * A tap is one weighted texel read (level, x, y, z, weight), with x and y
 * already wrapped into the level and z its slice (array layer, cube face, 3D
 * slice; 0 for 2D). Taps are grouped into ops: a bilinear op is the 2x2
 * quad of one bilinear lookup (4 taps, order (x0,y0) (x1,y0) (x0,y1) (x1,y1));
 * a point op is one texel (nearest filtering, EWA, a texel fetch); a gather is
 * a bilinear op executed by tmu_plan_execute_gather. Ops are what the memory
 * model coalesces and what the timed pipeline issues at its rate. Weights of a
 * plan and its border_weight sum to 1 (within float rounding); the executor
 * needs no normalisation. Clamp-to-border (docs/math.md 11): a tap outside
 * the level keeps the clamped texel's address with weight 0 and its weight
 * goes to border_weight; the executor adds border_weight * the border
 * colour. The memory model still reads the clamped texel (a shortcut).
 * A lookup (sample) is one nearest/bilinear/trilinear evaluation at one
 * position; a probe is one anisotropic probe (a line of lookups). The same plan
 * drives the image and the memory traffic.
 */
#ifndef TMU_PLAN_H
#define TMU_PLAN_H

#include <stdbool.h>
#include <stdint.h>

#include "tmu_op.h"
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

/*
 * A set of texels for counting a request's distinct ones: open addressing
 * over (stamp << 43 | key), an entry valid when its stamp is the current
 * request's, so a request starts by bumping the stamp (clearing once every
 * 2^21 requests). A key packs a texel into 43 bits: level < 16, y and x <
 * 2^14 = TMU_MAX_DIM in the low 32 (level << 28 | y << 14 | x), z < 2^11 =
 * TMU_MAX_LAYERS above them. The table stays at most half full: it grows
 * (keeping the current request's entries) when a request needs more.
 */
#define TMU_TEXEL_KEY_BITS 43
struct tmu_texel_set {
	uint64_t *slot;
	uint32_t cap, bits;     /* cap = 1 << bits slots, or 0 before the first request */
	uint32_t stamp;         /* the current request's, >= 1 */
	uint32_t n;             /* distinct texels of the current request */
};

/* Starts a request of up to `expect` texels (the table sized for them; more
 * grow it): 0, or -1 out of memory. */
int tmu_texel_set_begin(struct tmu_texel_set *s, uint32_t expect);
/* Doubles the table, keeping the current request's entries: 0 or -1. */
int tmu_texel_set_grow(struct tmu_texel_set *s);
void tmu_texel_set_free(struct tmu_texel_set *s);

/* Adds texel `key` (2D: z is not read when !sliced) to the current request:
 * 1 if it is new, 0 if it was there, -1 if the table could not grow. */
static inline int tmu_texel_set_add(struct tmu_texel_set *s, uint32_t key, uint32_t z, bool sliced)
{
	if (__builtin_expect(2 * (s->n + 1) > s->cap, 0) && tmu_texel_set_grow(s) < 0)
		return -1;
	uint64_t e = (uint64_t)s->stamp << TMU_TEXEL_KEY_BITS | (sliced ? (uint64_t)z << 32 : 0) | key;
	uint32_t h = ((sliced ? key + z * 0x85ebca6bu : key) * 0x9e3779b1u) >> (32 - s->bits);
	uint32_t mask = s->cap - 1;
	for (;;) {
		uint64_t v = s->slot[h];
		if (v == e)
			return 0;
		if ((v >> TMU_TEXEL_KEY_BITS) != s->stamp) {
			s->slot[h] = e;
			s->n++;
			return 1;
		}
		h = (h + 1) & mask;
	}
}

/*
 * The one-pass road (docs/performance.md, "The one-pass core"). A plan whose
 * `pass` is set takes each plain bilinear op (a 2D texture of 8-bit texels,
 * no edge path) through planning, addressing, counting and blending in one
 * step: its four texels are added to pass->sum in tap order (the sums
 * tmu_plan_execute makes, so the same result to the bit), their keys into
 * pass->set, their addresses (the layout's column + row tables) into
 * ops[] (and adr[]) at the op's index; no tap or op is stored (the plan's
 * counts are kept; taps[] and ops[] are not written). Any other op (a point
 * op, the edge path) or an op past `cap` sets `off`: the caller plans the
 * request again without the pass (tmu_unit does). The road keys and
 * addresses texels without a slice: its caller sets it only for a 2D
 * texture of one slice (tmu_unit_set_pass refuses the others).
 */
struct tmu_pass {
	/* the unit's, set once */
	const uint64_t *const *col, *const *row;   /* per level; NULL: no addresses */
	const double *dec, *dec_a;                  /* the texture's decode tables */
	bool r8;                                    /* one byte a texel (R8), else four */
	/* the request's */
	struct tmu_texel_set *set;                  /* NULL: distinct texels not counted */
	struct tmu_pipe_op *ops;                    /* the ops' addresses (col set) */
	uint64_t (*adr)[4];                         /* the same packed, or NULL */
	uint32_t cap;                               /* entries of ops[] (and adr[]) */
	bool off;                                   /* left the road: plan again */
	bool oom;                                   /* the set could not grow */
	double sum[4];                              /* the blend, in tap order */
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
	uint16_t slice;         /* z of the taps the lookups emit: array layer, cube
				   face, 3D slice; the caller sets it after
				   tmu_plan_reset (which sets 0, a 2D texture's) */
	uint8_t border_quad;    /* bit k: tap k of the last 4-tap op lay outside a
				   clamp-to-border level (a gather returns the
				   border colour's component for it) */
	double border_weight;   /* weight of the border colour, >= 0 */
	float border[4];        /* the sampler's border colour (linear RGBA), copied
				   when border_weight grows */
	struct tmu_pass *pass;  /* the one-pass road (above), or NULL; the caller
				   sets it after tmu_plan_reset (which clears it) */
	bool passed;            /* the plan went by the road: taps[] and ops[] were
				   not written (its caller says so) */
	bool distinct;          /* every tap is a texel of its own (no count needed):
				   true after tmu_plan_reset, false after any op
				   but tmu_plan_point_wrapped's, whose caller clears
				   it unless it knows (EWA: a level's rows, once) */
	uint32_t distinct_levels; /* bit k: level k's texels are in, all distinct */
};

void tmu_plan_init(struct tmu_plan *p);
void tmu_plan_free(struct tmu_plan *p);
/* Empties the plan, keeping its storage. */
void tmu_plan_reset(struct tmu_plan *p);

/* Wraps a texel index into [0, n) by the wrap mode (border: clamped, the
 * address a border tap keeps). */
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
/* Whether lookups on tex with smp take the edge path (a cube map, or
 * clamp-to-border on s or t: docs/math.md 11) rather than the plain wrap. */
bool tmu_plan_edge_path(const struct tmu_texture *tex, const struct tmu_sampler_config *smp);
/* Emits one point op reading texel (x, y) of a level (wrapped here; on a
 * cube map, clamped to the face or, seamless, taken from the adjacent face).
 * edge must be tmu_plan_edge_path(tex, smp), which a caller emitting many
 * texels (EWA) computes once. */
void tmu_plan_texel(struct tmu_plan *p, const struct tmu_texture *tex,
		    const struct tmu_sampler_config *smp, unsigned level, int64_t x, int64_t y,
		    float weight, uint16_t probe, bool edge);
/*
 * A row of point ops without a call a texel (EWA's inner loop): room for
 * `count` more point ops (false, and oom set, if the arrays cannot grow),
 * then tmu_plan_point_wrapped for each, which emits what tmu_plan_texel
 * emits off the edge path for texel (x, y) of a level, x and y already
 * wrapped into it (tmu_wrap_coord). Not on the one-pass road.
 */
bool tmu_plan_reserve_points(struct tmu_plan *p, uint32_t count);
static inline void tmu_plan_point_wrapped(struct tmu_plan *p, unsigned level, uint32_t x,
					  uint32_t y, float weight, uint16_t probe)
{
	p->taps[p->n_taps] = (struct tmu_tap){ x, y, weight, (uint16_t)level, p->slice };
	p->ops[p->n_ops++] = (struct tmu_op){ p->n_taps, 1, probe };
	p->n_taps += 1;
	p->n_point++;
}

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

/*
 * 3D textures (docs/math.md 11), the slice coordinate r wrapped by wrap_r:
 * the point op at texel (floor(s Wk), floor(t Hk), floor(r Dk)) of level k;
 * linear in 3D at level k: bilinear ops at slices z0 = floor(r Dk - 1/2) and
 * z1 = z0 + 1 weighted 1 - c and c (c the fraction), always two ops; and
 * trilinear: that at floor(lambda) and floor(lambda) + 1 blended as
 * tmu_plan_trilinear blends (lambda with bias and min/max LOD applied),
 * counting one sample. Each leaves p->slice at the last slice emitted.
 */
void tmu_plan_point_3d(struct tmu_plan *p, const struct tmu_texture *tex,
		       const struct tmu_sampler_config *smp, unsigned level,
		       double s, double t, double r, float weight, uint16_t probe);
void tmu_plan_linear_3d(struct tmu_plan *p, const struct tmu_texture *tex,
			const struct tmu_sampler_config *smp, unsigned level,
			double s, double t, double r, float weight, uint16_t probe);
void tmu_plan_trilinear_3d(struct tmu_plan *p, const struct tmu_texture *tex,
			   const struct tmu_sampler_config *smp, double lambda,
			   double s, double t, double r, float weight, uint16_t probe);

/* Accumulates a plan: sum of weight * decoded texel, in double, plus
 * border_weight * the border colour. */
void tmu_plan_execute(const struct tmu_plan *p, const struct tmu_texture *tex,
		      float rgba[4]);

/*
 * A gather op (textureGather, docs/math.md 10) is planned as a bilinear op —
 * the same 4 taps in quad order, the same bilinear weights, counted as one
 * bilinear op — but executed by this function instead of being blended: it
 * writes component comp (0..3) of the plan's first op's four decoded texels,
 * in GL's order (i0j1, i1j1, i1j0, i0j0), i.e. taps 2, 3, 1, 0 (a tap
 * outside a clamp-to-border level gives the border colour's component). The weights
 * are not used (tmu_plan_execute on the same plan gives the bilinear value).
 */
void tmu_plan_execute_gather(const struct tmu_plan *p, const struct tmu_texture *tex,
			     unsigned comp, float out[4]);

#endif

/*
 * tmu_op.h — the ops of one pixel as the memory side sees them (element
 * addresses per op) and the order a texture unit issues the ops of a 2x2
 * quad. Shared by the functional address stage (tmu_mem), which presents
 * the L1 the same stream, and the timed pipeline (tmu_pipe), whose tap
 * sequencer issues in this order; neither needs the other's header.
 *
 * Models: four lanes in lockstep, each issuing up to bops / 4 bilinear ops
 * (a point op a quarter of one) per cycle. Leaves out: everything timed.
 */
#ifndef TMU_OP_H
#define TMU_OP_H

#include <stdint.h>

/* One op as the pipeline sees it: the element addresses of its texels. */
struct tmu_pipe_op {
	uint64_t addr[4];
	uint64_t fill[4];              /* decode-on-fill: each texel's block address */
	uint8_t count;                 /* 4 bilinear, 1 point */
	/* the op's texture's element sizes (a run binds textures of different
	 * formats); 0 = the pipeline's elem_bytes and fill_bytes */
	uint16_t elem_bytes, fill_bytes;
};

/* One pixel (request): its ops in plan order. */
struct tmu_pipe_pixel {
	uint32_t id;                   /* the caller's (handed back at retire) */
	uint32_t n_ops;
	const struct tmu_pipe_op *ops; /* valid until the next source call */
	/* The pipeline's own buffer for this pixel's ops (buf_cap entries):
	 * a source may write the ops there, growing it with tmusim_realloc (and
	 * updating buf and buf_cap), and point ops at it, which saves a copy. */
	struct tmu_pipe_op *buf;
	uint32_t buf_cap;
};

/* Quarter-op cost of an op: a bilinear op 4, a point op 1. */
static inline uint32_t tmu_pipe_op_cost(const struct tmu_pipe_op *o)
{
	return o->count == 4 ? 4 : 1;
}

/*
 * The order the sequencer issues the ops of a quad of n (1..4) pixels: cycle
 * by cycle, lane by lane, each lane up to bops/4 bilinear ops (a point op a
 * quarter of one). Calls fn(ctx, lane, op index) in that order and returns
 * the quad's cycles. Functional mode uses it so both modes present the L1
 * the same stream.
 */
uint32_t tmu_pipe_quad_order(const struct tmu_pipe_pixel *px, unsigned n, uint32_t bops,
			     void (*fn)(void *ctx, unsigned lane, uint32_t op), void *ctx);

/* One cycle of that order: the ops lane l issues from cursor[l] (end[l] is
 * set past them); returns the total number of ops. The sequencer's step. */
uint32_t tmu_pipe_quad_cycle(const struct tmu_pipe_op *const *ops, const uint32_t *n_ops,
			     unsigned n, uint32_t bops, const uint32_t *cursor, uint32_t *end);

#endif

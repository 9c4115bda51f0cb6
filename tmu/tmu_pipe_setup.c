/*
 * tmu_pipe_setup.c — setup: takes quads (four consecutive requests of the
 * unit's stream) at quads_per_clock into the quad FIFO, with the pixels' tap
 * plans; at most warps_in_flight warps between setup and retire.
 */
#include "tmu_pipe_int.h"

#include <stdlib.h>
#include <string.h>

/* Takes a source pixel into its slot (whose buffer the source was offered):
 * copies its ops unless they are already there. Returns 0 or -1 (out of
 * memory). */
static int take_pixel(struct tmu_pipe *p, const struct tmu_pipe_pixel *in, uint64_t now)
{
	struct pix *x = pix_at(p, p->px_setup);
	x->ops = in->buf;
	x->cap_ops = in->buf_cap;
	if (in->ops != x->ops && in->n_ops > x->cap_ops) {
		uint32_t ncap = in->n_ops > 2 * x->cap_ops ? in->n_ops : 2 * x->cap_ops;
		struct tmu_pipe_op *n = realloc(x->ops, ncap * sizeof(*n));
		if (!n)
			return -1;
		x->ops = n;
		x->cap_ops = ncap;
	}
	if (in->n_ops && in->ops != x->ops)
		memcpy(x->ops, in->ops, in->n_ops * sizeof(*x->ops));
	x->n_ops = in->n_ops;
	x->id = in->id;
	x->l1_misses = x->l1_accesses = 0;
	x->setup_cycle = now;
	x->ops_left = in->n_ops;
	x->done_cycle = now;
	p->px_setup++;
	return 0;
}

void tmu_pipe_setup_step(struct tmu_pipe *p, uint64_t now)
{
	for (uint32_t q = 0; q < p->cfg->quads_per_clock && !p->src_done; q++) {
		if (ring_full(&p->quads)) {
			stall(p, TMU_STALL_SETUP_QUAD_FIFO);
			return;
		}
		if (p->px_setup + 4 - p->px_retired > p->px_cap) {
			stall(p, TMU_STALL_SETUP_WARPS);
			return;
		}
		struct quad quad = { p->px_setup, 0 };
		while (quad.n < 4) {
			struct pix *x = pix_at(p, p->px_setup);
			struct tmu_pipe_pixel in = { .buf = x->ops, .buf_cap = x->cap_ops };
			int r = p->src(p->ctx, p->id, &in);
			/* the source may have grown the slot's buffer */
			x->ops = in.buf;
			x->cap_ops = in.buf_cap;
			if (r < 0 || (r > 0 && take_pixel(p, &in, now) < 0)) {
				p->failed = true;
				return;
			}
			if (r == 0) {
				p->src_done = true;
				break;
			}
			quad.n++;
		}
		if (quad.n) {
			ring_push(&p->quads, &quad);
			p->progress = true;
		}
	}
}

/*
 * tmu_pipe_setup.c — setup: takes quads (four consecutive requests of the
 * unit's stream) at quads_per_clock into the quad FIFO, with the pixels' tap
 * plans; at most warps_in_flight warps between setup and retire.
 */
#include "tmu_pipe_int.h"

#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

/* Takes a source pixel into its slot; its ops into the slot's op buffer
 * unless the source wrote them there. Returns 0 or -1 (out of memory). */
static int take_pixel(struct tmu_pipe_unit *p, const struct tmu_pipe_pixel *in, uint64_t now)
{
	struct pix *x = pix_at(p, p->px_setup);
	uint32_t b = (uint32_t)(p->px_setup & (p->n_bufs - 1));
	p->bufs[b] = in->buf;
	p->buf_cap[b] = in->buf_cap;
	if (in->ops != in->buf) {
		if (in->n_ops > p->buf_cap[b]) {
			uint32_t ncap = in->n_ops > 2 * p->buf_cap[b] ? in->n_ops : 2 * p->buf_cap[b];
			struct tmu_pipe_op *n = tmusim_realloc(p->bufs[b], ncap * sizeof(*n));
			if (!n)
				return -1;
			p->bufs[b] = n;
			p->buf_cap[b] = ncap;
		}
		if (in->n_ops)
			memcpy(p->bufs[b], in->ops, in->n_ops * sizeof(*in->ops));
	}
	x->ops = p->bufs[b];
	x->n_ops = in->n_ops;
	x->id = in->id;
	x->l1_misses = x->l1_accesses = 0;
	x->setup_cycle = now;
	x->ops_left = in->n_ops;
	x->done_cycle = now;
	p->px_setup++;
	PIPE_TRACE(p, now, TMU_STAGE_SETUP, TMU_EV_SETUP, UINT64_MAX, in->id, 0);
	return 0;
}

/* Setup from the quads the host pushed (no source). */
static void setup_pushed(struct tmu_pipe_unit *p, uint64_t now)
{
	for (uint32_t q = 0; q < p->cfg->quads_per_clock && !p->src_done; q++) {
		if (!p->inq_n) {
			if (p->input_ended) {
				p->src_done = true;
				p->progress = true;   /* retire may now close a partial warp */
			}
			return;
		}
		if (ring_full(&p->quads)) {
			stall(p, TMU_STALL_SETUP_QUAD_FIFO);
			return;
		}
		if (p->px_setup + 4 - p->px_retired > p->px_cap) {
			stall(p, TMU_STALL_SETUP_WARPS);
			return;
		}
		const struct in_quad *iq = &p->inq[p->inq_head];
		struct quad quad = { p->px_setup, 0 };
		for (uint32_t l = 0; l < iq->n; l++) {
			uint32_t b = (uint32_t)(p->px_setup & (p->n_bufs - 1));
			struct tmu_pipe_pixel in = { iq->px[l].id, iq->px[l].n_ops, iq->px[l].buf,
						     p->bufs[b], p->buf_cap[b] };
			if (take_pixel(p, &in, now) < 0) {
				p->failed = true;
				return;
			}
			quad.n++;
		}
		if (++p->inq_head == p->inq_cap)
			p->inq_head = 0;
		p->inq_n--;
		ring_push(&p->quads, &quad);
		p->progress = true;
	}
}

void tmu_pipe_setup_step(struct tmu_pipe_unit *p, uint64_t now)
{
	if (!p->src) {
		setup_pushed(p, now);
		return;
	}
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
			uint32_t b = (uint32_t)(p->px_setup & (p->n_bufs - 1));
			struct tmu_pipe_pixel in = { .buf = p->bufs[b], .buf_cap = p->buf_cap[b] };
			int r = p->src(p->ctx, p->id, &in);
			/* the source may have grown the buffer */
			p->bufs[b] = in.buf;
			p->buf_cap[b] = in.buf_cap;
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

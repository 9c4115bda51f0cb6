/*
 * tmu_pipe_filter.c — filter and accumulate: bilinear_ops_per_clock quads
 * (four times as many point reads) per cycle; a pixel is done
 * filter_latency cycles after its last op. The arithmetic itself was done
 * by the functional filter: this stage only times it.
 */
#include "tmu_pipe_int.h"

void tmu_pipe_filter_step(struct tmu_pipe_unit *p, uint64_t now)
{
	uint32_t budget = 4 * p->cfg->bilinear_ops_per_clock;
	while (!ring_empty(&p->filt)) {
		uint32_t id = *(uint32_t *)ring_peek(&p->filt);
		struct pop *op = &p->pool[id];
		uint32_t cost = op->count == 4 ? 4 : 1;
		if (cost > budget)
			break;
		budget -= cost;
		struct pix *x = &p->px[op->pixel];
		if (--x->ops_left == 0)
			x->done_cycle = now + p->cfg->filter_latency;
		PIPE_TRACE(p, now, TMU_STAGE_FILTER, TMU_EV_FILTER, op->seq, x->id, 0);
		ring_pop(&p->filt);
		p->free_ops[p->n_free++] = id;
		p->progress = true;
	}
}

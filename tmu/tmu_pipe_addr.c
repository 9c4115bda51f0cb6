/*
 * tmu_pipe_addr.c — address stage: the texel addresses of every op (the
 * layout was applied by the source, as the address arithmetic is pure) move
 * on to the tag stage one cycle later; up to 4 x bilinear_ops_per_clock ops
 * per cycle, more than the sequencer can issue.
 */
#include "tmu_pipe_int.h"

void tmu_pipe_addr_step(struct tmu_pipe_unit *p, uint64_t now)
{
	uint32_t budget = 4 * p->cfg->bilinear_ops_per_clock;
	while (budget && !ring_empty(&p->seq_out)) {
		if (ring_full(&p->tag_in)) {
			stall(p, TMU_STALL_ADDR_OP_FIFO);
			return;
		}
		uint32_t id = *(uint32_t *)ring_peek(&p->seq_out);
		ring_push(&p->tag_in, &id);
		PIPE_TRACE(p, now, TMU_STAGE_ADDR, TMU_EV_ADDR, p->pool[id].seq,
			   p->px[p->pool[id].pixel].id, 0);
		ring_pop(&p->seq_out);
		budget--;
		p->progress = true;
	}
}

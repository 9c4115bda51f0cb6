/*
 * tmu_pipe_retire.c — retire: the head warp (warp_pixels consecutive pixels
 * of the unit's stream) leaves when every one of its pixels is done; one
 * warp per cycle, in order. Waiting on a warp's slowest pixel is counted as
 * a stall: the cost of irregular per-pixel work.
 */
#include "tmu_pipe_int.h"

void tmu_pipe_retire_step(struct tmu_pipe_unit *p, uint64_t now)
{
	uint64_t first = p->px_retired, wp = p->cfg->warp_pixels;
	if (first == p->px_setup)
		return;
	uint64_t end = first + wp;
	if (p->px_setup < end) {
		if (!p->src_done)
			return;         /* the warp is still being set up */
		end = p->px_setup;
	}
	/* pixels before retire_scan were seen done (done stays done) */
	if (p->retire_scan < first)
		p->retire_scan = first;
	bool any_done = p->retire_scan > first;
	for (uint64_t s = p->retire_scan; s < end; s++) {
		const struct pix *x = pix_at(p, s);
		if (x->ops_left || x->done_cycle > now) {
			if (any_done)
				stall(p, TMU_STALL_RETIRE_WARP);
			if (!x->ops_left)
				wake_at(p, x->done_cycle);
			p->retire_scan = s;
			return;
		}
		any_done = true;
	}
	if (p->trace)
		for (uint64_t s = first; s < end; s++)
			PIPE_TRACE(p, now, TMU_STAGE_RETIRE, TMU_EV_RETIRE, UINT64_MAX,
				   pix_at(p, s)->id, 0);
	if (p->on_retire)
		for (uint64_t s = first; s < end; s++) {
			const struct pix *x = pix_at(p, s);
			p->on_retire(p->ctx, x->id, x->l1_accesses, x->l1_misses, x->setup_cycle,
				     x->done_cycle);
		}
	p->st.pixels += end - first;
	p->st.warps++;
	p->px_retired = end;
	p->progress = true;
}

/*
 * tmu_pipe_seq.c — tap sequencer: expands a quad's fixed tap plans into ops,
 * the four lanes in lockstep, bilinear_ops_per_clock / 4 bilinear ops (or
 * four times as many point ops) per lane per cycle. A quad holds the
 * sequencer until its slowest lane is done: irregular per-pixel workload
 * costs throughput here.
 */
#include "tmu_pipe_int.h"

#include <string.h>

/* Notes the active quad's lanes (their op lists and counts). */
static void lanes_of(struct tmu_pipe_unit *p)
{
	for (unsigned l = 0; l < 4; l++) {
		p->seq_ops[l] = NULL;
		p->seq_n_ops[l] = 0;
	}
	for (unsigned l = 0; l < p->seq_q.n; l++) {
		const struct pix *x = pix_at(p, p->seq_q.first + l);
		p->seq_ops[l] = x->ops;
		p->seq_n_ops[l] = x->n_ops;
	}
}

void tmu_pipe_seq_step(struct tmu_pipe_unit *p, uint64_t now)
{
	const struct tmu_pipe_op *const *ops = p->seq_ops;
	const uint32_t *n_ops = p->seq_n_ops;
	uint32_t end[4];
	if (!p->seq_active) {
		if (ring_empty(&p->quads))
			return;
		p->seq_q = *(struct quad *)ring_peek(&p->quads);
		ring_pop(&p->quads);
		p->seq_active = true;
		for (unsigned l = 0; l < 4; l++)
			p->seq_cursor[l] = 0;
		p->progress = true;
		p->st.quads++;
		/* a quad of bilinear ops only issues bops / 4 of them per lane per
		 * cycle: no need to weigh op by op */
		lanes_of(p);
		uint32_t bops = p->cfg->bilinear_ops_per_clock;
		bool bilinear = bops >= 4 && bops % 4 == 0;
		for (unsigned l = 0; l < p->seq_q.n && bilinear; l++)
			for (uint32_t i = 0; i < n_ops[l] && bilinear; i++)
				bilinear = ops[l][i].count == 4;
		p->seq_step_ops = bilinear ? bops / 4 : 0;
	}
	uint32_t count = 0;
	if (p->seq_step_ops) {
		for (unsigned l = 0; l < p->seq_q.n; l++) {
			uint32_t e = p->seq_cursor[l] + p->seq_step_ops;
			end[l] = e < n_ops[l] ? e : n_ops[l];
			count += end[l] - p->seq_cursor[l];
		}
	} else {
		count = tmu_pipe_quad_cycle(ops, n_ops, p->seq_q.n, p->cfg->bilinear_ops_per_clock,
					    p->seq_cursor, end);
	}
	if (ring_room(&p->seq_out) < count) {
		stall(p, TMU_STALL_SEQ_OP_FIFO);
		return;
	}
	/* the pool holds every op FIFO full at once (tmu_pipe_op_pool_size), so
	 * the room check above covers the pops below; an error if it did not */
	if (p->n_free < count) {
		p->why = "op pool exhausted: ops in flight beyond tmu_pipe_op_pool_size";
		p->failed = true;
		return;
	}
	for (unsigned l = 0; l < p->seq_q.n; l++) {
		for (uint32_t i = p->seq_cursor[l]; i < end[l]; i++) {
			const struct tmu_pipe_op *o = &ops[l][i];
			uint32_t id = p->free_ops[--p->n_free];
			struct pop *op = &p->pool[id];
			op->pixel = pix_index(p, p->seq_q.first + l);
			op->seq = p->next_op++;
			PIPE_TRACE(p, now, TMU_STAGE_SEQ, TMU_EV_ISSUE, op->seq, p->px[op->pixel].id, 0);
			op->count = o->count;
			op->elem_bytes = o->elem_bytes ? o->elem_bytes : (uint16_t)p->elem_bytes;
			op->fill_bytes = o->elem_bytes ? o->fill_bytes : (uint16_t)p->cfg->fill_bytes;
			op->cost_left = 0;
			if (o->count == 4)
				memcpy(op->addr, o->addr, sizeof(op->addr));
			else
				for (unsigned k = 0; k < o->count; k++)
					op->addr[k] = o->addr[k];
			if (op->fill_bytes)
				for (unsigned k = 0; k < o->count; k++)
					op->fill[k] = o->fill[k];
			ring_push(&p->seq_out, &id);
			p->st.ops++;
			if (o->count == 4)
				p->st.bilinear_ops++;
			else
				p->st.point_ops++;
		}
		p->seq_cursor[l] = end[l];
	}
	/* the analytic count (the quad's cycles in the sequencer without
	 * stalls) is the number of steps that issue: one per cycle's worth,
	 * and one for a quad without ops */
	p->st.seq_busy_cycles++;
	p->st.analytic_cycles++;
	p->progress = true;
	bool done = true;
	for (unsigned l = 0; l < p->seq_q.n; l++)
		done &= p->seq_cursor[l] == n_ops[l];
	if (done)
		p->seq_active = false;
}

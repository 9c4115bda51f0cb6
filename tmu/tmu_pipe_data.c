/*
 * tmu_pipe_data.c — data read: the op at the head of the fragment FIFO reads
 * the banked data array once all its lines are there (hits after the hit
 * latency, misses when their reorder-buffer entry is filled). The array
 * reads bilinear_ops_per_clock quads per cycle; an op whose texels collide
 * in a bank takes its array cycles (mem_hier's count) instead of one.
 */
#include "tmu_pipe_int.h"

/* True if every line of op is there at cycle now; else wake at the
 * earliest known arrival. */
static bool op_ready(struct tmu_pipe_unit *p, const struct pop *op, uint64_t now)
{
	uint64_t t = op->ready;
	bool known = true;
	for (unsigned i = 0; i < op->n_wait; i++) {
		const struct rob_slot *r = &p->rob[op->wait[i]];
		if (!r->used || r->gen != op->wait_gen[i])
			continue;   /* freed: its data was read, so it is in the L1 */
		if (r->runs_left)
			known = false;
		else if (r->ready > t)
			t = r->ready;
	}
	if (known && t <= now)
		return true;
	if (known)
		wake_at(p, t);
	return false;
}

static void free_slots(struct tmu_pipe_unit *p, const struct pop *op)
{
	for (unsigned i = 0; i < op->n_own; i++) {
		struct rob_slot *r = &p->rob[op->own[i]];
		tmu_hist_add(&p->st.hist_miss_latency, r->ready - r->tag_cycle);
		tmu_pipe_flight_del(p, r->line);
		r->used = false;
		r->gen++;
		p->rob_used--;
	}
}

void tmu_pipe_data_step(struct tmu_pipe_unit *p, uint64_t now)
{
	uint32_t budget = 4 * p->cfg->bilinear_ops_per_clock;
	bool conflict = false;
	while (budget && !ring_empty(&p->frag)) {
		uint32_t id = *(uint32_t *)ring_peek(&p->frag);
		struct pop *op = &p->pool[id];
		uint32_t unit = op->count == 4 ? 4 : p->cfg->point_op_quarters;
		if (!op->cost_left) {
			if (!op_ready(p, op, now)) {
				stall(p, TMU_STALL_DATA_WAIT);
				break;
			}
			op->cost_left = unit * op->array_cycles;
		}
		if (ring_full(&p->filt)) {
			stall(p, TMU_STALL_DATA_FILTER_FIFO);
			break;
		}
		uint32_t use = op->cost_left < budget ? op->cost_left : budget;
		conflict |= op->array_cycles > 1;   /* a cycle spent on a conflicting op */
		op->cost_left -= use;
		budget -= use;
		p->progress = true;
		if (op->cost_left)
			break;
		free_slots(p, op);
		PIPE_TRACE(p, now, TMU_STAGE_DATA, TMU_EV_READ, op->seq, p->px[op->pixel].id, 0);
		ring_push(&p->filt, &id);
		ring_pop(&p->frag);
	}
	if (conflict)
		stall(p, TMU_STALL_DATA_BANK);
}

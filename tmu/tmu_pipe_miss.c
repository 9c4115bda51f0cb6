/*
 * tmu_pipe_miss.c — miss handling: up to misses_per_clock fill requests per
 * cycle from the request FIFO to the memory port (the timed L2, or the
 * host's; one request per run of missing sectors of a line), when the port
 * can accept them.
 */
#include "tmu_pipe_int.h"

/* Sends one request; false if the port refused or failed (then p->failed). */
static bool send(struct tmu_pipe_unit *p, const struct miss_req *m, uint64_t addr, uint32_t size,
		 uint64_t now)
{
	const struct tmu_mem_port *port = p->port;
	if (!port->can_accept(port->ctx, addr, now)) {
		stall(p, TMU_STALL_MISS_L2_BUSY);
		return false;
	}
	struct tmu_mem_req req = { addr, size, ((uint64_t)p->id << 32) | m->slot };
	if (port->send(port->ctx, &req, now) < 0) {
		p->why = "the memory port failed a send (out of memory in the memory model)";
		p->failed = true;
		return false;
	}
	p->sent++;
	PIPE_TRACE(p, now, TMU_STAGE_MISS, TMU_EV_SEND, p->rob[m->slot].op, p->rob[m->slot].pixel_id, addr);
	return true;
}

void tmu_pipe_miss_step(struct tmu_pipe_unit *p, uint64_t now)
{
	uint32_t sent = 0;
	while (sent < p->cfg->misses_per_clock && !ring_empty(&p->reqs)) {
		struct miss_req *m = ring_peek(&p->reqs);
		if (m->n_blocks) {
			uint64_t b = m->blocks[m->next_block];
			if (!send(p, m, b, m->fill_bytes, now))
				return;
			if (++m->next_block == m->n_blocks)
				ring_pop(&p->reqs);
			sent++;
			p->progress = true;
			continue;
		}
		uint64_t s = (uint64_t)__builtin_ctzll(m->fetch), rest = ~(m->fetch >> s);
		uint64_t len = rest ? (uint64_t)__builtin_ctzll(rest) : 64 - s;
		uint64_t addr = m->line + s * p->l1_sector;
		if (!send(p, m, addr, (uint32_t)(len * p->l1_sector), now))
			return;
		m->fetch &= ~((len >= 64 ? UINT64_MAX : (1ull << len) - 1) << s);
		if (!m->fetch)
			ring_pop(&p->reqs);
		sent++;
		p->progress = true;
	}
}

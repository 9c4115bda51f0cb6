/*
 * tmu_pipe_tag.c — tag check: tags_per_clock L1 line lookups per cycle, in
 * op order (the functional cache, so hits and misses are those of the
 * functional mode for the same order). A miss takes a reorder-buffer entry
 * and a request-FIFO entry; a hit on a line still in flight waits for that
 * entry. The op goes on to the fragment FIFO at once (prefetching: tags run
 * ahead of data, Igehy et al. 1998); with the blocking miss path no op is
 * looked up while a miss is outstanding.
 */
#include "tmu_pipe_int.h"

#include <string.h>

static inline uint32_t distinct_lines(const struct tmu_pipe_unit *p, const struct pop *op)
{
	uint64_t seen[4];
	uint32_t n = 0;
	uint64_t mask = ~(uint64_t)(p->l1_line - 1);
	if (op->count == 4) {
		const uint64_t *a = op->addr;
		uint64_t q0 = a[0] & mask, q1 = a[1] & mask, q2 = a[2] & mask, q3 = a[3] & mask;
		return 1u + (q1 != q0) + (q2 != q0 && q2 != q1) + (q3 != q0 && q3 != q1 && q3 != q2);
	}
	for (unsigned k = 0; k < op->count; k++) {
		uint64_t l = op->addr[k] & mask;
		unsigned j = 0;
		while (j < n && seen[j] != l)
			j++;
		if (j == n)
			seen[n++] = l;
	}
	return n;
}

static inline uint32_t home(const struct tmu_pipe_unit *p, uint64_t key)
{
	return (uint32_t)((key * 0x9e3779b97f4a7c15ull) >> 40) & p->fl_mask;
}

void tmu_pipe_flight_add(struct tmu_pipe_unit *p, uint64_t line, uint32_t slot)
{
	uint32_t i = home(p, line + 1);
	while (p->fl_key[i])
		i = (i + 1) & p->fl_mask;
	p->fl_key[i] = line + 1;
	p->fl_slot[i] = slot;
}

uint32_t tmu_pipe_flight_find(const struct tmu_pipe_unit *p, uint64_t line)
{
	if (!p->rob_used)
		return PIPE_NONE;
	for (uint32_t i = home(p, line + 1); p->fl_key[i]; i = (i + 1) & p->fl_mask)
		if (p->fl_key[i] == line + 1)
			return p->fl_slot[i];
	return PIPE_NONE;
}

/* Linear-probing delete with backward shift. */
void tmu_pipe_flight_del(struct tmu_pipe_unit *p, uint64_t line)
{
	uint32_t i = home(p, line + 1);
	while (p->fl_key[i] != line + 1)
		i = (i + 1) & p->fl_mask;
	for (uint32_t j = i;;) {
		j = (j + 1) & p->fl_mask;
		if (!p->fl_key[j])
			break;
		uint32_t h = home(p, p->fl_key[j]);
		bool keep = i <= j ? (h > i && h <= j) : (h > i || h <= j);
		if (!keep) {
			p->fl_key[i] = p->fl_key[j];
			p->fl_slot[i] = p->fl_slot[j];
			i = j;
		}
	}
	p->fl_key[i] = 0;
}

static uint32_t alloc_slot(struct tmu_pipe_unit *p)
{
	for (uint32_t i = 0; i < p->cfg->reorder_buffer; i++) {
		if (!p->rob[i].used) {
			p->rob[i].used = true;
			p->rob_used++;
			return i;
		}
	}
	return PIPE_NONE;
}

static uint32_t runs_of(uint64_t m)
{
	uint32_t n = 0;
	while (m) {
		uint64_t s = (uint64_t)__builtin_ctzll(m), rest = ~(m >> s);
		uint64_t len = rest ? (uint64_t)__builtin_ctzll(rest) : 64 - s;
		m &= ~((len >= 64 ? UINT64_MAX : (1ull << len) - 1) << s);
		n++;
	}
	return n;
}

void tmu_pipe_tag_step(struct tmu_pipe_unit *p, uint64_t now)
{
	const struct tmu_pipe_config *c = p->cfg;
	if (p->tag_hold) {
		p->tag_hold--;
		stall(p, TMU_STALL_TAG_PORTS);
		p->progress = true;
		return;
	}
	uint32_t ports = c->tags_per_clock;
	while (!ring_empty(&p->tag_in)) {
		uint32_t id = *(uint32_t *)ring_peek(&p->tag_in);
		struct pop *op = &p->pool[id];
		if (c->miss_path == TMU_MISS_BLOCKING && p->rob_used && !c->perfect_memory) {
			stall(p, TMU_STALL_TAG_BLOCKING);
			return;
		}
		uint32_t nl = distinct_lines(p, op);
		if (nl > ports && ports < c->tags_per_clock) {
			stall(p, TMU_STALL_TAG_PORTS);
			return;
		}
		if (ring_full(&p->frag)) {
			stall(p, TMU_STALL_TAG_FRAGMENT_FIFO);
			return;
		}
		if (!c->perfect_memory) {
			if (c->reorder_buffer - p->rob_used < nl) {
				stall(p, TMU_STALL_TAG_REORDER_BUFFER);
				return;
			}
			if (ring_room(&p->reqs) < nl) {
				stall(p, TMU_STALL_TAG_REQUEST_FIFO);
				return;
			}
		}
		struct mem_l1_lookup lk;
		if (mem_hier_l1_lookup(p->h, p->id, op->addr, op->count, op->elem_bytes, &lk) < 0) {
			p->failed = true;
			return;
		}
		op->array_cycles = (uint8_t)lk.array_cycles;
		op->tag_cycle = now;
		op->ready = now + c->l1_hit_latency;
		op->n_wait = op->n_own = 0;
		uint32_t misses_before = p->px[op->pixel].l1_misses;
		p->st.l1_lines += lk.n_lines;
		p->px[op->pixel].l1_accesses += lk.n_lines;
		for (unsigned j = 0; j < lk.n_lines; j++) {
			if (lk.fetch[j] && !c->perfect_memory) {
				uint32_t s = alloc_slot(p);
				struct rob_slot *r = &p->rob[s];
				r->line = lk.line[j];
				r->runs_left = runs_of(lk.fetch[j]);
				r->ready = 0;
				r->tag_cycle = now;
				r->op = op->seq;
				r->pixel_id = p->px[op->pixel].id;
				struct miss_req m = { s, lk.line[j], lk.fetch[j], { 0 }, 0, 0, op->fill_bytes };
				if (op->fill_bytes) {
					/* decode on fill: the distinct blocks of the op's
					 * texels in this line */
					uint64_t lm = ~(uint64_t)(p->l1_line - 1);
					for (unsigned k = 0; k < op->count; k++) {
						if ((op->addr[k] & lm) != lk.line[j])
							continue;
						unsigned q = 0;
						while (q < m.n_blocks && m.blocks[q] != op->fill[k])
							q++;
						if (q == m.n_blocks)
							m.blocks[m.n_blocks++] = op->fill[k];
					}
					r->runs_left = m.n_blocks;
				}
				ring_push(&p->reqs, &m);
				tmu_pipe_flight_add(p, lk.line[j], s);
				op->own[op->n_own++] = s;
				op->wait[op->n_wait] = s;
				op->wait_gen[op->n_wait++] = r->gen;
				p->st.l1_misses++;
				p->px[op->pixel].l1_misses++;
				continue;
			}
			if (lk.fetch[j]) {
				p->st.l1_misses++;
				p->px[op->pixel].l1_misses++;
			}
			uint32_t s = c->perfect_memory ? PIPE_NONE : tmu_pipe_flight_find(p, lk.line[j]);
			if (s != PIPE_NONE) {
				op->wait[op->n_wait] = s;
				op->wait_gen[op->n_wait++] = p->rob[s].gen;
				p->st.l1_hits_in_flight++;
			} else {
				p->plain_hits++;   /* into hist_hit_latency at the end */
			}
		}
		PIPE_TRACE(p, now, TMU_STAGE_TAG, TMU_EV_TAG, op->seq, p->px[op->pixel].id,
			   p->px[op->pixel].l1_misses - misses_before);
		ring_push(&p->frag, &id);
		ring_pop(&p->tag_in);
		p->progress = true;
		if (nl > ports) {
			/* more lines than ports: the lookup takes extra cycles */
			p->tag_hold = (nl + c->tags_per_clock - 1) / c->tags_per_clock - 1;
			return;
		}
		ports -= nl;
		if (!ports)
			return;
	}
}

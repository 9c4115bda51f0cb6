/*
 * mem_cache_int.h — the cache's state, for memsim's own hot loops only
 * (mem_cache.c, and mem_hier.c's inline most-recent-line check). Nothing
 * outside memsim/ includes this.
 */
#ifndef MEM_CACHE_INT_H
#define MEM_CACHE_INT_H

#include <stdbool.h>
#include <stdint.h>

#include "mem_cache.h"
#include "mem_set.h"

#define NONE UINT32_MAX
/* Above this associativity a hash index replaces the linear way search. */
#define SCAN_WAYS_MAX 16

struct mem_cache {
	struct mem_cache_config cfg;
	uint64_t sets, lines;
	uint64_t set_mask;        /* sets - 1 when sets is a power of two */
	bool sets_pow2;
	bool mru_fast;            /* LRU without a shadow: a hit on the MRU way is checked first */
	bool mru_inline;          /* and modulo power-of-two sets: mem_cache_hit_mru applies */
	uint32_t ways;
	uint32_t set_bits;        /* log2 sets (xor index) */
	uint32_t line_shift, sector_shift, bank_shift, bank_log2;
	uint64_t all_sectors;     /* mask of every sector of a line */
	uint64_t *tag;            /* per way: line number + 1, 0 = invalid */
	uint64_t *valid;          /* per way: present sectors */
	uint32_t *prev, *next;    /* per way: LRU list (MRU at head) */
	uint32_t *head, *tail;    /* per set */
	uint32_t *filled;         /* per set: ways ever filled (invalid ways first) */
	uint32_t *fifo;           /* per set: next FIFO victim */
	uint8_t *plru;            /* per set: ways tree nodes (index 1..ways-1) */
	uint64_t *hkey;           /* hash index: line number + 1, 0 = empty */
	uint64_t *hslot;          /* hash index: global way index */
	uint64_t hmask;
	uint32_t hbits;
	uint64_t rng;
	struct mem_cache *shadow; /* classify: fully associative LRU, same capacity */
	struct mem_set seen;      /* classify: line numbers ever accessed */
	struct mem_cache_stats st;
};

/*
 * A hit on the most recently used line of its set, counted as mem_cache_access
 * counts it (an LRU set's order does not change when its head is hit again);
 * false when the line is not its set's head, the cache cannot say so cheaply
 * (mru_inline unset) or sectors are missing: then call mem_cache_access.
 */
static inline bool mem_cache_hit_mru(struct mem_cache *c, uint64_t addr, uint64_t sectors)
{
	if (!c->mru_inline)
		return false;
	uint64_t lineno = addr >> c->line_shift, set = lineno & c->set_mask;
	uint32_t h = c->head[set];
	if (h == NONE)
		return false;
	uint64_t g = set * c->ways + h;
	if (c->tag[g] != lineno + 1 || (sectors & ~c->valid[g]))
		return false;
	c->st.accesses++;
	c->st.hits++;
	return true;
}

#endif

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
	bool lru;                 /* the LRU policy: its list is handled inline */
	const struct mem_repl_policy *pol; /* the policy's row */
	uint32_t *prev, *next;    /* per way: LRU list (MRU at head) */
	uint32_t *head, *tail;    /* per set */
	uint32_t *filled;         /* per set: ways ever filled (invalid ways first) */
	uint8_t *rstate;          /* per set: the policy's state, rstride bytes, zeroed by reset */
	uint64_t rstride;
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
 * A replacement policy: one row of mem_repl_policies (memsim/mem_repl.c),
 * indexed by enum mem_repl. Its per-set state is set_bytes + way_bytes * ways
 * bytes at mem_repl_state(c, set), zero after a reset. The cache calls
 *   hit(c, set, w)     on every access that finds the line in way w (a sector
 *                      miss included), may be NULL;
 *   victim(c, set)     when the set is full and a line is missing: the way to
 *                      replace (it may update the state, e.g. FIFO's pointer);
 *   fill(c, set, w)    after a missing line is placed in way w (an invalid
 *                      way, or the victim), may be NULL.
 * Invalid ways are filled first, in order, without asking the policy.
 * pow2_ways names the policy in the error when it needs a power-of-two
 * associativity (NULL when any associativity works). LRU's list (prev, next,
 * head, tail) is the cache's own, because the hierarchy's inline hit check
 * reads it; its row uses the same helpers as the cache's direct path.
 */
struct mem_repl_policy {
	uint32_t set_bytes, way_bytes;
	const char *pow2_ways;
	void (*hit)(struct mem_cache *c, uint64_t set, uint32_t w);
	uint32_t (*victim)(struct mem_cache *c, uint64_t set);
	void (*fill)(struct mem_cache *c, uint64_t set, uint32_t w);
};

extern const struct mem_repl_policy mem_repl_policies[MEM_REPL_COUNT];

static inline uint8_t *mem_repl_state(struct mem_cache *c, uint64_t set)
{
	return c->rstate + set * c->rstride;
}

static inline void mem_lru_unlink(struct mem_cache *c, uint64_t set, uint32_t w)
{
	uint64_t base = set * c->ways;
	uint32_t p = c->prev[base + w], n = c->next[base + w];
	if (p != NONE)
		c->next[base + p] = n;
	else
		c->head[set] = n;
	if (n != NONE)
		c->prev[base + n] = p;
	else
		c->tail[set] = p;
}

static inline void mem_lru_push_head(struct mem_cache *c, uint64_t set, uint32_t w)
{
	uint64_t base = set * c->ways;
	uint32_t h = c->head[set];
	c->prev[base + w] = NONE;
	c->next[base + w] = h;
	if (h != NONE)
		c->prev[base + h] = w;
	else
		c->tail[set] = w;
	c->head[set] = w;
}

/* LRU hit: the way moves to the head unless it is there. */
static inline void mem_lru_hit(struct mem_cache *c, uint64_t set, uint32_t w)
{
	if (c->head[set] != w) {
		mem_lru_unlink(c, set, w);
		mem_lru_push_head(c, set, w);
	}
}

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

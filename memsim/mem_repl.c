/*
 * mem_repl.c — the cache replacement policies, one row each (the interface
 * is struct mem_repl_policy in mem_cache_int.h; names and enum values are
 * MEM_REPL_POLICIES in mem_cache.h).
 */
#include "mem_cache_int.h"
#include "mem_bits.h"

#include <string.h>

/* lru: the cache's own list, MRU at head (the cache calls these inline) */
static uint32_t lru_victim(struct mem_cache *c, uint64_t set)
{
	uint32_t w = c->tail[set];
	mem_lru_unlink(c, set, w);
	return w;
}

static void lru_fill(struct mem_cache *c, uint64_t set, uint32_t w)
{
	mem_lru_push_head(c, set, w);
}

/* fifo: a per-set pointer to the oldest way, advanced at each replacement
 * (invalid ways fill in order 0, 1, ..., so way 0 is the oldest when the set
 * becomes full) */
static uint32_t fifo_victim(struct mem_cache *c, uint64_t set)
{
	uint8_t *s = mem_repl_state(c, set);
	uint32_t w;
	memcpy(&w, s, sizeof(w));
	uint32_t next = w + 1 == c->ways ? 0 : w + 1;
	memcpy(s, &next, sizeof(next));
	return w;
}

/* random: the cache's seeded xorshift64* stream (Vigna 2016), no set state */
static uint32_t random_victim(struct mem_cache *c, uint64_t set)
{
	(void)set;
	c->rng ^= c->rng >> 12;
	c->rng ^= c->rng << 25;
	c->rng ^= c->rng >> 27;
	return (uint32_t)(((c->rng * 0x2545f4914f6cdd1dull) >> 32) % c->ways);
}

/* plru: a binary tree of ways - 1 nodes (bytes 1..ways-1 of the set state),
 * each pointing at the half to replace next */
static void plru_touch(struct mem_cache *c, uint64_t set, uint32_t w)
{
	uint8_t *t = mem_repl_state(c, set);
	uint32_t depth = mem_log2(c->ways), node = 1;
	for (uint32_t d = 0; d < depth; d++) {
		uint32_t bit = (w >> (depth - 1 - d)) & 1;
		t[node] = (uint8_t)!bit;   /* the victim pointer turns away from w */
		node = 2 * node + bit;
	}
}

static uint32_t plru_victim(struct mem_cache *c, uint64_t set)
{
	const uint8_t *t = mem_repl_state(c, set);
	uint32_t depth = mem_log2(c->ways), node = 1, w = 0;
	for (uint32_t d = 0; d < depth; d++) {
		uint32_t b = t[node];
		w = 2 * w + b;
		node = 2 * node + b;
	}
	return w;
}

const struct mem_repl_policy mem_repl_policies[MEM_REPL_COUNT] = {
	/*                  set B  way B  pow2 ways    hit          victim         fill */
	[MEM_REPL_LRU]    = { 0, 0, NULL, mem_lru_hit, lru_victim, lru_fill },
	[MEM_REPL_FIFO]   = { sizeof(uint32_t), 0, NULL, NULL, fifo_victim, NULL },
	[MEM_REPL_RANDOM] = { 0, 0, NULL, NULL, random_victim, NULL },
	[MEM_REPL_PLRU]   = { 0, 1, "tree-PLRU", plru_touch, plru_victim, plru_touch },
};

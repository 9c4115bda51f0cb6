/*
 * mem_set.h — a growable set of 64-bit keys (open addressing, linear
 * probing), for "lines ever seen" (cold-miss classification) and "sectors
 * ever filled" (redundant-fetch ratio).
 */
#ifndef MEM_SET_H
#define MEM_SET_H

#include <stdbool.h>
#include <stdint.h>

struct mem_set {
	uint64_t *slot;           /* key + 1, 0 = empty */
	uint64_t cap;             /* power of two */
	uint64_t n;
	bool lost;                /* a key could not be added (the table was full and
				   could not grow): counts built on the set are low */
};

/* Returns 0, or -1 when the first table cannot be allocated. */
int mem_set_init(struct mem_set *s);
void mem_set_free(struct mem_set *s);
void mem_set_clear(struct mem_set *s);
/* Adds a key; returns 1 if it was new, 0 if present, -1 when the table was
 * full and could not grow (the key is then not added, and s->lost is set
 * for good: whoever reports counts built on the set must say so). */
int mem_set_insert(struct mem_set *s, uint64_t key);

#endif

/* mem_set.c — growable set of 64-bit keys (see mem_set.h). */
#include "mem_set.h"

#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

#define FIRST_CAP 1024

static inline uint64_t home(uint64_t k, uint64_t cap)
{
	return (k * 0x9e3779b97f4a7c15ull) & (cap - 1);
}

int mem_set_init(struct mem_set *s)
{
	s->cap = FIRST_CAP;
	s->n = 0;
	s->lost = false;
	s->slot = tmusim_calloc(s->cap, sizeof(*s->slot));
	return s->slot ? 0 : -1;
}

void mem_set_free(struct mem_set *s)
{
	tmusim_free(s->slot);
	s->slot = NULL;
	s->cap = s->n = 0;
}

void mem_set_clear(struct mem_set *s)
{
	if (s->slot)
		memset(s->slot, 0, s->cap * sizeof(*s->slot));
	s->n = 0;
	s->lost = false;
}

static int grow(struct mem_set *s)
{
	uint64_t ncap = s->cap * 2;
	uint64_t *n = tmusim_calloc(ncap, sizeof(*n));
	if (!n)
		return -1;
	for (uint64_t i = 0; i < s->cap; i++) {
		if (!s->slot[i])
			continue;
		uint64_t j = home(s->slot[i], ncap);
		while (n[j])
			j = (j + 1) & (ncap - 1);
		n[j] = s->slot[i];
	}
	tmusim_free(s->slot);
	s->slot = n;
	s->cap = ncap;
	return 0;
}

int mem_set_insert(struct mem_set *s, uint64_t key)
{
	uint64_t k = key + 1;
	if (!k)
		k = 1;   /* key UINT64_MAX shares a slot with key 0: never a line number */
	uint64_t j = home(k, s->cap);
	while (s->slot[j]) {
		if (s->slot[j] == k)
			return 0;
		j = (j + 1) & (s->cap - 1);
	}
	if (2 * (s->n + 1) > s->cap) {
		if (grow(s) < 0) {
			if (s->n + 2 > s->cap) {
				s->lost = true;
				return -1;   /* keep one slot empty so probing ends */
			}
		} else {
			j = home(k, s->cap);
			while (s->slot[j])
				j = (j + 1) & (s->cap - 1);
		}
	}
	s->slot[j] = k;
	s->n++;
	return 1;
}

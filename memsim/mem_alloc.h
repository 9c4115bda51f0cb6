/*
 * mem_alloc.h — one simulated address space for several textures: places
 * their layouts one after another, in the order given, each base aligned
 * by a placement policy.
 *
 * Models: a driver's allocation of texture memory. Every item is a laid-out
 * texture (its span in bytes and the alignment its layout needs,
 * mem_alloc_item_of); the first item starts at cfg.base, each next one at
 * the previous end rounded up to the item's alignment under the policy:
 *   row      (default) max(the layout's alignment, row_bytes): a texture
 *            starts on a DRAM row of its own
 *   packed   the layout's alignment only
 *   page     max(the layout's alignment, 64 KiB): a large-page allocator
 *   stagger  row's alignment, then one more row_bytes for every texture
 *            after the first, so consecutive textures start in different
 *            banks (with the DRAM mapping's bank bits just above row_bytes)
 * row_bytes is the address span of one DRAM row across the channels
 * (mem_alloc_dram_row_bytes: row_bytes x channels, where the address
 * mapping's bank bits begin). cfg.base is aligned like the first item, so
 * a single texture at base 0 stays at 0 under every policy.
 * A texture whose L1 holds decoded texels of compressed blocks has two
 * layouts (the L1's view and the blocks below it): both start at its one
 * base and its item is the larger of the two (mem_alloc_item_merge);
 * docs/memory.md, "One address space", says why.
 * Leaves out: freeing, holes, virtual memory (addresses are physical).
 */
#ifndef MEM_ALLOC_H
#define MEM_ALLOC_H

#include <stddef.h>
#include <stdint.h>

#include "mem_dram.h"
#include "mem_layout.h"

/* The policies, one row each: the enum value and the key name (a driver's
 * memory.placement). */
#define MEM_ALLOC_POLICIES(X)                                                   \
	X(ROW, "row") X(PACKED, "packed") X(PAGE, "page") X(STAGGER, "stagger")

enum mem_alloc_policy {
#define MEM_ALLOC_ENUM(id, name) MEM_ALLOC_##id,
	MEM_ALLOC_POLICIES(MEM_ALLOC_ENUM)
#undef MEM_ALLOC_ENUM
	MEM_ALLOC_POLICY_COUNT
};

#define MEM_ALLOC_PAGE_BYTES (64u * 1024u)

extern const char *const mem_alloc_policy_names[MEM_ALLOC_POLICY_COUNT];
const char *mem_alloc_policy_name(enum mem_alloc_policy p);
/* Parses a policy name; returns the policy or -1. */
int mem_alloc_policy_parse(const char *s);

struct mem_alloc_config {
	enum mem_alloc_policy policy;
	uint64_t row_bytes;       /* power of two: one DRAM row's address span (row, stagger) */
	uint64_t base;            /* where the first item starts */
};

struct mem_alloc_item {
	uint64_t bytes;           /* span: end - base of the layout */
	uint64_t align;           /* power of two the base must be a multiple of */
};

/* row policy, row_bytes = the default DRAM's row across its channels, base 0. */
struct mem_alloc_config mem_alloc_config_default(void);
/* Returns 0, or -1 with a reason naming the field. */
int mem_alloc_config_check(const struct mem_alloc_config *cfg, char *err, size_t errlen);

/* One DRAM row's address span: row_bytes x channels. */
uint64_t mem_alloc_dram_row_bytes(const struct mem_dram_config *dram);

/* A layout's item: end - cfg.base and mem_layout_align. */
struct mem_alloc_item mem_alloc_item_of(const struct mem_layout *l);
/* Two layouts at one base (decode on fill): the larger span and alignment. */
struct mem_alloc_item mem_alloc_item_merge(struct mem_alloc_item a, struct mem_alloc_item b);

/*
 * Places n items in order: bases[i] receives item i's base, *end (when
 * non-NULL) one past the last byte of the last item. Bases increase, items
 * do not overlap, each base is a multiple of the item's alignment under the
 * policy. Returns 0, or -1 with a reason (a bad configuration or item, the
 * space passing 2^64).
 */
int mem_alloc_place(const struct mem_alloc_config *cfg, unsigned n,
		    const struct mem_alloc_item *items, uint64_t *bases, uint64_t *end,
		    char *err, size_t errlen);

#endif

/*
 * test_dinero.c — tmusim's caches against Dinero IV's definitions: the 3C
 * split with Dinero's shadow (the cache's own policy) and with the LRU one,
 * the sectored din export's sub-block records, per-unit streams, and
 * `tmusim cachesim` against a full run's counters (docs/memory.md,
 * "Cross-checking with other simulators").
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mem_cache.h"
#include "test.h"

/* Lines 0 1 2 3 0 5 1 through 2 sets x 2 ways of 64 B lines, FIFO. The
 * last access misses the cache (set 1 replaced line 1 by 5). A fully
 * associative FIFO of 4 lines still holds 1 (it replaced 0, the oldest):
 * a conflict miss, which is what Dinero IV reports
 * (dineroIV -l1-usize 256 -l1-ubsize 64 -l1-uassoc 2 -l1-urepl f -l1-uccc:
 * 5 compulsory, 0 capacity, 1 conflict). A fully associative LRU of 4 lines
 * replaced 1 (the least recent after 0 was hit): a capacity miss. */
TEST(classify_follows_dinero_shadow_policy_or_lru)
{
	static const unsigned lines[] = { 0, 1, 2, 3, 0, 5, 1 };
	for (int shadow = 0; shadow < MEM_CLASSIFY_SHADOW_COUNT; shadow++) {
		struct mem_cache_config cfg = {
			.size_bytes = 256, .line_bytes = 64, .ways = 2, .repl = MEM_REPL_FIFO,
			.sector_bytes = 64, .banks = 1, .bank_bytes = 4, .classify = true,
			.classify_shadow = (enum mem_classify_shadow)shadow, .seed = 1,
		};
		char err[256];
		struct mem_cache *c = mem_cache_create(&cfg, "l1", err, sizeof(err));
		CHECK(c != NULL);
		if (!c)
			return;
		for (size_t i = 0; i < sizeof(lines) / sizeof(lines[0]); i++) {
			uint64_t f;
			mem_cache_access(c, lines[i] * 64ull, 0, &f);
		}
		const struct mem_cache_stats *s = mem_cache_stats(c);
		CHECK_EQ(s->misses, 6);
		CHECK_EQ(s->cold_misses, 5);
		CHECK_EQ(s->conflict_misses, shadow == MEM_CLASSIFY_POLICY ? 1 : 0);
		CHECK_EQ(s->capacity_misses, shadow == MEM_CLASSIFY_LRU ? 1 : 0);
		mem_cache_destroy(c);
	}
	/* a PLRU shadow of a number of lines that is not a power of two */
	struct mem_cache_config bad = {
		.size_bytes = 64 * 12, .line_bytes = 64, .ways = 4, .repl = MEM_REPL_PLRU,
		.sector_bytes = 64, .banks = 1, .bank_bytes = 4, .classify = true, .seed = 1,
	};
	char err[256] = "";
	CHECK(mem_cache_create(&bad, "l1", err, sizeof(err)) == NULL);
	CHECK_CONTAINS(err, "l1.classify_shadow");
	bad.classify_shadow = MEM_CLASSIFY_LRU;
	struct mem_cache *ok = mem_cache_create(&bad, "l1", err, sizeof(err));
	CHECK(ok != NULL);
	mem_cache_destroy(ok);
}

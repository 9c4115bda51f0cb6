/* test_memsim.c — layouts, the cache, DRAM and the hierarchy against hand
 * counts and closed forms; conservation after whole runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "mem_cache.h"
#include "mem_dram.h"
#include "mem_hier.h"
#include "mem_layout.h"
#include "mem_set.h"
#include "tmusim_alloc.h"
#include "test.h"

/* Every element of every level gets a distinct, element-aligned address in
 * its level's span; spans do not overlap; bases are aligned. */
static bool layout_is_bijection(const struct mem_layout *l, uint32_t w0, uint32_t h0)
{
	bool ok = true;
	uint64_t prev_end = l->cfg.base;
	for (unsigned k = 0; k < l->levels && ok; k++) {
		const struct mem_layout_level *v = &l->lvl[k];
		uint32_t w = w0 >> k ? w0 >> k : 1, h = h0 >> k ? h0 >> k : 1;
		ok &= v->base >= prev_end && v->base % l->cfg.level_align == 0;
		uint64_t slots = v->span / l->elem_bytes;
		uint8_t *seen = calloc(slots ? slots : 1, 1);
		if (!seen)
			return false;
		uint32_t ew = 1u << l->elem_wshift, eh = 1u << l->elem_hshift;
		uint64_t count = 0;
		for (uint32_t y = 0; y < h && ok; y += eh) {
			for (uint32_t x = 0; x < w && ok; x += ew) {
				uint64_t a = mem_layout_addr(l, k, x, y);
				ok &= a >= v->base && a + l->elem_bytes <= v->base + v->span;
				ok &= (a - v->base) % l->elem_bytes == 0;
				if (!ok)
					break;
				uint64_t i = (a - v->base) / l->elem_bytes;
				ok &= !seen[i];
				seen[i] = 1;
				count++;
				/* every texel of the element maps to the element */
				if (ew > 1 || eh > 1)
					ok &= mem_layout_addr(l, k, x + ew - 1 < w ? x + ew - 1 : x,
							      y + eh - 1 < h ? y + eh - 1 : y) == a;
			}
		}
		ok &= count * l->elem_bytes <= v->span;
		free(seen);
		prev_end = v->base + v->span;
	}
	ok &= l->end == prev_end;
	return ok;
}

TEST(layouts_are_bijections)
{
	static const uint32_t sizes[][2] = { { 64, 64 }, { 37, 23 }, { 100, 7 }, { 1, 1 },
					     { 513, 129 }, { 16, 256 } };
	static const uint32_t ebytes[] = { 1, 4, 16 };
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++) {
		for (size_t s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++) {
			for (size_t e = 0; e < 3; e++) {
				struct mem_layout_config c = mem_layout_config_default();
				c.kind = (enum mem_layout_kind)kind;
				c.level_align = 256;
				c.super_w = 4;
				c.super_h = 2;
				c.gob_blocks = 4;
				uint32_t w[16], h[16], n = 0;
				for (uint32_t x = sizes[s][0], y = sizes[s][1];; x = x > 1 ? x / 2 : 1,
				     y = y > 1 ? y / 2 : 1) {
					w[n] = x;
					h[n++] = y;
					if (x == 1 && y == 1)
						break;
				}
				struct mem_layout l;
				char msg[300];
				if (!CHECK(mem_layout_init(&l, &c, n, w, h, ebytes[e], 1, 1, msg,
							   sizeof(msg)) == 0))
					continue;
				if (!CHECK(layout_is_bijection(&l, sizes[s][0], sizes[s][1])))
					fprintf(stderr, "  layout %s %ux%u %u B\n", mem_layout_kind_name(c.kind),
						sizes[s][0], sizes[s][1], ebytes[e]);
				CHECK(mem_layout_padding(&l) >= 0);
			}
		}
	}
	/* block-compressed elements: 4x4 texels, 8 and 16 bytes */
	struct mem_layout_config c = mem_layout_config_default();
	struct mem_layout l;
	char msg[300];
	uint32_t w[1] = { 64 }, h[1] = { 32 };
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++) {
		c.kind = (enum mem_layout_kind)kind;
		CHECK(mem_layout_init(&l, &c, 1, w, h, 8, 4, 4, msg, sizeof(msg)) == 0 &&
		      layout_is_bijection(&l, 64, 32));
	}
}

TEST(layout_tables_equal_the_address_function)
{
	/* every kind, odd sizes, 1/4/16-byte texels and 4x4 blocks of 8 bytes,
	 * default and non-default block shapes: col[x] + row[y] == addr(x, y) */
	char msg[300];
	uint32_t w[3] = { 37, 18, 9 }, h[3] = { 23, 11, 5 };
	struct { uint32_t eb, ew, eh, bw, bh; } el[] = {
		{ 4, 1, 1, 4, 4 }, { 1, 1, 1, 8, 2 }, { 16, 1, 1, 2, 8 }, { 8, 4, 4, 4, 4 },
	};
	for (int kind = 0; kind < MEM_LAYOUT_KIND_COUNT; kind++)
		for (size_t e = 0; e < sizeof(el) / sizeof(el[0]); e++) {
			struct mem_layout_config c = mem_layout_config_default();
			c.kind = (enum mem_layout_kind)kind;
			c.block_w = el[e].bw;
			c.block_h = el[e].bh;
			c.super_w = 2;
			c.gob_blocks = 2;
			struct mem_layout l;
			struct mem_layout_sep t;
			if (!CHECK(mem_layout_init(&l, &c, 3, w, h, el[e].eb, el[e].ew, el[e].eh, msg,
						   sizeof(msg)) == 0) ||
			    !CHECK(mem_layout_sep_init(&t, &l, msg, sizeof(msg)) == 0))
				continue;
			/* a kind without tables answers through the general function */
			CHECK(t.separable == mem_layout_kind_separable(c.kind));
			CHECK(t.separable == (t.col[0] != NULL && t.row[0] != NULL));
			uint64_t bad = 0;
			for (unsigned k = 0; k < 3; k++) {
				CHECK(t.width[k] >= w[k] && t.height[k] >= h[k]);
				for (uint32_t y = 0; y < t.height[k]; y++)
					for (uint32_t x = 0; x < t.width[k]; x++)
						bad += mem_layout_sep_addr(&t, k, x, y) !=
						       mem_layout_addr(&l, k, x, y);
			}
			if (bad)
				printf("    kind %s, element shape %zu: %llu texels differ\n",
				       mem_layout_kind_name(c.kind), e, (unsigned long long)bad);
			CHECK_EQ(bad, 0);
			mem_layout_sep_free(&t);
		}
}

TEST(layout_known_addresses_and_padding)
{
	struct mem_layout_config c = mem_layout_config_default();
	struct mem_layout l;
	char msg[300];
	uint32_t w[1] = { 10 }, h[1] = { 10 };
	c.kind = MEM_LAYOUT_LINEAR;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 3, 0), 12);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 1), 64);        /* pitch 40 B rounded to 64 */
	CHECK_NEAR(mem_layout_padding(&l), 640.0 / 400.0 - 1.0, 1e-12);

	w[0] = h[0] = 16;
	c.kind = MEM_LAYOUT_BLOCKED;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 1, 1), 20);
	CHECK_EQ(mem_layout_addr(&l, 0, 4, 0), 64);        /* next 4x4 block = next 64 B line */
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 4), 4 * 64);    /* four blocks per block row */
	CHECK_NEAR(mem_layout_padding(&l), 0.0, 0);

	c.kind = MEM_LAYOUT_MORTON;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 1, 0), 4);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 1), 8);
	CHECK_EQ(mem_layout_addr(&l, 0, 3, 3), 60);
	CHECK_EQ(mem_layout_addr(&l, 0, 4, 0), 64);

	c.kind = MEM_LAYOUT_6D;
	c.super_w = c.super_h = 2;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 4), 2 * 64);    /* block (0,1) is 3rd in superblock */
	CHECK_EQ(mem_layout_addr(&l, 0, 8, 0), 4 * 64);    /* next superblock */

	w[0] = 64;
	h[0] = 64;
	c.kind = MEM_LAYOUT_YTILE;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 1), 16);        /* 16 B columns of 32 rows */
	CHECK_EQ(mem_layout_addr(&l, 0, 4, 0), 512);
	CHECK_EQ(mem_layout_addr(&l, 0, 32, 0), 4096);     /* next 4 KB tile */
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 32), 2 * 4096); /* two tiles per row */

	c.kind = MEM_LAYOUT_BLOCKLINEAR;
	c.gob_blocks = 2;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 1), 16);
	CHECK_EQ(mem_layout_addr(&l, 0, 4, 0), 32);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 2), 64);
	CHECK_EQ(mem_layout_addr(&l, 0, 8, 0), 256);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 8), 512);       /* second GOB of the block */
	CHECK_EQ(mem_layout_addr(&l, 0, 16, 0), 1024);     /* next block */

	/* mip levels at aligned bases */
	uint32_t mw[3] = { 16, 8, 4 }, mh[3] = { 16, 8, 4 };
	c.kind = MEM_LAYOUT_LINEAR;
	c.level_align = 4096;
	CHECK(mem_layout_init(&l, &c, 3, mw, mh, 4, 1, 1, msg, sizeof(msg)) == 0);
	CHECK_EQ(l.lvl[1].base, 4096);
	CHECK_EQ(l.lvl[2].base, 8192);

	/* bad configuration */
	c = mem_layout_config_default();
	c.block_w = 3;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "layout.block_w");
	c = mem_layout_config_default();
	c.kind = MEM_LAYOUT_YTILE;
	CHECK(mem_layout_init(&l, &c, 1, w, h, 3, 1, 1, msg, sizeof(msg)) < 0);
}

TEST(layout_xorblock_swizzle_addresses_and_not_separable)
{
	struct mem_layout_config c = mem_layout_config_default();
	struct mem_layout l;
	char msg[300];
	uint32_t w[1] = { 16 }, h[1] = { 16 };
	c.kind = MEM_LAYOUT_XORBLOCK;
	CHECK(!mem_layout_kind_separable(MEM_LAYOUT_XORBLOCK));
	CHECK(mem_layout_kind_separable(MEM_LAYOUT_BLOCKED));
	CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	/* 4x4 blocks of 4 B: column i of row j at i ^ (2j mod 4) */
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 0), 0);
	CHECK_EQ(mem_layout_addr(&l, 0, 1, 0), 4);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 1), 24);        /* row 1: column 0 stored at 2 */
	CHECK_EQ(mem_layout_addr(&l, 0, 1, 1), 28);
	CHECK_EQ(mem_layout_addr(&l, 0, 2, 1), 16);
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 2), 32);        /* row 2: no swap */
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 3), 56);
	CHECK_EQ(mem_layout_addr(&l, 0, 4, 0), 64);        /* next block, as blocked */
	CHECK_EQ(mem_layout_addr(&l, 0, 0, 4), 4 * 64);
	CHECK_NEAR(mem_layout_padding(&l), 0.0, 0);
	/* not separable: a sum col[x] + row[y] would give a(0,0) + a(2,1) == a(0,1) + a(2,0) */
	CHECK(mem_layout_addr(&l, 0, 0, 0) + mem_layout_addr(&l, 0, 2, 1) !=
	      mem_layout_addr(&l, 0, 0, 1) + mem_layout_addr(&l, 0, 2, 0));
	/* every 2x2 quad inside a block reads four distinct words mod 4 (four
	 * banks of 4 B, linear map); blocked repeats two */
	unsigned xor_spread = 0, blocked_spread = 0;
	for (int kind = 0; kind < 2; kind++) {
		c.kind = kind ? MEM_LAYOUT_BLOCKED : MEM_LAYOUT_XORBLOCK;
		CHECK(mem_layout_init(&l, &c, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
		for (uint32_t y = 0; y < 3; y++)
			for (uint32_t x = 0; x < 3; x++) {
				unsigned seen = 0;
				for (unsigned q = 0; q < 4; q++)
					seen |= 1u << ((mem_layout_addr(&l, 0, x + (q & 1), y + (q >> 1)) /
							4) % 4);
				if (seen == 15)
					*(kind ? &blocked_spread : &xor_spread) += 1;
			}
	}
	CHECK_EQ(xor_spread, 9);
	CHECK_EQ(blocked_spread, 0);
	/* the hot path's table falls back to the general function */
	c.kind = MEM_LAYOUT_XORBLOCK;
	uint32_t mw[2] = { 13, 6 }, mh[2] = { 9, 4 };
	CHECK(mem_layout_init(&l, &c, 2, mw, mh, 4, 1, 1, msg, sizeof(msg)) == 0);
	struct mem_layout_sep t;
	CHECK(mem_layout_sep_init(&t, &l, msg, sizeof(msg)) == 0);
	CHECK(!t.separable && t.col[0] == NULL && t.store == NULL);
	CHECK_EQ(mem_layout_sep_addr(&t, 1, 5, 3), mem_layout_addr(&l, 1, 5, 3));
	CHECK_EQ(mem_layout_sep_addr(&t, 0, 1, 1), l.lvl[0].base + 28);
	mem_layout_sep_free(&t);
}

static struct mem_cache_config one_set(uint32_t ways, enum mem_repl repl)
{
	struct mem_cache_config c = {
		.size_bytes = (uint64_t)ways * 64, .line_bytes = 64, .ways = ways, .repl = repl,
		.sector_bytes = 64, .banks = 1, .bank_bytes = 4, .bank_map = MEM_BANK_LINEAR,
		.classify = false, .seed = 7,
	};
	return c;
}

/* Runs a stream of line letters through a cache; returns the misses. */
static uint64_t run_stream(struct mem_cache *c, const char *s)
{
	uint64_t f;
	for (; *s; s++)
		mem_cache_access(c, (uint64_t)(*s - 'A') * 64, 0, &f);
	const struct mem_cache_stats *st = mem_cache_stats(c);
	CHECK_EQ(st->accesses, st->hits + st->misses);
	CHECK_EQ(st->misses, st->line_misses + st->sector_misses);
	return st->misses;
}

TEST(cache_replacement_policies_exact_on_crafted_streams)
{
	char msg[300];
	/* One 4-way set, stream A B C D A E A B (worked by hand in the test's
	 * comments): LRU evicts B for E, FIFO evicts A, tree-PLRU evicts C. */
	static const struct { enum mem_repl r; uint64_t misses; } want[] = {
		{ MEM_REPL_LRU, 6 }, { MEM_REPL_FIFO, 7 }, { MEM_REPL_PLRU, 5 },
	};
	for (int i = 0; i < 3; i++) {
		struct mem_cache_config cc = one_set(4, want[i].r);
		struct mem_cache *c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
		if (!CHECK(c))
			continue;
		CHECK_EQ(run_stream(c, "ABCDAEAB"), want[i].misses);
		/* which line went: */
		CHECK(mem_cache_probe(c, 0));                       /* A */
		mem_cache_destroy(c);
	}
	/* A working set that fits: only the 4 cold misses, whatever the policy. */
	for (int r = 0; r < MEM_REPL_COUNT; r++) {
		struct mem_cache_config cc = one_set(4, (enum mem_repl)r);
		struct mem_cache *c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
		CHECK_EQ(run_stream(c, "ABCDDCBAABCDBADC"), 4);
		mem_cache_destroy(c);
	}
	/* Direct mapped: no choice, every policy agrees: A B A C B A with 2 sets. */
	for (int r = 0; r < MEM_REPL_COUNT; r++) {
		struct mem_cache_config cc = one_set(1, (enum mem_repl)r);
		cc.size_bytes = 128;   /* 2 sets: A, C -> set 0; B -> set 1 */
		struct mem_cache *c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
		CHECK_EQ(run_stream(c, "ABACBA"), 4);   /* A B m, A h, C m, B h, A m */
		mem_cache_destroy(c);
	}
	/* Random: deterministic per seed, different across seeds on a long stream. */
	uint64_t m[3];
	for (int i = 0; i < 3; i++) {
		struct mem_cache_config cc = one_set(8, MEM_REPL_RANDOM);
		cc.seed = i < 2 ? 11 : 12;
		struct mem_cache *c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
		uint64_t f, x = 1;
		for (int k = 0; k < 20000; k++) {
			x = x * 6364136223846793005ull + 1442695040888963407ull;
			mem_cache_access(c, ((x >> 33) % 12) * 64, 0, &f);
		}
		m[i] = mem_cache_stats(c)->misses;
		mem_cache_destroy(c);
	}
	CHECK_EQ(m[0], m[1]);
	CHECK(m[0] != m[2]);
}

/* The policy table: every row can choose a victim, names round-trip, and a
 * policy's state is per set: a 2-set cache fed two interleaved streams (one
 * per set) misses exactly as two one-set caches fed each stream alone. */
TEST(cache_policy_rows_keep_their_state_per_set)
{
	char msg[300];
	for (int r = 0; r < MEM_REPL_COUNT; r++) {
		CHECK(mem_repl_names[r] != NULL);
		CHECK_EQ(mem_repl_parse(mem_repl_name((enum mem_repl)r)), r);
	}
	CHECK_EQ(mem_repl_parse("nope"), (uint64_t)-1);
	static const char *const streams[2] = { "ABCDAEABFAGBCDHEAB", "DCBAEDFDBAGHBBCAEF" };
	for (int r = 0; r < MEM_REPL_COUNT; r++) {
		struct mem_cache_config one = one_set(4, (enum mem_repl)r);
		struct mem_cache_config two = one;
		two.size_bytes *= 2;
		struct mem_cache *c2 = mem_cache_create(&two, "l1", msg, sizeof(msg));
		if (!CHECK(c2))
			continue;
		uint64_t alone = 0, f;
		for (int s = 0; s < 2; s++) {
			struct mem_cache *c1 = mem_cache_create(&one, "l1", msg, sizeof(msg));
			if (!CHECK(c1))
				continue;
			/* the random policy's stream is shared by the sets: only the
			 * first set's stream is compared for it */
			if (r != MEM_REPL_RANDOM || s == 0)
				alone += run_stream(c1, streams[s]);
			mem_cache_destroy(c1);
		}
		uint64_t miss[2] = { 0, 0 };
		for (size_t i = 0; streams[0][i]; i++)
			for (int s = 0; s < 2; s++) {
				if (r == MEM_REPL_RANDOM && s == 1)
					continue;
				/* line L of set s: line number 2 L + s */
				uint64_t line = 2 * (uint64_t)(streams[s][i] - 'A') + (uint64_t)s;
				miss[s] += !mem_cache_access(c2, line * 64, 0, &f);
			}
		if (!CHECK_EQ(miss[0] + miss[1], alone))
			printf("    policy %s\n", mem_repl_name((enum mem_repl)r));
		CHECK(mem_cache_stats(c2)->evictions > 0);
		mem_cache_destroy(c2);
	}
}

TEST(cache_fully_associative_lru_matches_stack_distance)
{
	/* 256 lines, fully associative (the hash-indexed path), against a
	 * naive LRU stack: a hit iff the line's stack distance is < 256. */
	enum { LINES = 256, N = 30000, UNIVERSE = 700 };
	char msg[300];
	struct mem_cache_config cc = one_set(LINES, MEM_REPL_LRU);
	cc.classify = true;
	struct mem_cache *c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
	uint64_t *stack = calloc(UNIVERSE, sizeof(*stack));
	if (!CHECK(c && stack)) {
		mem_cache_destroy(c);
		free(stack);
		return;
	}
	size_t depth = 0;
	uint64_t x = 99, hits = 0, f;
	bool agree = true;
	for (int k = 0; k < N; k++) {
		x = x * 6364136223846793005ull + 1442695040888963407ull;
		/* mostly near recent lines, sometimes far */
		uint64_t line = (x >> 60) < 3 ? (x >> 20) % UNIVERSE : ((x >> 20) % 300 + k / 50) % UNIVERSE;
		size_t d = 0;
		while (d < depth && stack[d] != line)
			d++;
		bool expect_hit = d < depth && d < LINES;
		if (d == depth)
			depth++;
		memmove(stack + 1, stack, d * sizeof(*stack));
		stack[0] = line;
		bool hit = mem_cache_access(c, line * 64, 0, &f);
		agree &= hit == expect_hit;
		hits += expect_hit;
	}
	CHECK(agree);
	const struct mem_cache_stats *st = mem_cache_stats(c);
	CHECK_EQ(st->hits, hits);
	CHECK(st->evictions > 1000);   /* the stream really exceeds the capacity */
	/* A fully associative LRU cache has no conflict misses. */
	CHECK_EQ(st->conflict_misses, 0);
	CHECK_EQ(st->cold_misses, depth);
	CHECK_EQ(st->line_misses, st->cold_misses + st->capacity_misses + st->conflict_misses);
	mem_cache_destroy(c);
	free(stack);

	/* A 2-way cache of the same capacity on a conflicting stride: conflicts. */
	cc = one_set(2, MEM_REPL_LRU);
	cc.size_bytes = LINES * 64;
	cc.classify = true;
	c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
	for (int r = 0; r < 10; r++)
		for (int k = 0; k < 3; k++)
			mem_cache_access(c, (uint64_t)k * (LINES / 2) * 64, 0, &f);  /* one set */
	st = mem_cache_stats(c);
	CHECK_EQ(st->cold_misses, 3);
	CHECK_EQ(st->capacity_misses, 0);
	CHECK_EQ(st->conflict_misses, 27);
	mem_cache_destroy(c);
	/* XOR set indexing spreads the same stride over three sets. */
	cc.set_hash = MEM_SET_XOR;
	c = mem_cache_create(&cc, "l1", msg, sizeof(msg));
	for (int r = 0; r < 10; r++)
		for (int k = 0; k < 3; k++)
			mem_cache_access(c, (uint64_t)k * (LINES / 2) * 64, 0, &f);
	CHECK_EQ(mem_cache_stats(c)->misses, 3);
	mem_cache_destroy(c);
	cc.size_bytes = 3 * 2 * 64;   /* 3 sets: xor needs a power of two */
	CHECK(mem_cache_create(&cc, "l1", msg, sizeof(msg)) == NULL);
	CHECK_CONTAINS(msg, "l1.set_hash");
}

TEST(cache_sectors_and_bad_geometry)
{
	char msg[300];
	struct mem_cache_config cc = one_set(2, MEM_REPL_LRU);
	cc.line_bytes = 128;
	cc.size_bytes = 256;
	cc.sector_bytes = 32;
	struct mem_cache *c = mem_cache_create(&cc, "l2", msg, sizeof(msg));
	uint64_t f;
	CHECK(!mem_cache_access(c, 0, 0x1, &f));
	CHECK_EQ(f, 0x1);
	CHECK(!mem_cache_access(c, 0, 0x3, &f));
	CHECK_EQ(f, 0x2);
	CHECK(mem_cache_access(c, 0, 0x3, &f));
	const struct mem_cache_stats *st = mem_cache_stats(c);
	CHECK_EQ(st->line_misses, 1);
	CHECK_EQ(st->sector_misses, 1);
	CHECK_EQ(st->hits, 1);
	CHECK_EQ(st->bytes_in, 64);
	mem_cache_destroy(c);

	struct { const char *what; struct mem_cache_config c; } bad[6];
	for (int i = 0; i < 6; i++)
		bad[i].c = one_set(4, MEM_REPL_LRU);
	bad[0].what = "l1.size_kb"; bad[0].c.size_bytes = 1000;      /* not lines x ways */
	bad[1].what = "l1.ways"; bad[1].c.ways = 0;
	bad[2].what = "l1.line_bytes"; bad[2].c.line_bytes = 48;
	bad[3].what = "l1.ways"; bad[3].c.ways = 3; bad[3].c.size_bytes = 192;
	bad[3].c.repl = MEM_REPL_PLRU;                               /* PLRU needs 2^n */
	bad[4].what = "l1.sector_bytes"; bad[4].c.sector_bytes = 128;
	bad[5].what = "l1.banks"; bad[5].c.banks = 3;
	for (int i = 0; i < 6; i++) {
		msg[0] = '\0';
		CHECK(mem_cache_create(&bad[i].c, "l1", msg, sizeof(msg)) == NULL);
		CHECK_CONTAINS(msg, bad[i].what);
	}
}

TEST(bank_conflicts_on_crafted_quads)
{
	char msg[300];
	struct mem_hier_config hc = mem_hier_config_default();
	struct mem_layout_config lc = mem_layout_config_default();   /* blocked 4x4 */
	struct mem_layout l;
	uint32_t w[1] = { 16 }, h[1] = { 16 };
	CHECK(mem_layout_init(&l, &lc, 1, w, h, 4, 1, 1, msg, sizeof(msg)) == 0);
	for (int map = 0; map < 2; map++) {
		hc.l1.bank_map = map ? MEM_BANK_LINEAR : MEM_BANK_XOR;
		struct mem_hier *hi = mem_hier_create(&hc, msg, sizeof(msg));
		if (!CHECK(hi))
			return;
		/* every 2x2 quad position inside and across blocks */
		uint64_t extra = 0, ops = 0;
		for (uint32_t y = 0; y + 1 < 16; y++) {
			for (uint32_t x = 0; x + 1 < 16; x++) {
				uint64_t a[4] = { mem_layout_addr(&l, 0, x, y), mem_layout_addr(&l, 0, x + 1, y),
						  mem_layout_addr(&l, 0, x, y + 1),
						  mem_layout_addr(&l, 0, x + 1, y + 1) };
				struct mem_op_result r;
				CHECK(mem_hier_op(hi, 0, a, 4, 4, &r) == 0);
				extra += r.array_cycles - 1;
				ops++;
			}
		}
		const struct mem_hier_stats *st = mem_hier_stats(hi);
		if (map == 0) {
			CHECK_EQ(extra, 0);   /* XOR map: a quad always hits four banks */
			CHECK_EQ(st->bank_conflict_ops, 0);
		} else {
			/* word mod 4 = x mod 4: the two rows of a quad share banks */
			CHECK_EQ(extra, ops);
			CHECK_EQ(st->bank_conflict_cycles, ops);
		}
		/* four reads of one texel: one word, broadcast, no conflict */
		uint64_t same[4] = { 20, 20, 20, 20 };
		struct mem_op_result r;
		mem_hier_op(hi, 0, same, 4, 4, &r);
		CHECK_EQ(r.array_cycles, 1);
		CHECK_EQ(r.l1_accesses, 1);
		mem_hier_destroy(hi);
	}
}

static void no_line(void *ctx, const struct mem_l1_access *a)
{
	(void)ctx;
	(void)a;
}

static uint64_t xorshift(uint64_t *s)
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

TEST(quad_road_equals_the_general_lookup)
{
	/* Two identical hierarchies see the same random quads; a (do-nothing)
	 * line hook keeps the first on the general path. Every per-op result
	 * and every counter must agree, over bank counts, bank widths, bank
	 * maps, line sizes, set indexes and replacement policies. */
	char msg[300];
	struct { uint32_t banks, bank_bytes, line, ways; int map, hash, repl; } g[] = {
		{ 4, 4, 64, 4, MEM_BANK_XOR, MEM_SET_MOD, MEM_REPL_LRU },
		{ 4, 4, 64, 4, MEM_BANK_LINEAR, MEM_SET_MOD, MEM_REPL_LRU },
		{ 1, 4, 32, 2, MEM_BANK_LINEAR, MEM_SET_MOD, MEM_REPL_LRU },
		{ 2, 8, 128, 8, MEM_BANK_XOR, MEM_SET_XOR, MEM_REPL_LRU },
		{ 8, 16, 64, 4, MEM_BANK_XOR, MEM_SET_MOD, MEM_REPL_PLRU },
		{ 16, 4, 64, 1, MEM_BANK_LINEAR, MEM_SET_MOD, MEM_REPL_FIFO },
		{ 4, 4, 64, 4, MEM_BANK_XOR, MEM_SET_MOD, MEM_REPL_RANDOM },
	};
	for (size_t k = 0; k < sizeof(g) / sizeof(g[0]); k++) {
		struct mem_hier_config hc = mem_hier_config_default();
		hc.l1.size_bytes = 2048;
		hc.l1.banks = g[k].banks;
		hc.l1.bank_bytes = g[k].bank_bytes;
		hc.l1.line_bytes = hc.l1.sector_bytes = g[k].line;
		hc.l1.ways = g[k].ways;
		hc.l1.bank_map = (enum mem_bank_map)g[k].map;
		hc.l1.set_hash = (enum mem_set_hash)g[k].hash;
		hc.l1.repl = (enum mem_repl)g[k].repl;
		hc.l2.size_bytes = 8192;
		struct mem_hier *gen = mem_hier_create(&hc, msg, sizeof(msg));
		struct mem_hier *road = mem_hier_create(&hc, msg, sizeof(msg));
		if (!CHECK(gen && road)) {
			mem_hier_destroy(gen);
			mem_hier_destroy(road);
			return;
		}
		mem_hier_set_line_hook(gen, no_line, NULL);
		uint64_t seed = 0x9e3779b97f4a7c15ull + k, differ = 0;
		for (int i = 0; i < 20000; i++) {
			/* a quad of 4-byte texels near a random point: rows `pitch`
			 * apart, sometimes repeated texels (clamped edges) */
			uint64_t r = xorshift(&seed);
			uint64_t base = (r % 16384) & ~3ull, pitch = 4ull << (r >> 20) % 7;
			uint64_t dx = (r >> 30) % 5 == 0 ? 0 : 4, dy = (r >> 33) % 7 == 0 ? 0 : pitch;
			uint64_t a[4] = { base, base + dx, base + dy, base + dy + dx };
			if (r % 4 == 0)     /* and any four texels (the road assumes no shape) */
				for (int t = 0; t < 4; t++)
					a[t] = (xorshift(&seed) % 4096) & ~3ull;
			struct mem_op_result x, y;
			int rx = mem_hier_op(gen, 0, a, 4, 4, &x), ry = mem_hier_op(road, 0, a, 4, 4, &y);
			differ += rx != ry || memcmp(&x, &y, sizeof(x)) != 0;
		}
		const struct mem_cache_stats *c1 = mem_cache_stats(mem_hier_l1(gen, 0));
		const struct mem_cache_stats *c2 = mem_cache_stats(mem_hier_l1(road, 0));
		const struct mem_cache_stats *d1 = mem_cache_stats(mem_hier_l2(gen));
		const struct mem_cache_stats *d2 = mem_cache_stats(mem_hier_l2(road));
		differ += memcmp(mem_hier_stats(gen), mem_hier_stats(road), sizeof(struct mem_hier_stats)) != 0;
		differ += memcmp(c1, c2, sizeof(*c1)) != 0 || memcmp(d1, d2, sizeof(*d1)) != 0;
		differ += memcmp(mem_dram_stats(mem_hier_dram(gen)), mem_dram_stats(mem_hier_dram(road)),
				 sizeof(struct mem_dram_stats)) != 0;
		if (differ)
			printf("    geometry %zu: %llu differences\n", k, (unsigned long long)differ);
		CHECK_EQ(differ, 0);
		/* the stream exercised what it should */
		CHECK(c1->hits > 0 && c1->misses > 0);
		if (g[k].map == MEM_BANK_LINEAR)
			CHECK(mem_hier_stats(road)->bank_conflict_ops > 0);
		mem_hier_destroy(gen);
		mem_hier_destroy(road);
	}
}

TEST(dram_row_outcomes_on_crafted_streams)
{
	char msg[300];
	struct mem_dram_config dc = mem_dram_config_default();   /* gddr6, 4 ch, 256 B, 2 KB rows */
	struct mem_dram *d = mem_dram_create(&dc, msg, sizeof(msg));
	if (!CHECK(d))
		return;
	struct mem_dram_addr a;
	mem_dram_decode(d, 256, &a);
	CHECK_EQ(a.channel, 1);
	mem_dram_decode(d, 1024, &a);
	CHECK(a.channel == 0 && a.column == 256 && a.flat_bank == 0);
	mem_dram_decode(d, 8192, &a);         /* channel-local 2048: the next bank */
	CHECK(a.channel == 0 && a.bank_group == 1 && a.bank == 0 && a.row == 0);
	uint64_t row1 = 2048ull * 16 * 4;     /* same bank 0 of channel 0, row 1 */
	mem_dram_decode(d, row1, &a);
	CHECK(a.flat_bank == 0 && a.row == 1);

	mem_dram_read(d, 0, 32);      /* miss (bank closed) */
	mem_dram_read(d, 32, 64);     /* two bursts, both row hits */
	mem_dram_read(d, row1, 32);   /* conflict */
	mem_dram_read(d, 0, 32);      /* conflict */
	mem_dram_read(d, 256, 32);    /* other channel: miss */
	const struct mem_dram_stats *s = mem_dram_stats(d);
	CHECK_EQ(s->requests, 5);
	CHECK_EQ(s->bursts, 6);
	CHECK_EQ(s->bytes, 6 * 32);
	CHECK_EQ(s->row_hits, 2);
	CHECK_EQ(s->row_misses, 2);
	CHECK_EQ(s->row_conflicts, 2);
	CHECK_EQ(s->activates, s->row_misses + s->row_conflicts);
	CHECK_EQ(s->bursts, s->row_hits + s->row_misses + s->row_conflicts);
	mem_dram_destroy(d);

	dc.page_policy = MEM_PAGE_CLOSE;
	d = mem_dram_create(&dc, msg, sizeof(msg));
	mem_dram_read(d, 0, 32);
	mem_dram_read(d, 32, 32);
	CHECK_EQ(mem_dram_stats(d)->row_misses, 2);
	CHECK_EQ(mem_dram_stats(d)->row_hits, 0);
	mem_dram_destroy(d);

	/* presets carry docs/memory.md's table */
	mem_dram_apply_preset(&dc, MEM_DRAM_HBM2);
	CHECK(dc.timing.cl == 14 && dc.timing.bl == 4 && dc.timing.tras == 34);
	mem_dram_apply_preset(&dc, MEM_DRAM_LPDDR4);
	CHECK(dc.bank_groups * dc.banks_per_group == 8 && dc.timing.trcd == 15);
	mem_dram_apply_preset(&dc, MEM_DRAM_PERFECT);
	d = mem_dram_create(&dc, msg, sizeof(msg));
	CHECK(!mem_dram_is_banked(d));
	mem_dram_read(d, 0, 64);
	CHECK_EQ(mem_dram_stats(d)->bursts, 2);
	CHECK_EQ(mem_dram_stats(d)->row_hits + mem_dram_stats(d)->row_misses, 0);
	mem_dram_destroy(d);
}

/* The conservation laws of a finished run. */
static void check_mem_laws(const struct sim_result *r)
{
	const struct sim_mem_result *m = &r->mem;
	const struct mem_hier_stats *h = &m->hier;
	CHECK(m->enabled);
	CHECK_EQ(h->texel_reads, r->tmu.taps);
	CHECK_EQ(h->ops, r->tmu.ops);
	CHECK_EQ(h->texel_reads, h->coalesced_texels + m->l1.accesses);
	CHECK_EQ(m->l1.accesses, m->l1.hits + m->l1.misses);
	CHECK_EQ(m->l1.misses, m->l1.line_misses + m->l1.sector_misses);
	if (m->cfg.l1.classify)
		CHECK_EQ(m->l1.line_misses, m->l1.cold_misses + m->l1.capacity_misses +
			 m->l1.conflict_misses);
	CHECK_EQ(m->l1.bytes_in, m->l1.sectors_in * m->cfg.l1.sector_bytes);
	CHECK_EQ(m->l1.bytes_in, h->l2_bytes_requested);
	if (m->cfg.l2_enabled) {
		CHECK_EQ(m->l2.accesses, m->l2.hits + m->l2.misses);
		CHECK_EQ(m->l2.bytes_in, h->dram_bytes_requested);
		CHECK(m->l2.accesses >= m->l1.misses);
	} else {
		CHECK_EQ(h->dram_bytes_requested, h->l2_bytes_requested);
	}
	CHECK_EQ(m->dram.bytes, h->dram_bytes_requested);   /* bursts = sectors here */
	CHECK_EQ(m->dram.bytes, m->dram.bursts * m->cfg.dram.burst_bytes);
	if (m->dram_banked)
		CHECK_EQ(m->dram.bursts, m->dram.row_hits + m->dram.row_misses + m->dram.row_conflicts);
	CHECK(h->unique_l1_bytes <= m->l1.bytes_in);
	CHECK_EQ(m->hist_l1_misses.sum, m->l1.misses);
	CHECK_EQ(m->hist_l1_accesses.sum, m->l1.accesses);
	uint64_t sum = 0;
	for (size_t i = 0; i < (size_t)r->width * r->height; i++)
		sum += r->misses[i];
	CHECK_EQ(sum, m->l1.misses);
	CHECK(m->n_frames == 1 && m->frames[0].dram_bytes == m->dram.bytes);
}

TEST(hierarchy_conservation_after_runs)
{
	static const char *const sets[][4] = {
		{ "l1.classify=true", NULL },
		{ "l2.size_kb=0", "layout.kind=linear", NULL },
		{ "l1.sector_bytes=16", "l1.line_bytes=128", "l1.ways=full", NULL },
		{ "memory.n_tmus=4", "layout.kind=morton", "dram.preset=hbm2", NULL },
		{ "layout.kind=ytile", "l1.repl=plru", "dram.page_policy=close", NULL },
		{ "layout.kind=blocklinear", "l1.repl=random", "dram.preset=fixed", NULL },
		{ "layout.kind=6d", "l1.size_kb=0.5", "l1.ways=2", "l2.sector_bytes=0" },
		{ "layout.kind=xorblock", "l1.bank_map=linear", "memory.n_tmus=2", NULL },
	};
	char msg[600];
	for (size_t s = 0; s < sizeof(sets) / sizeof(sets[0]); s++) {
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 96;
		cfg.scene.height = 64;
		cfg.sampler.filter = s % 2 ? TMU_FILTER_TRILINEAR : TMU_FILTER_ME;
		for (int k = 0; k < 4 && sets[s][k]; k++)
			CHECK(sim_config_set_assignment(&cfg, sets[s][k], "test", msg, sizeof(msg)) == 0);
		CHECK(sim_config_check(&cfg, msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		struct sim_result *res = calloc(1, sizeof(*res));
		if (!CHECK(tex && res) || !CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) == 0)) {
			fprintf(stderr, "  %s\n", msg);
			tmu_texture_destroy(tex);
			free(res);
			return;
		}
		check_mem_laws(res);
		if (cfg.memory.n_tmus > 1)
			CHECK(res->mem.l1.bytes_in > res->mem.hier.unique_l1_bytes);
		sim_result_free(res);
		free(res);
		tmu_texture_destroy(tex);
	}
}

static char out[1 << 16], err[1 << 14];

/* The value of `key = N` in a report.txt section. */
static uint64_t report_value(const char *txt, const char *section, const char *key)
{
	const char *s = txt ? strstr(txt, section) : NULL;
	char pat[96];
	snprintf(pat, sizeof(pat), "\n%s = ", key);
	const char *k = s ? strstr(s, pat) : NULL;
	return k ? strtoull(k + strlen(pat), NULL, 10) : UINT64_MAX;
}

TEST(din_export_replays_to_the_same_l1_misses)
{
	const char *tmp = test_tmpdir("din_export");
	char dir[1100], din[1200], dram[1200], ram[1200], rep[1200];
	snprintf(dir, sizeof(dir), "%s", tmp);
	snprintf(din, sizeof(din), "%s/l1.din", dir);
	snprintf(dram, sizeof(dram), "%s/dram.trace", dir);
	snprintf(ram, sizeof(ram), "%s/ram.trace", dir);
	snprintf(rep, sizeof(rep), "%s/report.txt", dir);
	int rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "128",
			  "--height", "96", "--filter", "trilinear", "--out", dir, "--export-din", din,
			  "--export-dram", dram, NULL);
	if (!CHECK_EQ(rc, 0))
		fprintf(stderr, "  %s\n", err);
	size_t len;
	char *txt = test_read_file(rep, &len);
	char *d = test_read_file(din, &len);
	char misses_png[1200];
	snprintf(misses_png, sizeof(misses_png), "%s/misses.png", dir);
	CHECK(test_file_exists(misses_png));
	if (!CHECK(txt && d)) {
		free(txt);
		free(d);
		return;
	}
	struct sim_config cfg;
	struct mem_hier_config hc;
	char msg[300];
	sim_config_default(&cfg);
	CHECK(sim_config_memory(&cfg, &hc, msg, sizeof(msg)) == 0);
	struct mem_cache *c = mem_cache_create(&hc.l1, "l1", msg, sizeof(msg));
	uint64_t lines = 0, f;
	bool well_formed = true;
	for (char *p = d; *p; ) {
		unsigned long long a;
		unsigned size;
		int used = 0;
		well_formed &= sscanf(p, "r %llx %x\n%n", &a, &size, &used) == 2 && used > 0 &&
			       size == hc.l1.line_bytes && a % size == 0;
		if (!well_formed)
			break;
		mem_cache_access(c, a, 0, &f);
		lines++;
		p += used;
	}
	CHECK(well_formed);
	CHECK(lines > 1000);
	CHECK_EQ(lines, report_value(txt, "[result.l1]", "accesses"));
	CHECK_EQ(mem_cache_stats(c)->misses, report_value(txt, "[result.l1]", "misses"));
	mem_cache_destroy(c);
	free(d);
	/* the DRAM stream: one line per burst, DRAMsim3 form */
	char *t = test_read_file(dram, &len);
	uint64_t n = 0;
	for (size_t i = 0; t && i < len; i++)
		n += t[i] == '\n';
	CHECK_EQ(n, report_value(txt, "[result.dram]", "bursts"));
	CHECK(t && strncmp(t, "0x", 2) == 0 && strstr(t, " READ 0\n"));
	free(t);
	char dir2[1200], refpng[1300];
	snprintf(dir2, sizeof(dir2), "%s/noref", dir);
	rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "128",
		      "--height", "96", "--filter", "trilinear", "--out", dir2, "--export-dram", ram,
		      "--dram-format", "ramulator", "--set", "quality.reference=false", NULL);
	CHECK_EQ(rc, 0);
	snprintf(refpng, sizeof(refpng), "%s/reference.png", dir2);
	CHECK(!test_file_exists(refpng));
	snprintf(refpng, sizeof(refpng), "%s/misses.png", dir2);
	CHECK(test_file_exists(refpng));
	t = test_read_file(ram, &len);
	CHECK(t && strstr(t, " R\n"));
	free(t);
	free(txt);
	/* bad export flags */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--out", dir,
			  "--export-dram", ram, "--dram-format", "dinero", NULL), 2);
	CHECK_CONTAINS(err, "--dram-format");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--out", dir,
			  "--export-din", "/nonexistent/dir/x.din", NULL), 2);
	CHECK_CONTAINS(err, "--export-din");
}

TEST(memory_keys_bad_geometry_is_a_clear_error)
{
	static const char *const bad[][2] = {
		{ "l1.line_bytes=48", "l1.line_bytes" },
		{ "l1.ways=0", "l1.ways" },
		{ "l1.ways=3", "l1.size_kb" },
		{ "l1.size_kb=0.3", "l1.size_kb" },
		{ "l2.line_bytes=100", "l2.line_bytes" },
		{ "layout.block_w=3", "layout.block_w" },
		{ "dram.channels=3", "dram.channels" },
		{ "dram.preset=ddr9", "dram.preset" },
		{ "l1.repl=lfu", "l1.repl" },
		{ "memory.n_tmus=0", "memory.n_tmus" },
		{ "l2.size_kb=4194304", "l2.size_kb" },   /* 4 GiB: too many lines */
	};
	const char *dir = test_tmpdir("mem_bad");
	char d[1100];
	snprintf(d, sizeof(d), "%s/out", dir);
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		err[0] = '\0';
		int rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--out", d, "--set",
				  bad[i][0], NULL);
		CHECK_EQ(rc, 2);
		if (!CHECK_CONTAINS(err, bad[i][1]))
			fprintf(stderr, "  for %s\n", bad[i][0]);
		CHECK(strchr(err, '\n') == err + strlen(err) - 1);
		CHECK(!test_file_exists(d));
	}
	/* and the keys print back what they parse */
	struct sim_config cfg;
	char msg[300], buf[64];
	sim_config_default(&cfg);
	CHECK(sim_config_set(&cfg, "l1.ways", "full", "t", msg, sizeof(msg)) == 0);
	for (size_t k = 0; k < sim_config_key_count(); k++) {
		if (strcmp(sim_config_key_name(k), "l1.ways") == 0) {
			sim_config_key_format(&cfg, k, buf, sizeof(buf));
			CHECK(strcmp(buf, "full") == 0);
		}
	}
}

/* The swizzled layout through the whole model, functional and timed: the same
 * lines as blocked (the swizzle stays inside a 64 B block = one L1 line), so
 * the same L1 and DRAM counts, and fewer bank conflicts with the linear bank
 * map, which is what the swizzle is for. */
TEST(layout_xorblock_runs_through_the_model)
{
	const char *kinds[2] = { "layout.kind=blocked", "layout.kind=xorblock" };
	const char *echo[2] = { "\nkind = blocked\n", "\nkind = xorblock\n" };
	const char *modes[2] = { "functional", "timed" };
	for (int m = 0; m < 2; m++) {
		uint64_t conflicts[2] = { 0, 0 }, misses[2] = { 0, 0 }, bursts[2] = { 0, 0 };
		for (int k = 0; k < 2; k++) {
			char dir[1100], rep[1200];
			snprintf(dir, sizeof(dir), "%s", test_tmpdir("xorblock_run"));
			snprintf(rep, sizeof(rep), "%s/report.txt", dir);
			int rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width",
					  "96", "--height", "64", "--mode", modes[m], "--out", dir, "--set",
					  kinds[k], "--set", "l1.bank_map=linear", "--set",
					  "quality.reference=false", NULL);
			if (!CHECK_EQ(rc, 0))
				fprintf(stderr, "  %s\n", err);
			size_t len;
			char *txt = test_read_file(rep, &len);
			if (!CHECK(txt))
				return;
			CHECK(strstr(txt, echo[k]) != NULL);
			conflicts[k] = report_value(txt, "[result.memory]", "bank_conflict_ops");
			misses[k] = report_value(txt, "[result.l1]", "misses");
			bursts[k] = report_value(txt, "[result.dram]", "bursts");
			if (m == 1)
				CHECK(report_value(txt, "[result.timing]", "cycles") != UINT64_MAX);
			free(txt);
		}
		CHECK(conflicts[0] != UINT64_MAX && conflicts[0] > 0);
		CHECK(conflicts[1] < conflicts[0]);
		CHECK_EQ(misses[1], misses[0]);
		CHECK_EQ(bursts[1], bursts[0]);
		/* a compressed texture with an L1 of decoded texels: both address
		 * streams (blocks and decoded fill) through the general path */
		char dir[1100], rep[1200];
		snprintf(dir, sizeof(dir), "%s", test_tmpdir("xorblock_run"));
		snprintf(rep, sizeof(rep), "%s/report.txt", dir);
		int rc = test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "96",
				  "--height", "64", "--mode", modes[m], "--out", dir, "--set",
				  "layout.kind=xorblock", "--set", "texture.format=bc1", "--set",
				  "memory.l1_holds=decoded", "--set", "quality.reference=false", NULL);
		if (!CHECK_EQ(rc, 0))
			fprintf(stderr, "  %s\n", err);
		size_t len;
		char *txt = test_read_file(rep, &len);
		CHECK(txt && report_value(txt, "[result.l1]", "misses") > 0 &&
		      report_value(txt, "[result.dram]", "bursts") > 0);
		free(txt);
	}
}

/* An allocator that refuses every allocation after the first `budget`. */
static int alloc_budget;

static void *budget_alloc(void *ud, void *ptr, size_t size)
{
	(void)ud;
	if (size == 0) {
		free(ptr);
		return NULL;
	}
	if (alloc_budget-- <= 0)
		return NULL;
	return realloc(ptr, size);
}

TEST(mem_set_that_cannot_grow_says_so)
{
	struct mem_set s;
	const struct tmusim_allocator a = { budget_alloc, NULL };
	alloc_budget = 1;   /* the first table only */
	tmusim_set_allocator(&a);
	CHECK(mem_set_init(&s) == 0);
	int last = 1;
	uint64_t added = 0;
	for (uint64_t k = 0; k < 1000000 && last >= 0; k++) {
		last = mem_set_insert(&s, k * 7919);
		added += last == 1;
	}
	tmusim_set_allocator(NULL);
	CHECK_EQ(last, -1);
	CHECK(s.lost);
	CHECK(added > 0 && added < s.cap);
	CHECK_EQ(mem_set_insert(&s, 0), 0);   /* what it holds, it still knows */
	mem_set_clear(&s);
	CHECK(!s.lost);
	mem_set_free(&s);
}

TEST(configuration_filled_by_code_is_checked_like_a_parsed_one)
{
	char msg[1400];
	struct sim_config cfg;
	sim_config_default(&cfg);
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	struct sim_result *res = calloc(1, sizeof(*res));
	if (!CHECK(tex && res)) {
		tmu_texture_destroy(tex);
		free(res);
		return;
	}
	static const char *const want[] = { "memory.tmu_tile: out of range", "memory.issue: not one of",
					     "timing.mode: not one of", "raster.tile: out of range",
					     "l1.ways: out of range", "scene.far: out of range" };
	for (int c = 0; c < 6; c++) {
		sim_config_default(&cfg);
		cfg.scene.width = 8;
		cfg.scene.height = 8;
		switch (c) {
		case 0: cfg.memory.tmu_tile = 0; break;
		case 1: cfg.memory.issue = 7; break;
		case 2: cfg.timing.mode = 5; break;
		case 3: cfg.raster.tile = 0; break;
		case 4: cfg.mem.l1.ways = 1u << 30; break;
		default: cfg.scene.far = NAN; break;
		}
		CHECK(sim_config_check(&cfg, msg, sizeof(msg)) < 0);
		CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) < 0);
		CHECK_CONTAINS(msg, want[c]);
		sim_result_free(res);
	}
	sim_config_default(&cfg);
	cfg.texture.format = 99;
	CHECK(sim_texture_load(&cfg.texture, msg, sizeof(msg)) == NULL);
	CHECK_CONTAINS(msg, "texture.format: not one of its values");
	free(res);
	tmu_texture_destroy(tex);
}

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

/* The value of `key = N` in report section `sec` (0 if absent). */
static uint64_t value_of(const char *txt, const char *sec, const char *key)
{
	const char *s = txt ? strstr(txt, sec) : NULL;
	char k[80];
	snprintf(k, sizeof(k), "\n%s = ", key);
	const char *p = s ? strstr(s, k) : NULL;
	return p ? strtoull(p + strlen(k), NULL, 10) : 0;
}

/* Replays a din as Dinero does with sub-blocks: each record touches the
 * sub-blocks it covers, and a miss fetches them all (the export never mixes
 * present and missing sectors in one record). Counts records by label. */
static void replay_din(const char *d, const struct mem_cache_config *l1, uint64_t *r_recs,
		       uint64_t *r_misses, uint64_t *bytes, uint64_t *line_misses, bool *ok)
{
	char msg[256];
	struct mem_cache *c = mem_cache_create(l1, "l1", msg, sizeof(msg));
	*r_recs = *r_misses = 0;
	*ok = c != NULL;
	for (const char *p = d; c && p && *p;) {
		char lab;
		unsigned long long a, size;
		int used = 0;
		if (sscanf(p, "%c %llx %llx\n%n", &lab, &a, &size, &used) != 3 || used <= 0 ||
		    (lab != 'r' && lab != 'm') || !size) {
			*ok = false;
			break;
		}
		uint64_t line = a & ~(uint64_t)(l1->line_bytes - 1), m = 0, f;
		for (uint64_t s = (a - line) / l1->sector_bytes; s <= (a - line + size - 1) / l1->sector_bytes; s++)
			m |= 1ull << s;
		bool hit = mem_cache_access(c, a, m, &f);
		*ok &= hit || f == m;   /* a record that misses fetches all it covers */
		*r_recs += lab == 'r';
		*r_misses += lab == 'r' && !hit;
		p += used;
	}
	*bytes = c ? mem_cache_stats(c)->bytes_in : 0;
	*line_misses = c ? mem_cache_stats(c)->line_misses : 0;
	mem_cache_destroy(c);
}

TEST(din_export_sectored_and_per_unit_reproduces_the_l1)
{
	static const char *const runs[][6] = {
		{ "l1.sector_bytes=16", "layout.kind=morton", "sampler.filter=aniso16", "memory.n_tmus=1", "l1.line_bytes=64", "l1.ways=4" },
		{ "l1.sector_bytes=32", "layout.kind=linear", "sampler.filter=trilinear", "memory.n_tmus=2", "l1.line_bytes=128", "l1.ways=2" },
	};
	char out[4096], err[2048];
	for (size_t k = 0; k < 2; k++) {
		const char *dir = test_tmpdir("din_sectored");
		char din[1200], rep[1200];
		snprintf(din, sizeof(din), "%s/l1.din", dir);
		const char *args[32] = { "run", "--quiet", "--width", "96", "--height", "64",
					 "--out", dir, "--export-din", din };
		int n = 10;
		for (int j = 0; j < 6; j++) {
			args[n++] = "--set";
			args[n++] = runs[k][j];
		}
		if (!CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, args), 0))
			printf("  %s", err);
		snprintf(rep, sizeof(rep), "%s/report.txt", dir);
		size_t len;
		char *txt = test_read_file(rep, &len);
		unsigned units = k ? 2 : 1;
		struct mem_cache_config l1 = {
			.size_bytes = 16384, .line_bytes = k ? 128 : 64, .ways = k ? 2 : 4,
			.repl = MEM_REPL_LRU, .sector_bytes = k ? 32 : 16, .banks = 1, .bank_bytes = 4,
			.seed = 1,
		};
		uint64_t acc = 0, miss = 0, bytes = 0, lmiss = 0;
		for (unsigned u = 0; u < units; u++) {
			char p[1300];
			if (units == 1)
				snprintf(p, sizeof(p), "%s", din);
			else
				snprintf(p, sizeof(p), "%s/l1.%u.din", dir, u);
			char *d = test_read_file(p, &len);
			CHECK(d != NULL);
			uint64_t a, m, b, lm;
			bool ok;
			replay_din(d, &l1, &a, &m, &b, &lm, &ok);
			CHECK(ok);
			CHECK(d && strstr(d, "\nm "));   /* some accesses have several runs */
			acc += a, miss += m, bytes += b, lmiss += lm;
			free(d);
		}
		CHECK(acc > 1000);
		CHECK_EQ(acc, value_of(txt, "[result.l1]", "accesses"));
		CHECK_EQ(miss, value_of(txt, "[result.l1]", "misses"));
		CHECK_EQ(lmiss, value_of(txt, "[result.l1]", "line_misses"));
		CHECK_EQ(bytes, value_of(txt, "[result.l1]", "bytes_in"));
		free(txt);
	}
	/* several units cannot share one stream */
	CHECK(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "32",
		       "--height", "32", "--out", test_tmpdir("din_units"), "--set", "memory.n_tmus=2",
		       "--export-din", "-", NULL) != 0);
	CHECK_CONTAINS(err, "--export-din: 2 units need one file each");
}

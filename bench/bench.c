/*
 * bench.c — `make bench`: speed of the simulator on the default scene
 * (1024x768 plane, checker:16 512x512), on one thread and (part "threads")
 * on the machine's cores, with a check that both give the same image and
 * counters. Prints, per filter,
 * functional pixels and texel reads per second with and without the memory
 * hierarchy; the cache-only replay rate of TMU 0's L1 line stream (what
 * --export-din writes); the timed mode's simulated cycles per second; and
 * the peak resident memory. Wall-clock figures vary run to run on a shared
 * machine; docs/performance.md keeps measured values with date and machine.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "sim_config.h"
#include "sim_pool.h"
#include "sim_run.h"
#include "mem_cache.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

struct lines {
	uint64_t *a;
	size_t n, cap;
};

static void keep_line(void *ctx, const struct mem_l1_access *acc)
{
	struct lines *l = ctx;
	uint64_t addr = acc->line;
	if (acc->tmu)
		return;
	if (l->n == l->cap) {
		size_t ncap = l->cap ? 2 * l->cap : 1 << 20;
		uint64_t *n = realloc(l->a, ncap * sizeof(*n));
		if (!n)
			return;
		l->a = n;
		l->cap = ncap;
	}
	l->a[l->n++] = addr;
}

/* lean: workload.texel_stats = false (no distinct texels, no bank conflicts) */
static int one_lean(const struct sim_config *cfg, const struct tmu_texture *tex, const char *filter,
		    bool memory, bool lean, struct sim_opts *opts, struct sim_result *res, double *secs)
{
	char msg[600];
	struct sim_config c = *cfg;
	if (sim_config_set(&c, "sampler.filter", filter, "bench", msg, sizeof(msg)) < 0)
		return -1;
	c.memory.enabled = memory;
	c.workload.texel_stats = !lean;
	double t0 = now_s();
	int rc = sim_run_opts(&c, NULL, tex, opts, res, msg, sizeof(msg));
	*secs = now_s() - t0;
	if (rc < 0)
		fprintf(stderr, "bench: %s: %s\n", filter, msg);
	return rc;
}

static int one(const struct sim_config *cfg, const struct tmu_texture *tex, const char *filter,
	       bool memory, struct sim_opts *opts, struct sim_result *res, double *secs)
{
	return one_lean(cfg, tex, filter, memory, false, opts, res, secs);
}

/* Cache-only replay of TMU 0's L1 line stream of the default run (me5). */
static int replay(const struct sim_config *cfg, const struct tmu_texture *tex)
{
	char msg[600];
	struct sim_result res;
	double secs;
	struct lines l = { 0 };
	struct sim_opts o = { .line_hook = keep_line, .line_ctx = &l };
	if (one(cfg, tex, "me5", true, &o, &res, &secs) < 0)
		return -1;
	struct mem_hier_config hc;
	sim_config_memory(cfg, &hc, msg, sizeof(msg));
	struct mem_cache *c = mem_cache_create(&hc.l1, "l1", msg, sizeof(msg));
	if (!c) {
		fprintf(stderr, "bench: %s\n", msg);
		free(l.a);
		sim_result_free(&res);
		return -1;
	}
	uint64_t f;
	double t0 = now_s();
	for (size_t i = 0; i < l.n; i++)
		mem_cache_access(c, l.a[i], 0, &f);
	double rs = now_s() - t0;
	printf("cache-only replay: %zu L1 line lookups in %.3f s = %.0f lookups/s (misses %llu, run's %llu)\n",
	       l.n, rs, l.n / rs, (unsigned long long)mem_cache_stats(c)->misses,
	       (unsigned long long)res.mem.l1.misses);
	mem_cache_destroy(c);
	free(l.a);
	sim_result_free(&res);
	return 0;
}

/* The timed mode on the default run, for me5 (the default filter) and for
 * trilinear (fewer ops per simulated cycle). */
static int timed(const struct sim_config *cfg, const struct tmu_texture *tex)
{
	static const char *const which[] = { "me5", "trilinear" };
	for (int f = 0; f < 2; f++) {
		struct sim_config c = *cfg;
		struct sim_result res;
		double secs;
		c.timing.mode = SIM_MODE_TIMED;
		if (one(&c, tex, which[f], true, NULL, &res, &secs) < 0)
			return -1;
		printf("timed %s: %llu simulated cycles in %.3f s = %.0f cycles/s (%llu skipped), %.0f pixels/s, %.2f ops/cycle\n",
		       which[f], (unsigned long long)res.timing.r.cycles, secs,
		       res.timing.r.cycles / secs, (unsigned long long)res.timing.r.skipped_cycles,
		       res.covered_pixels / secs, (double)res.tmu.ops / (double)res.timing.r.cycles);
		sim_result_free(&res);
	}
	return 0;
}

/* The functional runs with the hierarchy and timed me5 on one thread and on
 * `threads` (a pool of threads - 1 workers), best of `reps`; the outputs
 * compared. */
static int threads_part(const struct sim_config *cfg, const struct tmu_texture *tex, unsigned threads,
			int reps)
{
	char msg[200];
	struct sim_pool *pool = sim_pool_create(threads - 1, msg, sizeof(msg));
	if (!pool) {
		fprintf(stderr, "bench: %s\n", msg);
		return -1;
	}
	static const char *const which[] = { "trilinear", "me5", "ewa", "me5" };
	int rc = 0;
	for (int f = 0; f < 4 && !rc; f++) {
		struct sim_config c = *cfg;
		bool timed = f == 3;
		if (timed)
			c.timing.mode = SIM_MODE_TIMED;
		double best[2] = { 1e30, 1e30 };
		struct sim_result r[2];
		for (int t = 0; t < 2 && !rc; t++)
			for (int k = 0; k < reps && !rc; k++) {
				struct sim_opts o = { .pool = t ? pool : NULL };
				double secs;
				if (one(&c, tex, which[f], true, &o, &r[t], &secs) < 0) {
					rc = -1;
					break;
				}
				best[t] = secs < best[t] ? secs : best[t];
				if (k + 1 < reps)
					sim_result_free(&r[t]);
			}
		if (rc)
			break;
		size_t px = (size_t)r[0].width * r[0].height * 3;
		bool same = memcmp(r[0].image, r[1].image, px) == 0 &&
			    memcmp(&r[0].tmu, &r[1].tmu, sizeof(r[0].tmu)) == 0 &&
			    r[0].mem.l1.misses == r[1].mem.l1.misses &&
			    r[0].mem.hier.dram_bytes_requested == r[1].mem.hier.dram_bytes_requested &&
			    r[0].timing.r.cycles == r[1].timing.r.cycles;
		if (timed)
			printf("timed %-9s 1 thread %.3f s (%.2f M cycles/s), %u threads %.3f s (%.2f M cycles/s), %.2fx, outputs %s\n",
			       which[f], best[0], r[0].timing.r.cycles / best[0] / 1e6, threads, best[1],
			       r[1].timing.r.cycles / best[1] / 1e6, best[0] / best[1], same ? "identical" : "DIFFER");
		else
			printf("%-15s 1 thread %.3f s (%.2f M px/s), %u threads %.3f s (%.2f M px/s), %.2fx, outputs %s\n",
			       which[f], best[0], r[0].covered_pixels / best[0] / 1e6, threads, best[1],
			       r[1].covered_pixels / best[1] / 1e6, best[0] / best[1], same ? "identical" : "DIFFER");
		if (!same)
			rc = -1;
		sim_result_free(&r[0]);
		sim_result_free(&r[1]);
	}
	sim_pool_destroy(pool);
	return rc;
}

static const char *const parts[] = { "trilinear", "aniso16", "me5", "ewa", "replay", "timed", "threads" };

/* With no arguments every part runs, otherwise only the parts named. */
static bool wanted(int argc, char **argv, const char *part)
{
	if (argc < 2)
		return true;
	for (int i = 1; i < argc; i++)
		if (!strcmp(argv[i], part))
			return true;
	return false;
}

int main(int argc, char **argv)
{
	char msg[600];
	for (int i = 1; i < argc; i++) {
		bool known = false;
		for (size_t k = 0; k < sizeof(parts) / sizeof(parts[0]); k++)
			known |= !strcmp(argv[i], parts[k]);
		if (!known) {
			fprintf(stderr, "bench: unknown part '%s' (expected trilinear, aniso16, me5, ewa, replay, timed or threads)\n",
				argv[i]);
			return 2;
		}
	}
	struct sim_config cfg;
	sim_config_default(&cfg);
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	if (!tex) {
		fprintf(stderr, "bench: %s\n", msg);
		return 1;
	}
	printf("tmusim bench: default scene %ux%u, texture %s, one thread (part threads: the cores)\n", cfg.scene.width,
	       cfg.scene.height, cfg.texture.source);
	printf("%-10s %-9s %9s %14s %14s\n", "filter", "memory", "seconds", "pixels/s", "texel reads/s");
	struct sim_result res;
	double secs;
	int rc = 0;
	for (int f = 0; f < 4 && !rc; f++) {
		if (!wanted(argc, argv, parts[f]))
			continue;
		/* none, hierarchy, hierarchy with workload.texel_stats = false */
		for (int m = 0; m < 3 && !rc; m++) {
			if (one_lean(&cfg, tex, parts[f], m >= 1, m == 2, NULL, &res, &secs) < 0) {
				rc = 1;
				break;
			}
			printf("%-10s %-9s %9.3f %14.0f %14.0f\n", parts[f],
			       m == 2 ? "hier-lean" : m ? "hierarchy" : "none", secs,
			       res.covered_pixels / secs, res.tmu.taps / secs);
			sim_result_free(&res);
		}
	}
	if (!rc && wanted(argc, argv, "replay") && replay(&cfg, tex) < 0)
		rc = 1;
	if (!rc && wanted(argc, argv, "timed") && timed(&cfg, tex) < 0)
		rc = 1;
	if (!rc && wanted(argc, argv, "threads")) {
		unsigned n = sim_pool_cores();
		printf("threads: the hierarchy's runs on 1 and %u threads (best of 3 each):\n", n);
		if (n < 2)
			printf("threads: one core here, nothing to compare\n");
		else if (threads_part(&cfg, tex, n, 3) < 0)
			rc = 1;
	}
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	printf("peak resident memory: %.1f MB\n", ru.ru_maxrss / 1024.0);
	tmu_texture_destroy(tex);
	return rc;
}

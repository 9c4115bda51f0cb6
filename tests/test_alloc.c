/*
 * test_alloc.c — the allocator hook (base/tmusim_alloc.h) and the
 * allocation-failure walk: a small representative run through the library
 * (configuration file, procedural and netpbm textures, a functional run with
 * the memory model, a timed run, a reference and its quality, a trace
 * written, replayed and read as CSV) is counted, then run again once per
 * allocation with exactly that allocation failing. Each failure must come
 * back as an error (-1 or NULL) with a message, leave no block allocated
 * (the allocator's own count of live blocks and bytes is the leak check, so
 * it works where LeakSanitizer does not) and not crash (ASan in `make asan`).
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "trace_csv.h"
#include "trace_file.h"
#include "tmusim_alloc.h"
#include "test.h"

/* The test's allocator: a header in front of each block holds its size. */
union blk {
	max_align_t align;
	size_t size;
};

struct walk {
	size_t calls;        /* allocations and growths so far */
	size_t fail_at;      /* this call fails (1-based); 0: none */
	size_t failed_size;  /* the size the failed call asked for */
	long live_blocks;
	size_t live_bytes;
	size_t peak_blocks;
};

static void *walk_fn(void *ud, void *ptr, size_t size)
{
	struct walk *w = ud;
	if (size == 0) {                          /* free */
		union blk *b = (union blk *)ptr - 1;
		w->live_blocks--;
		w->live_bytes -= b->size;
		free(b);
		return NULL;
	}
	if (++w->calls == w->fail_at) {
		w->failed_size = size;
		return NULL;
	}
	if (!ptr) {                               /* allocate */
		union blk *b = malloc(sizeof(*b) + size);
		if (!b)
			return NULL;
		b->size = size;
		w->live_blocks++;
		w->live_bytes += size;
		if ((size_t)w->live_blocks > w->peak_blocks)
			w->peak_blocks = (size_t)w->live_blocks;
		return b + 1;
	}
	union blk *old = (union blk *)ptr - 1;    /* resize */
	size_t osize = old->size;
	union blk *b = realloc(old, sizeof(*b) + size);
	if (!b)
		return NULL;
	b->size = size;
	w->live_bytes = w->live_bytes - osize + size;
	return b + 1;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
	const uint8_t *b = p;
	for (size_t i = 0; i < n; i++)
		h = (h ^ b[i]) * 1099511628211ull;
	return h;
}

/* A run's image, mask, work and miss arrays, and its main counters. */
static uint64_t result_hash(uint64_t h, const struct sim_result *r)
{
	size_t n = (size_t)r->width * r->height;
	h = fnv(h, r->image, 3 * n);
	h = fnv(h, r->mask, n);
	h = fnv(h, r->work, 4 * n);
	if (r->misses)
		h = fnv(h, r->misses, 4 * n);
	if (r->latency)
		h = fnv(h, r->latency, 4 * n);
	uint64_t c[] = { r->tmu.requests, r->mem.l1.hits, r->mem.l1.misses, r->mem.dram.bursts,
			 r->timing.r.cycles, r->mem.n_frames };
	return fnv(h, c, sizeof(c));
}

struct paths {
	char ini[400], pgm[400], trace[400], csv[400];
};

static int set(struct sim_config *cfg, const char *kv, char *err, size_t n)
{
	return sim_config_set_assignment(cfg, kv, "test", err, n);
}

/*
 * The walked run. Returns 0, or -1 with a reason in err; frees everything it
 * made either way. *hash gets a hash of every result (on success).
 */
static int scenario(const struct paths *p, uint64_t *hash, char *err, size_t errlen)
{
	struct sim_config cfg;
	struct tmu_texture *tex = NULL, *pgm = NULL;
	struct sim_result *res = calloc(4, sizeof(*res));   /* the caller's: plain calloc */
	int rc = -1;
	uint64_t h = 14695981039346656037ull;
	if (!res) {
		snprintf(err, errlen, "test: out of memory");
		return -1;
	}
	sim_config_default(&cfg);
	/* an INI file (the loader's buffer), then the 16x12 screen */
	if (sim_config_load_ini(&cfg, p->ini, err, errlen) < 0 || sim_config_check(&cfg, err, errlen) < 0)
		goto out;
	/* a small procedural texture, and a netpbm one */
	if (!(tex = sim_texture_load(&cfg.texture, err, errlen)))
		goto out;
	struct sim_texture_config tc = cfg.texture;
	snprintf(tc.source, sizeof(tc.source), "%s", p->pgm);
	if (!(pgm = sim_texture_load(&tc, err, errlen)))
		goto out;
	/* functional with the memory model (the default scene) */
	if (sim_run(&cfg, NULL, tex, &res[0], err, errlen) < 0)
		goto out;
	h = result_hash(h, &res[0]);
	/* the ideal reference without memory, and the quality against it */
	struct tmu_sampler_config ref_smp = cfg.sampler;
	struct sim_config rcfg = cfg;
	if (set(&rcfg, "sampler.filter=ewa_ideal", err, errlen) < 0)
		goto out;
	ref_smp = rcfg.sampler;
	struct sim_opts nomem = { .no_memory = true };
	if (sim_run_opts(&cfg, &ref_smp, tex, &nomem, &res[1], err, errlen) < 0)
		goto out;
	if (sim_quality(&res[0], &res[1], NULL, NULL, err, errlen) < 0)
		goto out;
	h = fnv(h, &res[0].quality.ssim, sizeof(double));
	/* timed, on the netpbm texture, two units */
	struct sim_config tcfg = cfg;
	if (set(&tcfg, "timing.mode=timed", err, errlen) < 0 ||
	    set(&tcfg, "memory.n_tmus=2", err, errlen) < 0 ||
	    sim_config_check(&tcfg, err, errlen) < 0)
		goto out;
	if (sim_run(&tcfg, NULL, pgm, &res[2], err, errlen) < 0)
		goto out;
	h = result_hash(h, &res[2]);
	/* a trace written from the first run's scene, replayed, read as CSV */
	FILE *f = fopen(p->trace, "wb");
	if (!f) {
		snprintf(err, errlen, "%.400s: cannot write", p->trace);
		goto out;
	}
	struct trace_header th;
	trace_header_init(&th);
	th.width = cfg.scene.width;
	th.height = cfg.scene.height;
	th.n_textures = 1;
	snprintf(th.tex[0].format, sizeof(th.tex[0].format), "rgba8_srgb");
	snprintf(th.tex[0].source, sizeof(th.tex[0].source), "checker:16");
	th.tex[0].width = th.tex[0].height = 64;
	struct trace_writer *w = trace_writer_open(f, true, &th, err, errlen);
	if (!w) {
		fclose(f);
		goto out;
	}
	struct trace_scene_stream st;
	struct trace_record rec;
	trace_scene_stream_start(&st, &cfg.scene, &cfg.raster, tex->width, tex->height);
	int wrc = 0;
	while (wrc == 0 && trace_scene_stream_next(&st, &rec))
		wrc = trace_writer_put(w, &rec, err, errlen);
	if (trace_writer_close(w, err, errlen) < 0 || wrc < 0) {
		fclose(f);
		goto out;
	}
	fclose(f);
	struct sim_opts replay = { .trace_path = p->trace };
	if (sim_run_opts(&cfg, NULL, tex, &replay, &res[3], err, errlen) < 0)
		goto out;
	h = result_hash(h, &res[3]);
	FILE *cf = fopen(p->csv, "rb");
	if (!cf) {
		snprintf(err, errlen, "%.400s: cannot read", p->csv);
		goto out;
	}
	struct trace_csv *c = trace_csv_open(cf, p->csv, err, errlen);
	int got = c ? 1 : -1;
	while (got == 1) {
		got = trace_csv_next(c, &rec, err, errlen);
		if (got == 1)
			h = fnv(h, &rec.s, sizeof(rec.s));
	}
	trace_csv_close(c);
	fclose(cf);
	if (got < 0)
		goto out;
	*hash = h;
	rc = 0;
out:
	for (int i = 0; i < 4; i++)
		sim_result_free(&res[i]);
	free(res);
	tmu_texture_destroy(tex);
	tmu_texture_destroy(pgm);
	return rc;
}

static bool make_inputs(struct paths *p)
{
	const char *dir = test_tmpdir("alloc_walk");
	snprintf(p->ini, sizeof(p->ini), "%s/run.ini", dir);
	snprintf(p->pgm, sizeof(p->pgm), "%s/tex.pgm", dir);
	snprintf(p->trace, sizeof(p->trace), "%s/run.tmt", dir);
	snprintf(p->csv, sizeof(p->csv), "%s/dump.csv", dir);
	static const char ini[] = "[scene]\nwidth = 16\nheight = 12\n[texture]\nsize = 64\n";
	uint8_t pgm[15 + 32 * 32];
	memcpy(pgm, "P5\n32 32\n255\n", 13);
	size_t hl = 13;
	for (size_t i = 0; i < 32 * 32; i++)
		pgm[hl + i] = (uint8_t)(i * 37 + (i >> 5) * 11);
	static const char csv[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n"
				  "0.5,0.5,0.25,0.25,0.002,0,0,0.002\n"
				  "1.5,0.5,0.75,0.5,0.01,0.001,0.0005,0.02\n";
	return test_write_file(p->ini, ini, sizeof(ini) - 1) &&
	       test_write_file(p->pgm, pgm, hl + 32 * 32) &&
	       test_write_file(p->csv, csv, sizeof(csv) - 1);
}

TEST(allocator_hook_routes_every_block_and_changes_no_result)
{
	struct paths p;
	if (!CHECK(make_inputs(&p)))
		return;
	char err[512];
	uint64_t h_libc = 0, h_hook = 0;
	CHECK(tmusim_get_allocator() == NULL);
	if (!CHECK(scenario(&p, &h_libc, err, sizeof(err)) == 0)) {
		fprintf(stderr, "  %s\n", err);
		return;
	}
	struct walk w = { 0 };
	struct tmusim_allocator a = { walk_fn, &w };
	tmusim_set_allocator(&a);
	CHECK(tmusim_get_allocator() == &a);
	int rc = scenario(&p, &h_hook, err, sizeof(err));
	tmusim_set_allocator(NULL);
	CHECK(rc == 0);
	CHECK(w.calls > 100);
	CHECK(w.peak_blocks > 10);
	CHECK_EQ(w.live_blocks, 0);
	CHECK_EQ(w.live_bytes, 0);
	CHECK_EQ(h_hook, h_libc);
	/* the wrappers' own rules */
	w = (struct walk){ 0 };
	tmusim_set_allocator(&a);
	void *z = tmusim_malloc(0), *c0 = tmusim_calloc(0, 8);
	CHECK(z && c0);
	CHECK(tmusim_calloc(SIZE_MAX / 2, 4) == NULL);   /* overflow: never asked */
	uint8_t *q = tmusim_calloc(3, 5);
	CHECK(q && q[0] == 0 && q[14] == 0);
	q = tmusim_realloc(q, 100);
	CHECK(q != NULL);
	CHECK(tmusim_realloc(q, 0) == NULL);                /* frees */
	tmusim_free(z);
	tmusim_free(c0);
	tmusim_free(NULL);
	tmusim_set_allocator(NULL);
	CHECK_EQ(w.calls, 4);
	CHECK_EQ(w.live_blocks, 0);
}

TEST(every_allocation_failure_is_reported_and_leaks_nothing)
{
	struct paths p;
	if (!CHECK(make_inputs(&p)))
		return;
	char err[512];
	uint64_t h;
	struct walk w = { 0 };
	struct tmusim_allocator a = { walk_fn, &w };
	tmusim_set_allocator(&a);
	int rc = scenario(&p, &h, err, sizeof(err));
	tmusim_set_allocator(NULL);
	if (!CHECK(rc == 0))
		return;
	size_t n = w.calls;
	unsigned bad_rc = 0, bad_msg = 0, leaks = 0, no_memory_word = 0;
	for (size_t k = 1; k <= n; k++) {
		w = (struct walk){ .fail_at = k };
		err[0] = '\0';
		tmusim_set_allocator(&a);
		rc = scenario(&p, &h, err, sizeof(err));
		tmusim_set_allocator(NULL);
		bool ok = true;
		if (rc != -1) {
			bad_rc++;
			ok = false;
		} else if (!err[0]) {
			bad_msg++;
			ok = false;
		} else if (!strstr(err, "out of memory")) {
			no_memory_word++;
			ok = false;
		}
		if (w.live_blocks != 0 || w.live_bytes != 0) {
			leaks++;
			ok = false;
		}
		if (!ok || getenv("TMUSIM_ALLOC_WALK_VERBOSE"))
			fprintf(stderr, "  allocation %zu of %zu (%zu bytes): rc %d, \"%s\", %ld blocks "
				"(%zu bytes) left\n", k, n, w.failed_size, rc, err, w.live_blocks,
				w.live_bytes);
	}
	CHECK_EQ(bad_rc, 0);
	CHECK_EQ(bad_msg, 0);
	CHECK_EQ(no_memory_word, 0);
	CHECK_EQ(leaks, 0);
	if (getenv("TMUSIM_ALLOC_WALK_VERBOSE"))
		fprintf(stderr, "  walked %zu allocations\n", n);
}

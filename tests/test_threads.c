/* test_threads.c — the threaded core: every output the same for every
 * thread count (run, compare, sweep, replay; functional and timed; the
 * memory model's issue orders, several units, a material, decode on fill),
 * errors named the same, and the pool itself. */
#include <pthread.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "sim_pool.h"
#include "tmusim_alloc.h"
#include "test.h"

static char out[1 << 16], err[1 << 14];

/* Runs `args` (ending before the output options) with -j 1, 2 and 8 into
 * tmp/NAME-j1 ... and checks the files are the same. */
static void same_for_every_thread_count(const char *tmp, const char *name, int nargs,
					const char **args, const char *const *files, size_t nf)
{
	static const char *const js[] = { "1", "2", "8" };
	char dirs[3][1100];
	for (int j = 0; j < 3; j++) {
		const char *a[40];
		int n = 0;
		for (int i = 0; i < nargs; i++)
			a[n++] = args[i];
		snprintf(dirs[j], sizeof(dirs[j]), "%s/%s-j%s", tmp, name, js[j]);
		a[n++] = "--quiet";
		a[n++] = "-j";
		a[n++] = js[j];
		a[n++] = "--out";
		a[n++] = dirs[j];
		if (!CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, a), 0))
			fprintf(stderr, "  %s -j %s: %s\n", name, js[j], err);
	}
	for (int j = 1; j < 3; j++)
		for (size_t f = 0; f < nf; f++)
			if (!CHECK(test_same_output(dirs[0], dirs[j], files[f])))
				fprintf(stderr, "  %s: -j %s\n", name, js[j]);
}

TEST(every_output_is_the_same_for_1_2_and_8_threads)
{
	const char *tmp = test_tmpdir("threads_same");
	static const char *const run_files[] = { "image.png", "reference.png", "error.png",
						 "workload.png", "misses.png", "report.txt",
						 "report.json" };
	/* 160 x 120: 19,200 requests, 75 batches of 256 on the pool */
	static const char *cfgs[][16] = {
		{ "run", "--width", "160", "--height", "120", NULL },
		{ "run", "--width", "160", "--height", "120", "--filter", "ewa", "--set",
		  "memory.issue=pixel", NULL },
		{ "run", "--width", "160", "--height", "120", "--filter", "aniso16", "--set",
		  "memory.n_tmus=4", "--set", "layout.kind=linear", NULL },
		{ "run", "--width", "128", "--height", "96", "--config", "docs/experiments/bindings.ini",
		  "--set", "scene.material_bindings=3", "--set", "memory.l1_holds=decoded", NULL },
		{ "run", "--width", "96", "--height", "64", "--mode", "timed", "--set",
		  "memory.n_tmus=2", NULL },
		{ "run", "--width", "160", "--height", "120", "--scene", "sky", "--set", "texture.type=cube",
		  "--set", "texture.size=64", "--filter", "trilinear", NULL },
	};
	for (size_t c = 0; c < sizeof(cfgs) / sizeof(cfgs[0]); c++) {
		int n = 0;
		while (cfgs[c][n])
			n++;
		char name[32];
		snprintf(name, sizeof(name), "run%zu", c);
		same_for_every_thread_count(tmp, name, n, cfgs[c], run_files,
					    sizeof(run_files) / sizeof(run_files[0]));
	}
	static const char *const cmp_files[] = { "compare.csv", "contact.png", "quality_cost.svg",
						 "workload-me5.png", "misses-trilinear.png" };
	const char *cmp[] = { "compare", "--width", "128", "--height", "96", "--filters",
			      "trilinear,me5,ewa" };
	same_for_every_thread_count(tmp, "cmp", 7, cmp, cmp_files, 5);
	static const char *const sweep_files[] = { "sweep.csv", "points/0003/report.txt" };
	const char *sw[] = { "sweep", "--width", "96", "--height", "64", "--set", "l1.size_kb=1,4",
			     "--set", "layout.kind=linear,blocked" };
	same_for_every_thread_count(tmp, "sweep", 9, sw, sweep_files, 2);
}

/* The L1 stage (-j 3 and more) adds a quad's misses to its pixels late:
 * a pixel whose requests start again (the next frame, the whole of a small
 * screen still in the stage's chunk) had its earlier quads' misses added
 * after the new frame's reset, so misses.png counted two frames. */
TEST(l1_stage_misses_of_a_pixel_revisited_while_pending)
{
	const char *tmp = test_tmpdir("l1_stage_revisit");
	static const char *const files[] = { "misses.png", "report.txt", "report.json" };
	const char *args[] = { "run", "--scene", "quad", "--width", "32", "--height", "24",
			       "--frames", "3" };
	same_for_every_thread_count(tmp, "quad", 9, args, files, 3);
}

TEST(replays_are_the_same_for_every_thread_count)
{
	const char *tmp = test_tmpdir("threads_replay");
	char trace[1100];
	snprintf(trace, sizeof(trace), "%s/t.tmt", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--width", "128",
			  "--height", "96", "--set", "scene.frames=2", "--filter", "aniso8", "-o", trace,
			  NULL), 0);
	static const char *const files[] = { "image.png", "workload.png", "misses.png", "report.txt",
					     "report.json" };
	const char *rp[] = { "replay", trace };
	same_for_every_thread_count(tmp, "replay", 2, rp, files, 5);
	/* a real capture's colour check: colours.txt too */
	char cap[1100];
	snprintf(cap, sizeof(cap), "%s/nb.tmt", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--capture",
			  "tests/data/capture/neverball-aniso8", "-o", cap, NULL), 0);
	static const char *const cfiles[] = { "colours.txt", "report.txt", "image.png" };
	const char *cc[] = { "replay", cap, "--check-colours" };
	same_for_every_thread_count(tmp, "colours", 3, cc, cfiles, 3);
}

/* Writes `src` (a text trace) to dst with the header's samplers made 2,
 * the records from `from` on using sampler 1, and record `bad` (if not 0)
 * replaced by a malformed line. */
static bool rewrite_trace(const char *src, const char *dst, unsigned from, unsigned bad)
{
	size_t len;
	char *t = test_read_file(src, &len);
	char *o = t ? malloc(len + 64) : NULL;
	if (!o) {
		free(t);
		return false;
	}
	size_t n_o = 0;
	long rec = -1;
	for (char *p = t; p < t + len;) {
		char *e = memchr(p, '\n', (size_t)(t + len - p));
		size_t n = e ? (size_t)(e - p) + 1 : (size_t)(t + len - p);
		if (rec < 0) {
			if (n >= 10 && strncmp(p, "samplers 1", 10) == 0) {
				memcpy(o + n_o, "samplers 2\n", 11);
				n_o += 11;
			} else {
				memcpy(o + n_o, p, n);
				n_o += n;
			}
			if (strncmp(p, "records", 7) == 0)
				rec = 0;
		} else if (bad && rec == (long)bad) {
			memcpy(o + n_o, "1 2 zz\n", 7);
			n_o += 7;
			rec++;
		} else {
			/* x y frame texture sampler ...: the fifth field */
			memcpy(o + n_o, p, n);
			if (rec >= (long)from) {
				char *q = o + n_o;
				for (int f = 0; f < 4; f++)
					q = strchr(q, ' ') + 1;
				*q = '1';
			}
			n_o += n;
			rec++;
		}
		p += n;
	}
	bool ok = test_write_file(dst, o, n_o);
	free(o);
	free(t);
	return ok;
}

/* Requests of a 3D texture whose second sampler (ewa, which samples no 3D
 * texture) is first used at record 1500, and a malformed line at record
 * 2500: the source runs ahead of the filtering on threads, yet the first
 * failure in stream order is the one named, whatever the threads; no
 * output is written. */
TEST(threaded_errors_name_the_first_bad_record)
{
	const char *tmp = test_tmpdir("threads_errors");
	char text[1100], both[1100], late[1100];
	snprintf(text, sizeof(text), "%s/t.trace", tmp);
	snprintf(both, sizeof(both), "%s/both.trace", tmp);
	snprintf(late, sizeof(late), "%s/late.trace", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--width", "96",
			  "--height", "72", "--set", "texture.type=3d", "--set", "texture.layers=4",
			  "--filter", "trilinear", "-o", text, NULL), 0);
	CHECK(rewrite_trace(text, both, 1500, 2500));
	CHECK(rewrite_trace(text, late, 1u << 30, 2500));
	char first[2][1200] = { "", "" };
	const char *js[] = { "1", "2", "8" };
	/* functional, then timed on two units (whose queues take records
	 * ahead of their turn): the same message */
	for (int mode = 0; mode < 2; mode++)
	for (int f = 0; f < 2; f++)
		for (int j = 0; j < 3; j++) {
			char d[1100], rep[1200];
			snprintf(d, sizeof(d), "%s/o%d%d%d", tmp, mode, f, j);
			snprintf(rep, sizeof(rep), "%s/report.txt", d);
			err[0] = '\0';
			int rc = test_cli(out, sizeof(out), err, sizeof(err), "replay", f ? late : both, "--quiet",
					  "--set", "sampler1.filter=ewa", "-j", js[j], "--mode",
					  mode ? "timed" : "functional", "--set", mode ? "memory.n_tmus=2" : "memory.n_tmus=1",
					  "--out", d, NULL);
			CHECK(rc != 0);
			CHECK(!test_file_exists(rep));
			if (j == 0 && mode == 0) {
				snprintf(first[f], sizeof(first[f]), "%s", err);
				if (f == 0) {
					CHECK_CONTAINS(err, "both.trace: record 1500 (pixel ");
					CHECK_CONTAINS(err, "sampler1 on texture 0: sampler.filter: ewa does not sample 3D textures");
				} else {
					CHECK_CONTAINS(err, "late.trace:");
					CHECK_CONTAINS(err, "bad record");
				}
			} else if (!CHECK(strcmp(err, first[f]) == 0)) {
				fprintf(stderr, "  -j %s said %s  -j 1 said %s", js[j], err, first[f]);
			}
		}
}

/* A trace whose first 300 records are texel fetches outside the level:
 * empty plans (colour 0, no ops), so a batch's or a queue's first ops have
 * no array yet; and every run's reference has no memory model (no ops at
 * all). The outputs are the same for every thread count, and under `make
 * asan` (UBSan) no pointer is made from a NULL array. */
TEST(empty_plans_and_runs_without_memory_on_threads)
{
	const char *tmp = test_tmpdir("threads_empty");
	char text[1100], fetch[1100];
	snprintf(text, sizeof(text), "%s/t.trace", tmp);
	snprintf(fetch, sizeof(fetch), "%s/fetch.trace", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--width", "32",
			  "--height", "16", "--filter", "trilinear", "-o", text, NULL), 0);
	size_t len;
	char *t = test_read_file(text, &len);
	char *o = t ? malloc(len + 16384) : NULL;
	CHECK(o != NULL);
	if (!o) {
		free(t);
		return;
	}
	size_t n_o = 0;
	long rec = -1;
	for (char *p = t; p < t + len;) {
		char *e = memchr(p, '\n', (size_t)(t + len - p));
		size_t n = e ? (size_t)(e - p) + 1 : (size_t)(t + len - p);
		if (rec >= 0 && rec < 300) {
			/* x y frame texture sampler kept, then a fetch past the level */
			char *q = p;
			for (int f = 0; f < 5; f++)
				q = strchr(q, ' ') + 1;
			memcpy(o + n_o, p, (size_t)(q - p));
			n_o += (size_t)(q - p);
			n_o += (size_t)sprintf(o + n_o, "fetch 99999 5 0\n");
			rec++;
		} else {
			memcpy(o + n_o, p, n);
			n_o += n;
			if (rec >= 0 || strncmp(p, "records", 7) == 0)
				rec++;
		}
		p += n;
	}
	CHECK(rec > 300);
	CHECK(test_write_file(fetch, o, n_o));
	free(o);
	free(t);
	static const char *const files[] = { "image.png", "reference.png", "misses.png", "report.txt",
					     "report.json" };
	const char *quad[] = { "replay", fetch, "--set", "memory.n_tmus=2" };
	same_for_every_thread_count(tmp, "quad", 4, quad, files, 5);
	const char *pixel[] = { "replay", fetch, "--set", "memory.issue=pixel" };
	same_for_every_thread_count(tmp, "pixel", 4, pixel, files, 5);
	const char *timed[] = { "replay", fetch, "--mode", "timed", "--set", "memory.n_tmus=2" };
	same_for_every_thread_count(tmp, "timed", 6, timed, files, 5);
	/* the fetches counted as out of range: the records were read as meant */
	char rep[1200];
	snprintf(rep, sizeof(rep), "%s/quad-j8/report.txt", tmp);
	char *r = test_read_file(rep, &len);
	CHECK(r != NULL);
	if (r)
		CHECK_CONTAINS(r, "fetch_out_of_range = 300");
	free(r);
}

/* The library's blocks through a counting allocator (thread-safe: the
 * pool's workers allocate too): the peak of the bytes live at once. */
union peak_blk {
	max_align_t align;
	size_t size;
};

struct peak {
	pthread_mutex_t mu;
	size_t live, peak;
};

static void *peak_fn(void *ud, void *ptr, size_t size)
{
	struct peak *pk = ud;
	union peak_blk *b = ptr ? (union peak_blk *)ptr - 1 : NULL;
	size_t old = b ? b->size : 0;
	if (size == 0) {
		free(b);
		b = NULL;
	} else {
		union peak_blk *n = realloc(b, sizeof(*n) + size);
		if (!n)
			return NULL;
		n->size = size;
		b = n;
	}
	pthread_mutex_lock(&pk->mu);
	pk->live = pk->live - old + size;
	if (pk->live > pk->peak)
		pk->peak = pk->live;
	pthread_mutex_unlock(&pk->mu);
	return b ? b + 1 : NULL;
}

/* Timed, two units: unit 0's tiles filtered with ewa_ideal at lod_bias -2
 * (hundreds of ops a request), unit 1's with nearest, so unit 1 runs ahead
 * and unit 0's queue takes nearly all of unit 0's requests. Their ops were
 * copied into the queue without bound (a 512x512 replay peaked at 1.47 GB,
 * 53 MB before the queues held ops); now past SIM_QUEUE_OPS (37.7 MB) a
 * queued request is planned again when its unit takes it. The outputs are
 * the same for every thread count (re-planned requests included), and the
 * library's peak in one such run on 2 threads stays under 128 MiB (85 MB
 * here; 255 MB with the queues unbounded). */
TEST(timed_queues_hold_bounded_ops)
{
	const char *tmp = test_tmpdir("threads_queues");
	char text[1100], skew[1100];
	snprintf(text, sizeof(text), "%s/t.trace", tmp);
	snprintf(skew, sizeof(skew), "%s/skew.trace", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--scene", "plane45",
			  "--width", "128", "--height", "128", "--filter", "ewa_ideal", "--set",
			  "sampler.lod_bias=-2", "--set", "texture.size=1024", "-o", text, NULL), 0);
	size_t len;
	char *t = test_read_file(text, &len);
	char *o = t ? malloc(len + 64) : NULL;
	CHECK(o != NULL);
	if (!o) {
		free(t);
		return;
	}
	/* samplers 2, and sampler 1 on the odd columns of 8-pixel tiles
	 * (memory.tmu_tile = 8: unit 1's) */
	size_t n_o = 0;
	bool records = false;
	for (char *p = t; p < t + len;) {
		char *e = memchr(p, '\n', (size_t)(t + len - p));
		size_t n = e ? (size_t)(e - p) + 1 : (size_t)(t + len - p);
		if (!records && n >= 10 && strncmp(p, "samplers 1", 10) == 0) {
			memcpy(o + n_o, "samplers 2\n", 11);
			n_o += 11;
		} else {
			memcpy(o + n_o, p, n);
			if (records && (strtol(p, NULL, 10) / 8) % 2 == 1) {
				char *q = o + n_o;
				for (int f = 0; f < 4; f++)
					q = strchr(q, ' ') + 1;
				*q = '1';
			}
			n_o += n;
			records |= strncmp(p, "records", 7) == 0;
		}
		p += n;
	}
	CHECK(test_write_file(skew, o, n_o));
	free(o);
	free(t);
	static const char *const files[] = { "image.png", "misses.png", "latency.png", "report.txt",
					     "report.json" };
	const char *args[] = { "replay", skew, "--mode", "timed", "--set", "memory.n_tmus=2", "--set",
			       "sampler1.filter=nearest", "--set", "quality.reference=false" };
	same_for_every_thread_count(tmp, "skew", 10, args, files, 5);
	struct peak pk = { .mu = PTHREAD_MUTEX_INITIALIZER };
	struct tmusim_allocator a = { peak_fn, &pk };
	char od[1100];
	snprintf(od, sizeof(od), "%s/peak", tmp);
	tmusim_set_allocator(&a);
	int rc = test_cli(out, sizeof(out), err, sizeof(err), "replay", skew, "--mode", "timed", "--set",
			  "memory.n_tmus=2", "--set", "sampler1.filter=nearest", "--set",
			  "quality.reference=false", "--set", "out.images=false", "--set",
			  "timing.efficiency=false", "--quiet", "-j", "2",
			  "--out", od, NULL);
	tmusim_set_allocator(NULL);
	CHECK_EQ(rc, 0);
	CHECK_EQ(pk.live, 0);
	if (!CHECK(pk.peak < 128u << 20))
		fprintf(stderr, "  peak %.1f MB\n", pk.peak / 1e6);
}

static int g_ran[64];

static void mark(void *arg)
{
	int *p = arg;
	for (volatile int i = 0; i < 10000; i++)
		;
	(*p)++;
}

/* The pool runs every task once, on workers or on the waiting thread; a
 * pool of 0 workers and no pool at all run them too. */
TEST(pool_runs_every_task_once)
{
	char why[200];
	for (unsigned w = 0; w < 4; w++) {
		struct sim_pool *p = w == 3 ? NULL : sim_pool_create(w * 3, why, sizeof(why));
		CHECK(w == 3 || p != NULL);
		CHECK_EQ(sim_pool_workers(p), w == 3 ? 0 : w * 3);
		struct sim_task t[64];
		memset(g_ran, 0, sizeof(g_ran));
		for (int round = 0; round < 3; round++) {
			for (int i = 0; i < 64; i++) {
				t[i] = (struct sim_task){ .fn = mark, .arg = &g_ran[i] };
				sim_pool_submit(p, &t[i]);
			}
			/* waited out of order: every one still runs once */
			for (int i = 63; i >= 0; i--)
				sim_pool_wait(p, &t[i]);
		}
		for (int i = 0; i < 64; i++)
			CHECK_EQ(g_ran[i], 3);
		sim_pool_destroy(p);
	}
	CHECK(sim_pool_create(SIM_POOL_MAX_WORKERS + 1, why, sizeof(why)) == NULL);
	CHECK_CONTAINS(why, "workers");
	CHECK(sim_pool_cores() >= 1);
}

/* workload.texel_stats = false skips the distinct-texel count and the L1
 * bank conflicts (functional mode): those figures are n/a (null in JSON)
 * and every other byte of every output is the same; timed mode keeps the
 * bank cycles, which time its data stage. */
TEST(texel_stats_off_changes_only_its_figures)
{
	const char *tmp = test_tmpdir("texel_stats");
	static const char *const modes[2] = { "functional", "timed" };
	for (int m = 0; m < 2; m++) {
		char on[1100], off[1100], path[1200];
		snprintf(on, sizeof(on), "%s/sta-%d", tmp, m);
		snprintf(off, sizeof(off), "%s/stb-%d", tmp, m);
		/* 4-byte banks of 2: bilinear quads conflict */
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "96",
				  "--height", "64", "--mode", modes[m], "--set", "l1.banks=2", "--out", on, NULL), 0);
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "96",
				  "--height", "64", "--mode", modes[m], "--set", "l1.banks=2", "--set",
				  "workload.texel_stats=false", "--out", off, NULL), 0);
		static const char *const imgs[] = { "image.png", "reference.png", "error.png", "workload.png",
						    "misses.png" };
		for (size_t i = 0; i < sizeof(imgs) / sizeof(imgs[0]); i++)
			CHECK(test_same_output(on, off, imgs[i]));
		snprintf(path, sizeof(path), "%s/report.txt", on);
		char *a = test_read_file(path, &(size_t){ 0 });
		snprintf(path, sizeof(path), "%s/report.txt", off);
		char *b = test_read_file(path, &(size_t){ 0 });
		CHECK(a && b);
		CHECK(b && strstr(b, "\ndistinct_texels = n/a\n"));
		CHECK(a && !strstr(a, "distinct_texels = n/a"));
		/* line by line: only these differ (and the folder's name) */
		static const char *const may[] = { "dir = ", "texel_stats = ", "distinct_texels = ",
						   "distinct_texels_per_pixel = ", "bank_conflict_ops = ",
						   "bank_conflict_cycles = " };
		int differ = 0, banks_na = 0;
		for (char *x = a, *y = b; a && b && *x && *y;) {
			char *xe = strchr(x, '\n'), *ye = strchr(y, '\n');
			if (!xe || !ye)
				break;
			*xe = *ye = '\0';
			if (strcmp(x, y) != 0) {
				bool ok = false;
				for (size_t k = 0; k < sizeof(may) / sizeof(may[0]); k++)
					ok |= strncmp(x, may[k], strlen(may[k])) == 0;
				CHECK(ok);
				if (!ok)
					fprintf(stderr, "differs: '%s' / '%s'\n", x, y);
				differ++;
				banks_na += strncmp(y, "bank_conflict", 13) == 0 && strstr(y, "n/a") != NULL;
			}
			x = xe + 1;
			y = ye + 1;
		}
		/* functional: the bank figures n/a; timed: counted as before */
		CHECK_EQ(banks_na, m == 0 ? 2 : 0);
		CHECK(differ >= 4);
		free(a);
		free(b);
		snprintf(path, sizeof(path), "%s/report.json", off);
		char *j = test_read_file(path, &(size_t){ 0 });
		CHECK(j && strstr(j, "\"distinct_texels\": null"));
		free(j);
	}
}

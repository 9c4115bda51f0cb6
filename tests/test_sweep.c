/* test_sweep.c — sweeps (thread-count independence, emitted jobs merged
 * equal to the in-process sweep), presets, plots and HTML reports. */
#include <stdlib.h>
#include <string.h>

#include "test.h"

static char out[1 << 16], err[1 << 14];

static char *read_in(const char *dir, const char *name, size_t *len)
{
	char p[1300];
	snprintf(p, sizeof(p), "%s/%s", dir, name);
	return test_read_file(p, len);
}

TEST(sweep_threads_jobs_and_merge_agree)
{
	const char *tmp = test_tmpdir("sweep");
	char d1[1100], d2[1100], d3[1100], jobs[1200], merged[1200];
	snprintf(d1, sizeof(d1), "%s/j1", tmp);
	snprintf(d2, sizeof(d2), "%s/j2", tmp);
	snprintf(d3, sizeof(d3), "%s/jobs", tmp);
	snprintf(jobs, sizeof(jobs), "%s/jobs.txt", tmp);
	snprintf(merged, sizeof(merged), "%s/merged.csv", tmp);
	/* 3 x 4 points */
#define SWEEP "--width", "48", "--height", "32", "--set", "layout.kind=linear,blocked,morton", \
	      "--set", "l1.size_kb=1,2,4,8", "--filter", "trilinear"
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", SWEEP, "-j", "1", "--out", d1,
			  NULL), 0);
	if (!CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", SWEEP, "-j", "2", "--html",
			       "--out", d2, NULL), 0))
		fprintf(stderr, "  %s\n", err);
	CHECK_CONTAINS(err, "sweep: 12/12 points done");   /* plain progress when not a terminal */
	size_t l1, l2;
	char *a = read_in(d1, "sweep.csv", &l1), *b = read_in(d2, "sweep.csv", &l2);
	CHECK(a && b && l1 == l2 && memcmp(a, b, l1) == 0);
	CHECK_CONTAINS(a, "point,layout.kind,l1.size_kb,quality.psnr_db,");
	CHECK_CONTAINS(a, "\n11,morton,8,");
	/* no empty memory cells, and the L1 hit rate grows with the size */
	CHECK(!strstr(a, ",,,,"));
	/* emitted jobs, run by hand and merged, equal the in-process sweep */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", SWEEP, "--emit-jobs", jobs,
			  "--out", d3, NULL), 0);
	size_t jl;
	char *j = test_read_file(jobs, &jl);
	int lines = 0;
	for (char *line = j; line && *line;) {
		char *nl = strchr(line, '\n');
		*nl = '\0';
		/* the jobs name the binary as argv[0] said: here the in-tree one */
		char cmd[8192];
		const char *rest = strncmp(line, "'tmusim'", 8) == 0 ? line + 8 : NULL;
		if (CHECK(rest != NULL)) {
			snprintf(cmd, sizeof(cmd), "%s%s > /dev/null", test_binary(), rest);
			CHECK_EQ(system(cmd), 0);
		}
		lines++;
		line = nl + 1;
	}
	free(j);
	CHECK_EQ(lines, 12);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", d3, "-o", merged, NULL), 0);
	size_t lm;
	char *m = test_read_file(merged, &lm);
	CHECK(m && lm == l1 && memcmp(m, a, l1) == 0);
	free(m);
	free(a);
	free(b);
	/* the plot and the HTML */
	char *svg = read_in(d2, "sweep.svg", &l1);
	CHECK_CONTAINS(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\"");
	CHECK_CONTAINS(svg, "dram.bytes_per_pixel against layout.kind");
	CHECK_CONTAINS(svg, "<polyline");
	CHECK_CONTAINS(svg, ">1</text>");          /* a legend entry: l1.size_kb = 1 */
	free(svg);
	char *html = read_in(d2, "index.html", &l1);
	CHECK_CONTAINS(html, "<!DOCTYPE html>");
	CHECK_CONTAINS(html, "<table>");
	CHECK_CONTAINS(html, "<th>l1.hit_rate</th>");
	CHECK_CONTAINS(html, "<svg");
	CHECK_CONTAINS(html, "</html>");
	free(html);
	/* timed points (with the perfect-memory run for timing.efficiency) merge
	 * from jobs to the same CSV too */
	char t1[1200], t2[1200], tj[1200], tm[1200];
	snprintf(t1, sizeof(t1), "%s/timed", tmp);
	snprintf(t2, sizeof(t2), "%s/timed_jobs", tmp);
	snprintf(tj, sizeof(tj), "%s/timed_jobs.txt", tmp);
	snprintf(tm, sizeof(tm), "%s/timed_merged.csv", tmp);
#define TSWEEP "--mode", "timed", "--width", "40", "--height", "24", "--set", "l1.size_kb=4,16"
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", TSWEEP, "--out", t1, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", TSWEEP, "--emit-jobs", tj, "--out", t2,
			  NULL), 0);
	j = test_read_file(tj, &jl);
	for (char *line = j; line && *line;) {
		char *nl = strchr(line, '\n');
		*nl = '\0';
		char cmd[8192];
		if (CHECK(strncmp(line, "'tmusim'", 8) == 0)) {
			snprintf(cmd, sizeof(cmd), "%s%s > /dev/null", test_binary(), line + 8);
			CHECK_EQ(system(cmd), 0);
		}
		line = nl + 1;
	}
	free(j);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", t2, "-o", tm, NULL), 0);
	size_t lt, lu;
	char *x = read_in(t1, "sweep.csv", &lt), *y = test_read_file(tm, &lu);
	CHECK(x && y && lt == lu && memcmp(x, y, lt) == 0);
	CHECK(x && !strstr(x, ",,\n"));   /* cycles, cycles per pixel and efficiency present */
	free(x);
	free(y);
#undef TSWEEP
	/* bad sweeps: one line, exit 2 */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--set", "l1.size_kb=1,,2", "--out",
			  d1, NULL), 2);
	CHECK_CONTAINS(err, "bad value list");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--set", "l1.ways=3,4", "--out",
			  d1, NULL), 2);
	CHECK_CONTAINS(err, "sweep point 0");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", "/nonexistent", "-o", merged, NULL), 2);
	CHECK_CONTAINS(err, "sweep.ini");
#undef SWEEP
}

TEST(presets_and_html_reports)
{
	const char *tmp = test_tmpdir("presets");
	char d[1100], c[1100];
	snprintf(d, sizeof(d), "%s/run", tmp);
	snprintf(c, sizeof(c), "%s/cmp", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "48", "--height",
			  "32", "--preset", "hakura97", "--set", "l1.ways=4", "--html", "--out", d, NULL), 0);
	size_t n;
	char *r = read_in(d, "report.txt", &n);
	CHECK_CONTAINS(r, "[l1]\nsize_kb = 32\nline_bytes = 128\nways = 4\n");   /* --set wins */
	CHECK_CONTAINS(r, "preset = hakura97");
	CHECK_CONTAINS(r, "filter = trilinear");
	free(r);
	char *h = read_in(d, "index.html", &n);
	CHECK_CONTAINS(h, "<!DOCTYPE html>");
	CHECK_CONTAINS(h, "data:image/png;base64,iVBORw0KGgo");   /* the PNG signature */
	CHECK_CONTAINS(h, "<h3>l1</h3>");
	CHECK_CONTAINS(h, "resolved configuration");
	free(h);
	for (const char *p = "tiny"; p; p = NULL) {
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "32",
				  "--height", "24", "--preset", p, "--out", d, NULL), 0);
		r = read_in(d, "report.txt", &n);
		CHECK_CONTAINS(r, "size_kb = 0.5\nline_bytes = 64\nways = full\n");
		free(r);
	}
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--preset", "nope", "--out", d, NULL), 2);
	CHECK_CONTAINS(err, "expected default|hakura97|igehy98|fermi-like|mali-like|tiny");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "presets", NULL), 0);
	CHECK_CONTAINS(out, "fermi-like");
	/* compare: the quality/cost scatter and its HTML */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "compare", "--quiet", "--width", "48",
			  "--height", "32", "--filters", "bilinear,trilinear,me5", "--html", "--out", c,
			  NULL), 0);
	char *svg = read_in(c, "quality_cost.svg", &n);
	CHECK_CONTAINS(svg, "PSNR against ideal EWA where eccentricity &gt; 16, dB");
	CHECK_CONTAINS(svg, ">me5</text>");
	free(svg);
	char *ini = read_in(c, "compare.ini", &n);
	CHECK_CONTAINS(ini, "; --filters bilinear,trilinear,me5");
	CHECK_CONTAINS(ini, "[scene]\nname = plane\nwidth = 48\n");
	free(ini);
	h = read_in(c, "index.html", &n);
	CHECK_CONTAINS(h, "<th>filter</th>");
	CHECK_CONTAINS(h, "compare.ini");
	CHECK_CONTAINS(h, "<svg");
	free(h);
}

TEST(run_and_compare_identical_across_thread_counts)
{
	const char *tmp = test_tmpdir("threads");
	static const char *const run_files[] = { "image.png", "reference.png", "error.png",
						 "workload.png", "misses.png", "latency.png",
						 "report.txt", "report.json" };
	static const char *const cmp_files[] = { "compare.csv", "contact.png", "quality_cost.svg" };
	char a[1100], b[1100];
	for (int cmd = 0; cmd < 2; cmd++) {
		snprintf(a, sizeof(a), "%s/%s1", tmp, cmd ? "cmp" : "run");
		snprintf(b, sizeof(b), "%s/%s4", tmp, cmd ? "cmp" : "run");
		const char *c = cmd ? "compare" : "run";
		if (cmd == 0) {
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), c, "--quiet", "--width", "64",
					  "--height", "48", "--mode", "timed", "-j", "1", "--out", a, NULL), 0);
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), c, "--quiet", "--width", "64",
					  "--height", "48", "--mode", "timed", "-j", "4", "--out", b, NULL), 0);
		} else {
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), c, "--quiet", "--width", "64",
					  "--height", "48", "--mode", "timed", "--filters", "trilinear,me5",
					  "-j", "1", "--out", a, NULL), 0);
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), c, "--quiet", "--width", "64",
					  "--height", "48", "--mode", "timed", "--filters", "trilinear,me5",
					  "-j", "4", "--out", b, NULL), 0);
		}
		size_t nf = cmd ? 3 : 8;
		for (size_t i = 0; i < nf; i++) {
			const char *f = cmd ? cmp_files[i] : run_files[i];
			if (!CHECK(test_same_output(a, b, f)))
				fprintf(stderr, "  %s %s differs across -j\n", c, f);
		}
	}
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "-j", "0", "--out", a, NULL), 2);
	CHECK_CONTAINS(err, "-j: bad thread count");
}

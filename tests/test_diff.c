/* test_diff.c — tmusim diff: two runs' values side by side. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_pngread.h"
#include "test.h"

static char out[1 << 17], err[1 << 14];

TEST(diff_two_runs_largest_changes_first)
{
	const char *dir = test_tmpdir("diff");
	char a[1100], b[1100], d[1100], p[1200];
	snprintf(a, sizeof(a), "%s/a", dir);
	snprintf(b, sizeof(b), "%s/b", dir);
	snprintf(d, sizeof(d), "%s/d", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "64", "--height", "48",
			  "--set", "l1.size_kb=16", "--out", a, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "64", "--height", "48",
			  "--set", "l1.size_kb=1", "--out", b, NULL), 0);
	/* the same run: nothing differs */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, a, NULL), 0);
	CHECK_CONTAINS(out, "\n0 of ");
	CHECK(strstr(out, "B / A") == NULL);
	/* a smaller L1: its size and misses change, the image does not */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, b, "-o", d, "--html", NULL), 0);
	CHECK_CONTAINS(out, "config.l1.size_kb");
	CHECK_CONTAINS(out, "0.0625");   /* 1 / 16 */
	CHECK_CONTAINS(out, "l1.misses ");
	CHECK(strstr(out, "quality.psnr_db") == NULL);   /* unchanged: not listed */
	/* the config key (changed) comes before any result ratio */
	char *k = strstr(out, "config.l1.size_kb"), *m = strstr(out, "l1.misses ");
	CHECK(k && m && k < m);
	snprintf(p, sizeof(p), "%s/diff.csv", d);
	size_t len;
	char *csv = test_read_file(p, &len);
	CHECK(csv && strncmp(csv, "key,a,b,ratio\n", 14) == 0);
	CHECK(csv && strstr(csv, "\nquality.psnr_db,") != NULL);   /* every key in the CSV */
	free(csv);
	/* diff.png: all zero (the same image), readable */
	snprintf(p, sizeof(p), "%s/diff.png", d);
	uint8_t *px;
	uint32_t w, h;
	unsigned c;
	char msg[300];
	CHECK(cli_png_read(p, &px, &w, &h, &c, msg, sizeof(msg)) == 0);
	if (px)
		CHECK(w >= 256 && w % 64 == 0);   /* small screens are drawn enlarged */
	free(px);
	snprintf(p, sizeof(p), "%s/index.html", d);
	CHECK(test_file_exists(p));
	/* bad input: one line, exit 2 */
	static const char *const bad[][2] = { { "nowhere", "cannot open" }, { NULL, "a folder without report.txt" } };
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", bad[0][0], a, NULL), 2);
	CHECK_CONTAINS(err, bad[0][1]);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", dir, a, NULL), 2);
	CHECK_CONTAINS(err, bad[1][1]);
	snprintf(p, sizeof(p), "%s/a/image.png", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", p, a, NULL), 2);
	CHECK_CONTAINS(err, "binary data, not a report");
	snprintf(p, sizeof(p), "%s/a/notes.txt", dir);
	CHECK(test_write_file(p, "hello\n", 6));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", p, a, NULL), 2);
	CHECK_CONTAINS(err, "no [result.*] values");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, NULL), 2);
	CHECK_CONTAINS(err, "needs two runs");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, b, "--bogus", NULL), 2);
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
}

/* compare's per-filter maps: one file per filter and kind, readable. */
TEST(compare_writes_every_filters_maps)
{
	const char *dir = test_tmpdir("cmpmaps");
	char d[1100], p[1200];
	snprintf(d, sizeof(d), "%s/c", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "compare", "--quiet", "--width", "48", "--height",
			  "32", "--filters", "trilinear,me5:adaptive", "--out", d, NULL), 0);
	static const char *const names[] = { "workload-trilinear.png", "workload-me5_adaptive.png",
					     "misses-trilinear.png", "misses-me5_adaptive.png" };
	for (int i = 0; i < 4; i++) {
		snprintf(p, sizeof(p), "%s/%s", d, names[i]);
		uint8_t *px = NULL;
		uint32_t w, h;
		unsigned c;
		char msg[300];
		if (!CHECK(cli_png_read(p, &px, &w, &h, &c, msg, sizeof(msg)) == 0))
			fprintf(stderr, "  %s\n", msg);
		free(px);
	}
}

/* Two sweeps compared point by point; a run against a sweep refused. */
TEST(diff_two_sweeps_point_by_point)
{
	const char *dir = test_tmpdir("diffsweep");
	char a[1100], b[1100];
	snprintf(a, sizeof(a), "%s/a", dir);
	snprintf(b, sizeof(b), "%s/b", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--quiet", "--width", "48", "--height",
			  "32", "--set", "l1.size_kb=1,4", "--set", "quality.reference=false", "--out", a, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--quiet", "--width", "48", "--height",
			  "32", "--set", "l1.size_kb=1,4", "--set", "quality.reference=false", "--set",
			  "layout.kind=linear", "--out", b, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, b, NULL), 0);
	CHECK_CONTAINS(out, "p0.l1.hit_rate");
	CHECK_CONTAINS(out, "p1.l1.bytes_per_pixel");
	char run[1100];
	snprintf(run, sizeof(run), "%s/r", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "16", "--height", "16",
			  "--out", run, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "diff", a, run, NULL), 2);
	CHECK_CONTAINS(err, "is a sweep but");
}

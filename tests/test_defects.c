/* test_defects.c — the defects of issue 14 section 5, each with the input
 * that showed it: stdout write failures, thread limits, swept keys, error
 * messages, byte-order marks, labels and counts in the summary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "sim_config.h"
#include "sim_run.h"
#include "test.h"
#include "trace_file.h"

static char out[1 << 16], err[1 << 14];

/* Runs the built binary through sh with stdout on /dev/full; returns its
 * exit code, stderr in err. */
static int run_to_full(const char *args)
{
	const char *tmp = test_tmpdir("defects_full");
	char errpath[1100], cmd[4096];
	snprintf(errpath, sizeof(errpath), "%s/stderr", tmp);
	snprintf(cmd, sizeof(cmd), "%s %s > /dev/full 2> %s", test_binary(), args, errpath);
	int st = system(cmd);
	size_t len;
	char *e = test_read_file(errpath, &len);
	snprintf(err, sizeof(err), "%s", e ? e : "");
	free(e);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(stdout_write_failures_are_errors)
{
	struct stat sb;
	if (stat("/dev/full", &sb) != 0 || !S_ISCHR(sb.st_mode)) {
		printf("  skipped: /dev/full is not a character device here\n");
		return;
	}
	const char *tmp = test_tmpdir("defects_stdout");
	char trace[1100], dir[1100], args[3000];
	snprintf(trace, sizeof(trace), "%s/t.trace", tmp);
	snprintf(dir, sizeof(dir), "%s/run", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--width", "8",
			  "--height", "8", "-o", trace, NULL), 0);
	char info[1200], run[1200];
	snprintf(info, sizeof(info), "trace info %s", trace);
	snprintf(run, sizeof(run), "run --width 8 --height 8 --out %s", dir);
	const char *const cmds[] = { "keys --markdown", "keys", "help", "presets", "version", info, run };
	for (size_t i = 0; i < sizeof(cmds) / sizeof(cmds[0]); i++) {
		snprintf(args, sizeof(args), "%s", cmds[i]);
		int rc = run_to_full(args);
		if (!CHECK_EQ(rc, 1))
			fprintf(stderr, "  command: %s\n", cmds[i]);
		CHECK_CONTAINS(err, "tmusim: stdout: write failed (No space left on device)");
		CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	}
	/* a command that prints nothing still succeeds */
	CHECK_EQ(run_to_full(strcat(run, " --quiet")), 0);
}

TEST(thread_count_has_one_limit_everywhere)
{
	const char *tmp = test_tmpdir("defects_threads");
	char d[1100], trace[1100];
	snprintf(d, sizeof(d), "%s/out", tmp);
	snprintf(trace, sizeof(trace), "%s/t.trace", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet", "--width", "8",
			  "--height", "8", "-o", trace, NULL), 0);
	static const char *const cmds[][2] = { { "run", NULL }, { "compare", NULL }, { "replay", "" },
					       { "sweep", "l1.size_kb=1,2" } };
	for (size_t i = 0; i < 4; i++) {
		const char *args[16];
		int n = 0;
		args[n++] = cmds[i][0];
		if (i == 2)
			args[n++] = trace;
		if (i == 3) {
			args[n++] = "--set";
			args[n++] = cmds[i][1];
		}
		args[n++] = "--quiet";
		args[n++] = "--out";
		args[n++] = d;
		args[n++] = "--width";
		args[n++] = "8";
		args[n++] = "--height";
		args[n++] = "8";
		args[n++] = "-j";
		args[n++] = "100";
		err[0] = '\0';
		if (!CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, args), 2))
			fprintf(stderr, "  command %s\n", cmds[i][0]);
		CHECK_CONTAINS(err, "-j: bad thread count (got \"100\", expected 1..64)");
		args[n - 1] = "65";
		CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, args), 2);
		args[n - 1] = "8";
		if (i != 1 && !CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, args), 0))
			fprintf(stderr, "  %s: %s\n", cmds[i][0], err);
	}
}

TEST(sweep_rejects_a_key_swept_twice)
{
	const char *tmp = test_tmpdir("defects_sweep_twice");
	char d[1100];
	snprintf(d, sizeof(d), "%s/out", tmp);
	err[0] = '\0';
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--quiet", "--width", "8", "--height",
			  "8", "--set", "l1.size_kb=1,2", "--set", "l1.size_kb=4,8", "--out", d, NULL), 2);
	CHECK_CONTAINS(err, "tmusim sweep: --set l1.size_kb: swept twice");
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	CHECK(!test_file_exists(d));
	err[0] = '\0';
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--quiet", "--width", "8", "--height",
			  "8", "--set", "sampler.filter=bilinear,trilinear", "--filters", "me3,me5", "--out", d,
			  NULL), 2);
	CHECK_CONTAINS(err, "sampler.filter is also swept");
	CHECK(!test_file_exists(d));
}

/* trace import of `text` into tmp/t.trace: the exit code, stderr in err. */
static int import_csv(const char *tmp, const char *text, size_t len)
{
	char csv[1100], tr[1100];
	snprintf(csv, sizeof(csv), "%s/in.csv", tmp);
	snprintf(tr, sizeof(tr), "%s/t.trace", tmp);
	CHECK(test_write_file(csv, text, len));
	err[0] = '\0';
	return test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--quiet", "--csv", csv,
			"-o", tr, NULL);
}

TEST(trace_import_long_headers_and_strict_rows)
{
	const char *tmp = test_tmpdir("defects_csv");
	char tmpdir[1100], tr[1200], d[1200];
	snprintf(tmpdir, sizeof(tmpdir), "%s", tmp);
	snprintf(tr, sizeof(tr), "%s/t.trace", tmpdir);
	snprintf(d, sizeof(d), "%s/replay", tmpdir);
	size_t cap = 1 << 18, n;
	char *t = malloc(cap);
	/* 1000 extra columns: a header of ~11 KB, rows of 1008 fields */
	n = (size_t)snprintf(t, cap, "x,y,s,t,dsdx,dtdx,dsdy,dtdy");
	for (int i = 0; i < 1000; i++)
		n += (size_t)snprintf(t + n, cap - n, ",extra_column_%04d", i);
	CHECK(n > 8191);
	for (int r = 0; r < 2; r++) {
		n += (size_t)snprintf(t + n, cap - n, "\n%d,%d,0.25,0.25,0.002,0,0,0.002", r + 1, 2 * r + 1);
		for (int i = 0; i < 1000; i++)
			n += (size_t)snprintf(t + n, cap - n, ",%d", i);
	}
	t[n++] = '\n';
	if (!CHECK_EQ(import_csv(tmpdir, t, n), 0))
		fprintf(stderr, "  %s", err);
	size_t len;
	char *got = test_read_file(tr, &len);
	CHECK_CONTAINS(got, "screen 3 4\n");
	CHECK_CONTAINS(got, "\n2 3 0 0 0 implicit 0.25 0.25 ");
	free(got);
	/* a 100 KB header, a bad number on line 3: the line is named right */
	n = (size_t)snprintf(t, cap, "x,y,s,t,dsdx,dtdx,dsdy,dtdy");
	while (n < 100000)
		n += (size_t)snprintf(t + n, cap - n, ",padding_column_name");
	n += (size_t)snprintf(t + n, cap - n, "\n");
	size_t fields = 1;
	for (size_t i = 0; i < n; i++)
		fields += t[i] == ',';
	for (int r = 0; r < 2; r++) {
		n += (size_t)snprintf(t + n, cap - n, "1,1,%s,0,0,0,0,0", r ? "zz" : "0");
		for (size_t i = 8; i < fields; i++)
			n += (size_t)snprintf(t + n, cap - n, ",0");
		t[n++] = '\n';
	}
	CHECK_EQ(import_csv(tmpdir, t, n), 2);
	CHECK_CONTAINS(err, "in.csv:3: column s: bad number (got \"zz\")");
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	free(t);
	/* one frame limit: import, the readers and replay agree */
	static const char frames_ok[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy,frame\n0,0,0.5,0.5,0.01,0,0,0.01,99999\n";
	CHECK_EQ(import_csv(tmpdir, frames_ok, sizeof(frames_ok) - 1), 0);
	got = test_read_file(tr, &len);
	CHECK_CONTAINS(got, "frames 100000\n");
	free(got);
	if (!CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", d, NULL), 0))
		fprintf(stderr, "  %s", err);
	static const struct {
		const char *csv, *msg;
	} bad[] = {
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy,frame\n0,0,0.5,0.5,0.01,0,0,0.01,999999\n",
		  "in.csv:2: column frame: out of range (got 999999, expected 0..99999)" },
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy,frame\n0,0,0.5,0.5,0.01,0,0,0.01,1.5\n",
		  "in.csv:2: column frame: not an integer (got 1.5)" },
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy,texture\n0,0,0.5,0.5,0.01,0,0,0.01,0.5\n",
		  "in.csv:2: column texture: not an integer (got 0.5)" },
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy,X\n0,0,0.5,0.5,0.01,0,0,0.01,3\n",
		  "in.csv:1: column x named twice (fields 1 and 9)" },
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n0,0,0.5,0.5,0.01,0,0,0.01\n0,0,0.5,0.5,0.01,0,0,0.01,7\n",
		  "in.csv:3: more fields than the header's 8" },
		{ "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n0,0,1e300,0.5,0.01,0,0,0.01\n",
		  "in.csv:2: column s: out of the fp32 range" },
	};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		CHECK_EQ(import_csv(tmpdir, bad[i].csv, strlen(bad[i].csv)), 2);
		if (!CHECK_CONTAINS(err, bad[i].msg))
			fprintf(stderr, "  case %zu\n", i);
		CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	}
	/* the text and binary readers take 1..100000 frames, no more */
	static const char hdr[] = "TMUSIM-TRACE 1\nscreen 4 4\nframes 100001\ntexture 0 rgba8_srgb 8 8 checker\nrecords\n";
	char p[1200];
	snprintf(p, sizeof(p), "%s/many.trace", tmpdir);
	CHECK(test_write_file(p, hdr, sizeof(hdr) - 1));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "info", p, NULL), 2);
	CHECK_CONTAINS(err, "frames: bad count (expected 1..100000)");
	err[0] = '\0';
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--set", "scene.frames=100001", "--out", d,
			  NULL), 2);
	CHECK_CONTAINS(err, "scene.frames: bad value (got \"100001\", expected an integer 1..100000)");
}

TEST(byte_order_marks_are_skipped)
{
	const char *tmp = test_tmpdir("defects_bom");
	char tmpdir[1100], ini[1200], d[1200];
	snprintf(tmpdir, sizeof(tmpdir), "%s", tmp);
	snprintf(ini, sizeof(ini), "%s/c.ini", tmpdir);
	snprintf(d, sizeof(d), "%s/out", tmpdir);
	static const char text[] = "\xEF\xBB\xBF[scene]\nwidth = 8\nheight = 6\n";
	CHECK(test_write_file(ini, text, sizeof(text) - 1));
	if (!CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--config", ini, "--out",
			       d, NULL), 0))
		fprintf(stderr, "  %s", err);
	char rep[1300];
	snprintf(rep, sizeof(rep), "%s/report.txt", d);
	size_t len;
	char *r = test_read_file(rep, &len);
	CHECK_CONTAINS(r, "[scene]\nname = plane\nwidth = 8\nheight = 6\n");
	free(r);
	static const char csv[] = "\xEF\xBB\xBFx,y,s,t,dsdx,dtdx,dsdy,dtdy\n1,0,0.5,0.5,0.01,0,0,0.01\n";
	if (!CHECK_EQ(import_csv(tmpdir, csv, sizeof(csv) - 1), 0))
		fprintf(stderr, "  %s", err);
}

TEST(summary_names_compression_frames_and_trace_source)
{
	const char *tmp = test_tmpdir("defects_summary");
	char tmpdir[1100], d[1200], tr[1200], want[1400];
	snprintf(tmpdir, sizeof(tmpdir), "%s", tmp);
	snprintf(d, sizeof(d), "%s/out", tmpdir);
	snprintf(tr, sizeof(tr), "%s/t.trace", tmpdir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "16", "--height", "16",
			  "--set", "texture.format=bc1", "--set", "quality.reference=false", "--out", d, NULL), 0);
	CHECK_CONTAINS(out, "texture checker:16 512x512 bc1 (10 levels)");
	CHECK(!strstr(out, "rgba8_srgb"));
	char rep[1300];
	snprintf(rep, sizeof(rep), "%s/report.txt", d);
	size_t len;
	char *r = test_read_file(rep, &len);
	CHECK_CONTAINS(r, "[result.texture]\nsource = checker:16\nformat = rgba8_srgb\ncompression = bc1\n");
	free(r);
	/* "1 frame", "1 record" */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--width", "8", "--height", "8",
			  "-o", tr, NULL), 0);
	CHECK_CONTAINS(out, " records, 1 frame, screen 8x8");
	static const char csv[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n1,0,0.5,0.5,0.01,0,0,0.01\n";
	CHECK_EQ(import_csv(tmpdir, csv, sizeof(csv) - 1), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--csv", "in.csv", NULL), 2);
	char csvp[1200];
	snprintf(csvp, sizeof(csvp), "%s/in.csv", tmpdir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--csv", csvp, "-o", tr,
			  NULL), 0);
	CHECK_CONTAINS(out, ": 1 record, 1 frame, screen 2x1\n");
	/* a replay is labelled by its trace, not by the scene keys */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--out", d, NULL), 0);
	snprintf(want, sizeof(want), "trace %s 2x1, texture checker:16", tr);
	CHECK_CONTAINS(out, want);
	CHECK(!strstr(out, "scene plane"));
}

/* One failing run: exit code, one line on stderr containing msg. */
static void run_fails(const char *msg, const char *const *args, int n)
{
	err[0] = '\0';
	CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), n, args), 2 - (strstr(msg, "max_mcycles") != NULL));
	if (!CHECK_CONTAINS(err, msg))
		fprintf(stderr, "  wanted: %s\n", msg);
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
}

TEST(error_messages_name_what_is_wrong)
{
	const char *tmp = test_tmpdir("defects_errors");
	char tmpdir[1100], d[1200], ini[1200], folder[1200];
	snprintf(tmpdir, sizeof(tmpdir), "%s", tmp);
	snprintf(d, sizeof(d), "%s/out", tmpdir);
	snprintf(ini, sizeof(ini), "%s/a.ini", tmpdir);
	snprintf(folder, sizeof(folder), "%s/folder.ppm", tmpdir);
	CHECK(mkdir(folder, 0777) == 0);
	/* the key that was set, not an internal name */
	const char *a1[] = { "run", "--quiet", "--mode", "timed", "--width", "512", "--height", "256",
			     "--set", "timing.max_mcycles=1", "--set", "quality.reference=false", "--out", folder };
	err[0] = '\0';
	CHECK_EQ(test_cli_args(out, sizeof(out), err, sizeof(err), 14, a1), 1);
	CHECK_CONTAINS(err, "timing.max_mcycles: stopped after 1 million cycles");
	CHECK(!strstr(err, "max_cycles "));
	/* folders where files are expected */
	char want[1400];
	const char *a2[] = { "run", "--texture", folder, "--out", d };
	snprintf(want, sizeof(want), "texture.source: %s: a folder, not a texture file", folder);
	run_fails(want, a2, 5);
	const char *a3[] = { "run", "--config", tmpdir, "--out", d };
	snprintf(want, sizeof(want), "tmusim: %s: a folder, not a configuration file", tmpdir);
	run_fails(want, a3, 5);
	/* checks combining keys say WHERE */
	const char *a4[] = { "run", "--mode", "timed", "--set", "memory.enabled=false", "--out", d };
	run_fails("tmusim: --mode: timing.mode: timed needs memory.enabled = true", a4, 7);
	const char *a5[] = { "run", "--set", "l1.size_kb=1", "--set", "l1.ways=64", "--out", d };
	run_fails("tmusim: --set: l1.ways: out of range (got 64", a5, 7);
	static const char text[] = "[timing]\nmode = timed\n[memory]\nissue = pixel\n";
	CHECK(test_write_file(ini, text, sizeof(text) - 1));
	const char *a6[] = { "run", "--config", ini, "--out", d };
	snprintf(want, sizeof(want), "tmusim: %s:4: memory.issue: timed mode issues in quad order", ini);
	run_fails(want, a6, 5);
	const char *a7[] = { "run", "--preset", "igehy98", "--set", "layout.kind=blocked", "--set",
			     "layout.block_w=3", "--out", d };
	run_fails("tmusim: --set: layout.block_w: not a power of two", a7, 9);
	CHECK(!test_file_exists(d));
}

TEST(trace_writer_full_disk_is_a_write_error)
{
	struct stat sb;
	if (stat("/dev/full", &sb) != 0 || !S_ISCHR(sb.st_mode)) {
		printf("  skipped: /dev/full is not a character device here\n");
		return;
	}
	for (int binary = 0; binary < 2; binary++) {
		FILE *f = fopen("/dev/full", "wb");   /* the device itself: nothing is renamed */
		if (!CHECK(f != NULL))
			return;
		char msg[600] = "";
		struct trace_header h;
		trace_header_init(&h);
		h.width = h.height = 64;
		h.n_textures = 1;
		snprintf(h.tex[0].format, sizeof(h.tex[0].format), "rgba8_srgb");
		snprintf(h.tex[0].source, sizeof(h.tex[0].source), "checker:16");
		struct trace_writer *w = trace_writer_open(f, binary, &h, msg, sizeof(msg));
		CHECK(w != NULL);
		struct trace_record rec = { .x = 1, .y = 2, .s = 0.5f, .t = 0.5f, .dsdx = 0.01f, .dtdy = 0.01f };
		int rc = 0;
		for (int i = 0; i < 100000 && rc == 0; i++)
			rc = trace_writer_put(w, &rec, msg, sizeof(msg));
		CHECK(rc < 0);   /* the put that hits the full disk fails */
		CHECK_CONTAINS(msg, "write failed (No space left on device)");
		msg[0] = '\0';
		CHECK(trace_writer_close(w, msg, sizeof(msg)) < 0);
		CHECK_CONTAINS(msg, "write failed (No space left on device)");
		CHECK(!strstr(msg, "must be a file"));
		fclose(f);
	}
}

/* report.txt and report.json of dir, into *txt and *json (caller frees). */
static void reports_of(const char *dir, char **txt, char **json)
{
	char p[1300];
	size_t len;
	snprintf(p, sizeof(p), "%s/report.txt", dir);
	*txt = test_read_file(p, &len);
	snprintf(p, sizeof(p), "%s/report.json", dir);
	*json = test_read_file(p, &len);
}

TEST(quality_not_computable_is_na_and_null)
{
	const char *tmp = test_tmpdir("defects_na");
	char tmpdir[1100], d[1200], tr[1200], p[1300];
	snprintf(tmpdir, sizeof(tmpdir), "%s", tmp);
	snprintf(d, sizeof(d), "%s/out", tmpdir);
	snprintf(tr, sizeof(tr), "%s/t.trace", tmpdir);
	char *txt, *json;
	/* 8x8: no 11x11 SSIM window fits; no pixel of eccentricity > 16 */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "8", "--height", "8", "--out",
			  d, NULL), 0);
	CHECK_CONTAINS(out, "SSIM n/a, MSE ");
	CHECK_CONTAINS(out, "> 16 (0 px) PSNR n/a SSIM n/a\n");
	reports_of(d, &txt, &json);
	CHECK_CONTAINS(txt, "\nssim = n/a\nhi_aniso_pixels = 0\nhi_aniso_mse = n/a\nhi_aniso_psnr_db = n/a\nhi_aniso_ssim = n/a\n");
	CHECK_CONTAINS(json, "\"ssim\": null,");
	CHECK_CONTAINS(json, "\"hi_aniso_ssim\": null,\n");
	CHECK_CONTAINS(json, "\"e16_inf_pixels\": 0,\n");
	CHECK_CONTAINS(json, "\"e16_inf_ssim\": null\n");
	/* (a band whose pixels all match the reference has PSNR inf, as identical images do) */
	CHECK(!strstr(txt, "-2.0") && !strstr(json, "-2.0") && !strstr(txt, "\npsnr_db = inf"));
	free(txt);
	free(json);
	/* no textured pixel at all */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "16", "--height", "16",
			  "--set", "scene.far=0.001", "--out", d, NULL), 0);
	reports_of(d, &txt, &json);
	CHECK_CONTAINS(txt, "covered_pixels = 0\n");
	CHECK_CONTAINS(txt, "\nmse = n/a\npsnr_db = n/a\nssim = n/a\n");
	CHECK_CONTAINS(json, "\"mse\": null,");
	free(txt);
	free(json);
	/* a 2x1 imported trace */
	static const char csv[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n1,0,0.5,0.5,0.01,0,0,0.01\n";
	CHECK_EQ(import_csv(tmpdir, csv, sizeof(csv) - 1), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", d, NULL), 0);
	reports_of(d, &txt, &json);
	CHECK_CONTAINS(txt, "\nssim = n/a\n");
	free(txt);
	free(json);
	/* the compare table and compare.csv */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "compare", "--width", "8", "--height", "8",
			  "--filters", "bilinear,ewa", "--out", d, NULL), 0);
	CHECK_CONTAINS(out, "     n/a |");        /* SSIM: no window fits */
	CHECK_CONTAINS(out, "      n/a     n/a |");  /* > 16: no pixel; its SSIM */
	snprintf(p, sizeof(p), "%s/compare.csv", d);
	size_t len;
	txt = test_read_file(p, &len);
	CHECK_CONTAINS(txt, "\nbilinear,0.450000,51.598678,n/a,");
	CHECK(!strstr(txt, "-2.0"));
	free(txt);
}

TEST(summary_counts_textured_pixels_per_frame_and_in_total)
{
	const char *tmp = test_tmpdir("defects_frames");
	char d[1100];
	snprintf(d, sizeof(d), "%s/out", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "64", "--height", "48",
			  "--set", "scene.frames=4", "--set", "quality.reference=false", "--out", d, NULL), 0);
	unsigned long long total = 0, screen = 0;
	unsigned frames = 0;
	double per = 0;
	const char *l = strstr(out, "\n  ");
	CHECK(l && sscanf(l, "\n  %llu pixels textured over %u frames (%lf per frame of %llu)", &total, &frames,
			  &per, &screen) == 4);
	CHECK_EQ(frames, 4);
	CHECK_EQ(screen, 64 * 48);
	CHECK(total > screen);            /* four frames' worth */
	CHECK_NEAR(per * 4, (double)total, 0.2);
	CHECK(per <= (double)screen);
	CHECK(!strstr(out, " of 3072 pixels textured"));
	/* one frame keeps "N of M" */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "64", "--height", "48",
			  "--set", "quality.reference=false", "--out", d, NULL), 0);
	CHECK_CONTAINS(out, " of 3072 pixels textured;");
}

/* The value after "key = " in text (NAN if absent). */
static double value_after(const char *text, const char *key)
{
	const char *p = text ? strstr(text, key) : NULL;
	return p ? strtod(p + strlen(key), NULL) : NAN;
}

TEST(ewa_cost_has_one_definition)
{
	/* in process: workload.png's per-pixel values are the cost histogram's */
	struct sim_config cfg;
	sim_config_default(&cfg);
	cfg.scene.width = 48;
	cfg.scene.height = 32;
	cfg.quality.reference = false;
	char msg[600];
	CHECK(tmu_sampler_apply_spec(&cfg.sampler, "ewa", msg, sizeof(msg)) == 0);
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	struct sim_result *res = calloc(1, sizeof(*res));
	if (!CHECK(tex && res) || !CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) == 0)) {
		tmu_texture_destroy(tex);
		free(res);
		return;
	}
	uint64_t work = 0;
	for (size_t i = 0; i < (size_t)res->width * res->height; i++)
		work += res->work[i];
	const struct tmu_stats *t = &res->tmu;
	CHECK_EQ(t->bilinear_ops, 0);
	CHECK(t->point_ops > 0);
	CHECK_EQ(work, t->hist_cost.sum);
	CHECK_EQ(t->hist_cost.count, t->requests);
	CHECK(t->hist_cost.sum >= t->point_ops / 4 && t->hist_cost.sum <= t->point_ops / 4 + t->requests);
	double mean = (double)t->hist_cost.sum / (double)t->requests;
	sim_result_free(res);
	free(res);
	tmu_texture_destroy(tex);
	/* the summary, report.txt, the compare table and compare.csv say the same */
	const char *tmp = test_tmpdir("defects_ewa_cost");
	char d[1100], p[1200];
	snprintf(d, sizeof(d), "%s/out", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "48", "--height", "32",
			  "--filter", "ewa", "--set", "quality.reference=false", "--out", d, NULL), 0);
	CHECK_NEAR(value_after(out, "cost mean "), mean, 0.001);
	snprintf(p, sizeof(p), "%s/report.txt", d);
	size_t len;
	char *txt = test_read_file(p, &len);
	CHECK_NEAR(value_after(txt, "cost_per_pixel.mean = "), mean, 1e-5);
	free(txt);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "compare", "--width", "48", "--height", "32",
			  "--filters", "ewa", "--out", d, NULL), 0);
	char want[64];
	snprintf(want, sizeof(want), "| %8.2f ", mean);
	CHECK_CONTAINS(out, want);
	snprintf(p, sizeof(p), "%s/compare.csv", d);
	txt = test_read_file(p, &len);
	const char *row = txt ? strstr(txt, "\newa,") : NULL;
	double csv_cost = NAN;
	if (CHECK(row != NULL)) {
		for (int comma = 0; comma < 4 && row; comma++)
			row = strchr(row + 1, ',');
		csv_cost = row ? strtod(row + 1, NULL) : NAN;
	}
	CHECK_NEAR(csv_cost, mean, 1e-5);
	CHECK(csv_cost > 1.0);   /* was 0: EWA has no bilinear ops */
	free(txt);
}

TEST(timed_dram_export_has_every_request_and_its_cycle)
{
	const char *tmp = test_tmpdir("defects_timed_dram");
	char d[1100], f[1100], rep[1200];
	snprintf(d, sizeof(d), "%s/out", tmp);
	snprintf(f, sizeof(f), "%s/dram.trace", tmp);
	snprintf(rep, sizeof(rep), "%s/report.txt", d);
	static const char *const presets[] = { "dram.preset=gddr6", "dram.preset=fixed" };
	for (int p = 0; p < 2; p++) {
		if (!CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--mode", "timed",
				       "--width", "64", "--height", "48", "--set", "quality.reference=false",
				       "--set", presets[p], "--export-dram", f, "--out", d, NULL), 0))
			fprintf(stderr, "  %s", err);
		size_t len;
		char *txt = test_read_file(rep, &len);
		const char *dram = txt ? strstr(txt, "\n[result.dram]\n") : NULL;
		double bursts = dram ? value_after(dram, "\nbursts = ") : NAN;
		free(txt);
		char *tr = test_read_file(f, &len);
		if (!CHECK(tr != NULL))
			return;
		uint64_t n = 0, prev = 0, cycle;
		bool ordered = true, parsed = true;
		unsigned long long addr;
		for (char *line = tr; *line; ) {
			char *nl = strchr(line, '\n');
			unsigned long long c;
			parsed &= sscanf(line, "0x%llx READ %llu", &addr, &c) == 2;
			cycle = c;
			ordered &= cycle >= prev;
			prev = cycle;
			n++;
			line = nl ? nl + 1 : line + strlen(line);
		}
		free(tr);
		CHECK(n > 0);                     /* was an empty file */
		CHECK(parsed);
		CHECK(ordered);                   /* issue cycles never decrease */
		CHECK(prev > n || p == 1);        /* cycles, not the request index */
		CHECK_NEAR((double)n, bursts, 0); /* every request the report counts */
	}
	/* ramulator: the same requests, in the same order */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--mode", "timed", "--width",
			  "64", "--height", "48", "--set", "quality.reference=false", "--export-dram", f,
			  "--dram-format", "ramulator", "--out", d, NULL), 0);
	size_t len;
	char *tr = test_read_file(f, &len), *txt = test_read_file(rep, &len);
	uint64_t n = 0;
	for (char *c = tr; c && *c; c++)
		n += *c == '\n';
	const char *dram = txt ? strstr(txt, "\n[result.dram]\n") : NULL;
	CHECK_NEAR((double)n, dram ? value_after(dram, "\nbursts = ") : NAN, 0);
	CHECK(n > 0);
	free(tr);
	free(txt);
}

/* test_split.c — frame ranges with warm-up (--frame-range, --warmup), a
 * replay split into jobs (--split K --emit-jobs) and their merge: with a
 * warm-up covering every earlier frame the merged counters are the whole
 * run's, exactly; the parts are the same for every thread count; bad
 * flags, parts and splits are one-line errors. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "test.h"

static char out[1 << 16], err[1 << 14];

/* report.txt from its [result.*] sections on, without [result.frame_range]
 * (the merge's own); NULL if missing. Caller frees. */
static char *results_of(const char *dir)
{
	char path[1200];
	snprintf(path, sizeof(path), "%s/report.txt", dir);
	size_t len;
	char *t = test_read_file(path, &len);
	if (!t)
		return NULL;
	char *r = strstr(t, "\n[result.");
	char *keep = malloc(len + 1);
	size_t n = 0;
	bool skip = false;
	for (char *line = r ? r + 1 : t + len; keep && *line;) {
		char *nl = strchr(line, '\n');
		size_t l = nl ? (size_t)(nl - line) + 1 : strlen(line);
		if (line[0] == '[')
			skip = strncmp(line, "[result.frame_range]", 20) == 0;
		if (!skip) {
			memcpy(keep + n, line, l);
			n += l;
		}
		line += l;
	}
	if (keep)
		keep[n] = '\0';
	free(t);
	return keep;
}

/* Runs every line of an emitted jobs file in-process (its arguments are
 * sh-quoted without spaces inside; the first, the binary, is left out);
 * returns the number of jobs that succeeded, -1 if unreadable. */
static int run_jobs(const char *file, const char *extra)
{
	size_t len;
	char *t = test_read_file(file, &len);
	if (!t)
		return -1;
	int ok = 0;
	for (char *line = strtok(t, "\n"); line; line = strtok(NULL, "\n")) {
		const char *args[40];
		int n = 0;
		char *save = NULL;
		for (char *a = strtok_r(line, " ", &save); a && n < 38; a = strtok_r(NULL, " ", &save)) {
			size_t l = strlen(a);
			if (l >= 2 && a[0] == '\'' && a[l - 1] == '\'') {
				a[l - 1] = '\0';
				a++;
			}
			args[n++] = a;
		}
		if (extra)
			args[n++] = extra;
		/* args[0] is the binary */
		if (n > 1 && test_cli_args(out, sizeof(out), err, sizeof(err), n - 1, args + 1) == 0)
			ok++;
		else
			fprintf(stderr, "job failed: %s\n", err);
	}
	free(t);
	return ok;
}

static void split_equals_whole(const char *tmp, const char *trace, const char *mode, int parts)
{
	char whole[1100], dir[1100], jobs[1100], merged[1200];
	snprintf(whole, sizeof(whole), "%s/whole-%s", tmp, mode);
	snprintf(dir, sizeof(dir), "%s/split-%s", tmp, mode);
	snprintf(jobs, sizeof(jobs), "%s/jobs-%s.sh", tmp, mode);
	snprintf(merged, sizeof(merged), "%s/merged", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--quiet", "--mode", mode,
			  "--set", "quality.reference=false", "--set", "out.images=false", "--out", whole,
			  NULL), 0);
	char k[8];
	snprintf(k, sizeof(k), "%d", parts);
	/* a warm-up of every frame: each job's caches start as the whole run's */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--mode", mode, "--split", k,
			  "--warmup", "6", "--emit-jobs", jobs, "--out", dir, NULL), 0);
	CHECK_CONTAINS(out, "jobs to");
	CHECK_EQ(run_jobs(jobs, NULL), parts);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 0);
	CHECK_CONTAINS(out, "merged");
	char *a = results_of(whole), *b = results_of(merged);
	CHECK(a && b);
	if (a && b && strcmp(mode, "functional") == 0) {
		/* every counter, every histogram, every frame's row */
		CHECK(strcmp(a, b) == 0);
		if (strcmp(a, b) != 0)
			fprintf(stderr, "--- whole\n%s\n--- merged\n%s\n", a, b);
	}
	if (a && b && strcmp(mode, "timed") == 0) {
		/* the caches' counters are the whole run's; the cycles are not (each
		 * part drains, and its DRAM controller's rows start closed) */
		const char *keys[] = { "\naccesses = ", "\nmisses = ", "\nbytes_in = ", "\nrequests = " };
		for (size_t i = 0; i < sizeof(keys) / sizeof(keys[0]); i++) {
			const char *x = strstr(a, keys[i]), *y = strstr(b, keys[i]);
			CHECK(x && y && strtoull(x + strlen(keys[i]), NULL, 10) ==
					strtoull(y + strlen(keys[i]), NULL, 10));
		}
		CHECK_CONTAINS(b, "\ncycles = ");
	}
	char path[1300];
	snprintf(path, sizeof(path), "%s/report.txt", merged);
	char *t = test_read_file(path, &(size_t){ 0 });
	CHECK(t && strstr(t, "[result.frame_range]") && strstr(t, "parts = "));
	free(t);
	free(a);
	free(b);
}

TEST(split_replay_with_full_warmup_merges_to_the_whole_run)
{
	const char *tmp = test_tmpdir("split_whole");
	char trace[1100];
	snprintf(trace, sizeof(trace), "%s/t.tmt", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--frames", "5", "--width", "96",
			  "--height", "64", "-o", trace, NULL), 0);
	split_equals_whole(tmp, trace, "functional", 3);
	split_equals_whole(tmp, trace, "timed", 2);
}

TEST(frame_range_parts_are_the_same_for_every_thread_count)
{
	const char *tmp = test_tmpdir("split_threads");
	char trace[1100], o[3][1100];
	snprintf(trace, sizeof(trace), "%s/t.tmt", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--frames", "4", "--width", "128",
			  "--height", "96", "-o", trace, NULL), 0);
	static const char *const j[3] = { "1", "2", "8" };
	for (int i = 0; i < 3; i++) {
		snprintf(o[i], sizeof(o[i]), "%s/j%s", tmp, j[i]);
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--quiet", "-j", j[i],
				  "--frame-range", "2:4", "--warmup", "1", "--set", "quality.reference=false",
				  "--out", o[i], NULL), 0);
	}
	for (int i = 1; i < 3; i++) {
		CHECK(test_same_output(o[0], o[i], "report.txt"));
		CHECK(test_same_output(o[0], o[i], "image.png"));
		CHECK(test_same_output(o[0], o[i], "part.bin"));
	}
	/* the range is in the report: frames 2..3 counted, frame 1 warm-up,
	 * frame 0 skipped */
	char path[1200];
	snprintf(path, sizeof(path), "%s/report.txt", o[0]);
	char *t = test_read_file(path, &(size_t){ 0 });
	CHECK(t && strstr(t, "[result.frame_range]\nfirst = 2\nend = 4\nwarmup_first = 1\n"));
	CHECK(t && !strstr(t, "skipped_records = 0\n"));
	free(t);
}

TEST(frame_range_counts_only_its_frames)
{
	/* a range without warm-up counts the ops of its frames: the whole
	 * run's per-frame rows for those frames */
	const char *tmp = test_tmpdir("split_only");
	char whole[1100], part[1100];
	snprintf(whole, sizeof(whole), "%s/whole", tmp);
	snprintf(part, sizeof(part), "%s/part", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "4", "--width", "96",
			  "--height", "64", "--set", "quality.reference=false", "--set", "out.images=false",
			  "--out", whole, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "4", "--width", "96",
			  "--height", "64", "--set", "quality.reference=false", "--set", "out.images=false",
			  "--frame-range", "1:3", "--out", part, NULL), 0);
	char path[1200];
	snprintf(path, sizeof(path), "%s/report.json", whole);
	char *w = test_read_file(path, &(size_t){ 0 });
	snprintf(path, sizeof(path), "%s/report.json", part);
	char *p = test_read_file(path, &(size_t){ 0 });
	CHECK(w && p);
	if (w && p) {
		/* the part's frames array: frames 1 and 2 only, with the ops the
		 * whole run gave them */
		const char *f1 = strstr(w, "\"frame\": 1,"), *g1 = strstr(p, "\"frame\": 1,");
		CHECK(f1 && g1 && !strstr(p, "\"frame\": 0,") && !strstr(p, "\"frame\": 3,"));
		const char *fo = f1 ? strstr(f1, "\"ops\": ") : NULL, *go = g1 ? strstr(g1, "\"ops\": ") : NULL;
		CHECK(fo && go && strtoull(fo + 7, NULL, 10) == strtoull(go + 7, NULL, 10));
	}
	free(w);
	free(p);
}

TEST(split_and_merge_bad_inputs_are_one_line_errors)
{
	const char *tmp = test_tmpdir("split_bad");
	char trace[1100], dir[1100], jobs[1100], path[1300];
	snprintf(trace, sizeof(trace), "%s/t.tmt", tmp);
	snprintf(dir, sizeof(dir), "%s/split", tmp);
	snprintf(jobs, sizeof(jobs), "%s/jobs.sh", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--frames", "3", "--width", "64",
			  "--height", "48", "-o", trace, NULL), 0);
	static const char *const bad[][4] = {
		{ "--frame-range", "3:2", "--frame-range 3:2", NULL },
		{ "--frame-range", "x", "--frame-range x", NULL },
		{ "--frame-range", "1", "expected FIRST:END", NULL },
		{ "--frame-range", "0:100001", "FIRST < END <= 100000", NULL },
		{ "--warmup", "-1", "--warmup -1", NULL },
		{ "--split", "0", "--split 0", NULL },
		{ "--split", "2", "needs --emit-jobs", NULL },
		{ "--emit-jobs", "j.sh", "needs --split", NULL },
	};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--quiet", bad[i][0],
				  bad[i][1], "--out", dir, NULL), 2);
		CHECK_CONTAINS(err, bad[i][2]);
		CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	}
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--split", "4", "--emit-jobs",
			  jobs, "--out", dir, NULL), 2);
	CHECK_CONTAINS(err, "the trace has 3 frames");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--split", "2", "--frame-range",
			  "0:1", "--emit-jobs", jobs, "--out", dir, NULL), 2);
	CHECK_CONTAINS(err, "not --frame-range");
	/* a merge before the jobs ran names the missing part */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--split", "2", "--emit-jobs",
			  jobs, "--out", dir, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
	CHECK_CONTAINS(err, "parts/0000/part.bin: cannot read");
	CHECK_EQ(run_jobs(jobs, NULL), 2);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 0);
	/* a damaged part, a part of other frames, a part of another
	 * configuration: refused, naming the file */
	snprintf(path, sizeof(path), "%s/parts/0001/part.bin", dir);
	size_t len;
	char *pb = test_read_file(path, &len);
	CHECK(pb && len > 100);
	if (pb) {
		pb[len / 2] ^= 1;
		CHECK(test_write_file(path, pb, len));
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
		CHECK_CONTAINS(err, "0001/part.bin: damaged");
		CHECK(test_write_file(path, pb, len / 2));
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
		CHECK_CONTAINS(err, "0001/part.bin: truncated");
		CHECK(test_write_file(path, "not a part", 10));
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
		CHECK_CONTAINS(err, "not a tmusim part");
		free(pb);
	}
	char pd[1200];
	snprintf(pd, sizeof(pd), "%s/parts/0001", dir);
	snprintf(path, sizeof(path), "%s/split.ini", dir);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--quiet", "--config", path,
			  "--frame-range", "0:3", "--warmup", "1", "--out", pd, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
	CHECK_CONTAINS(err, "but job 1 of the split is frames 1..2");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", trace, "--quiet", "--config", path,
			  "--set", "l1.size_kb=4", "--frame-range", "1:3", "--warmup", "1", "--out", pd, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
	CHECK_CONTAINS(err, "its configuration is not the split's");
	/* a split.txt that is not one */
	snprintf(path, sizeof(path), "%s/split.txt", dir);
	CHECK(test_write_file(path, "source x\nframes 3\nbogus\n", 25));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 2);
	CHECK_CONTAINS(err, "split.txt:3: not a line of a split");
	/* a trace out of frame order with a range: the record named */
	char txt[1100], tt[1100];
	snprintf(txt, sizeof(txt), "%s/order.csv", tmp);
	snprintf(tt, sizeof(tt), "%s/order.tmt", tmp);
	static const char rows[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy,texture,frame\n"
				   "0,0,0.5,0.5,0.01,0,0,0.01,0,1\n1,0,0.5,0.5,0.01,0,0,0.01,0,0\n";
	CHECK(test_write_file(txt, rows, sizeof(rows) - 1));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--csv", txt, "--screen", "4x4",
			  "-o", tt, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tt, "--quiet", "--frame-range", "0:2",
			  "--set", "quality.reference=false", "--out", pd, NULL), 1);
	CHECK_CONTAINS(err, "record 1");
	CHECK_CONTAINS(err, "frame 0 after frame 1: a frame range needs the records in frame order");
}

/* The "frame" column's records of a CSV trace (one pixel each, frames
 * given) imported as a 4x4 trace of frames..; returns the trace's path. */
static void gapped_trace(const char *tmp, char *tt, size_t n)
{
	char csv[1100];
	snprintf(csv, sizeof(csv), "%s/gap.csv", tmp);
	snprintf(tt, n, "%s/gap.tmt", tmp);
	/* frames 0, 1 and 5: none in 2..4 */
	static const char rows[] = "x,y,s,t,dsdx,dtdx,dsdy,dtdy,texture,frame\n"
				   "0,0,0.5,0.5,0.01,0,0,0.01,0,0\n1,0,0.5,0.5,0.01,0,0,0.01,0,1\n"
				   "2,0,0.5,0.5,0.01,0,0,0.01,0,5\n3,0,0.5,0.5,0.01,0,0,0.01,0,5\n";
	CHECK(test_write_file(csv, rows, sizeof(rows) - 1));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "import", "--csv", csv, "--screen", "4x4",
			  "-o", tt, NULL), 0);
}

TEST(frame_range_ends_at_its_end_after_a_warmup_in_a_gapped_trace)
{
	/* the record that ends the warm-up (frame 5) is past the range 2..3:
	 * it was counted (and counted again by the next job of a split) */
	const char *tmp = test_tmpdir("split_gap");
	char tt[1100], o[1100], path[1300], jobs[1100], dir[1100], whole[1100];
	gapped_trace(tmp, tt, sizeof(tt));
	snprintf(o, sizeof(o), "%s/r", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tt, "--quiet", "--frame-range", "2:4",
			  "--warmup", "2", "--set", "quality.reference=false", "--out", o, NULL), 0);
	snprintf(path, sizeof(path), "%s/report.txt", o);
	char *t = test_read_file(path, &(size_t){ 0 });
	CHECK(t && strstr(t, "\ncovered_pixels = 0\n") && strstr(t, "\nwarmup_requests = 2\n"));
	free(t);
	/* split into 0..1, 2..3, 4..5 with a full warm-up: the whole replay's */
	snprintf(whole, sizeof(whole), "%s/whole", tmp);
	snprintf(dir, sizeof(dir), "%s/split", tmp);
	snprintf(jobs, sizeof(jobs), "%s/jobs.sh", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tt, "--quiet", "--set",
			  "quality.reference=false", "--set", "out.images=false", "--out", whole, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tt, "--split", "3", "--warmup", "6",
			  "--emit-jobs", jobs, "--out", dir, NULL), 0);
	CHECK_EQ(run_jobs(jobs, NULL), 3);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, NULL), 0);
	snprintf(path, sizeof(path), "%s/merged", dir);
	char *a = results_of(whole), *b = results_of(path);
	CHECK(a && b && strcmp(a, b) == 0);
	free(a);
	free(b);
}

TEST(frame_range_reference_cache_keys_the_range)
{
	/* a ranged run's reference is of its frames: a cached one of other
	 * frames is not it */
	const char *tmp = test_tmpdir("split_refcache");
	char cache[1100], o[3][1100], pa[1300], pb[1300];
	snprintf(cache, sizeof(cache), "%s/cache", tmp);
	static const char *const range[3] = { "1:2", "3:4", "3:4" };
	for (int i = 0; i < 3; i++) {
		snprintf(o[i], sizeof(o[i]), "%s/o%d", tmp, i);
		if (i < 2)
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "5",
					  "--width", "64", "--height", "48", "--set", "scene.move=0.37",
					  "--frame-range", range[i], "--ref-cache", cache, "--out", o[i], NULL), 0);
		else
			CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "5",
					  "--width", "64", "--height", "48", "--set", "scene.move=0.37",
					  "--frame-range", range[i], "--out", o[i], NULL), 0);
	}
	snprintf(pa, sizeof(pa), "%s/reference.png", o[0]);
	snprintf(pb, sizeof(pb), "%s/reference.png", o[1]);
	CHECK(!test_same_file(pa, pb));
	CHECK(test_same_output(o[1], o[2], "reference.png"));
	CHECK(test_same_output(o[1], o[2], "report.txt"));
}

TEST(merge_refuses_another_source_and_an_output_folder_in_the_split)
{
	const char *tmp = test_tmpdir("split_guard");
	char ta[1100], tb[1100], da[1100], db[1100], ja[1100], jb[1100], path[1300], pbin[1300];
	snprintf(ta, sizeof(ta), "%s/a.tmt", tmp);
	snprintf(tb, sizeof(tb), "%s/b.tmt", tmp);
	snprintf(da, sizeof(da), "%s/sa", tmp);
	snprintf(db, sizeof(db), "%s/sb", tmp);
	snprintf(ja, sizeof(ja), "%s/ja.sh", tmp);
	snprintf(jb, sizeof(jb), "%s/jb.sh", tmp);
	/* two traces of one configuration (the scene is not in a replay's) */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--frames", "2", "--width", "48",
			  "--height", "32", "-o", ta, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--frames", "2", "--width", "48",
			  "--height", "32", "--scene", "plane45", "-o", tb, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", ta, "--split", "2", "--emit-jobs", ja,
			  "--out", da, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tb, "--split", "2", "--emit-jobs", jb,
			  "--out", db, NULL), 0);
	CHECK_EQ(run_jobs(ja, NULL), 2);
	CHECK_EQ(run_jobs(jb, NULL), 2);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, NULL), 0);
	/* a part of the other trace's split */
	snprintf(path, sizeof(path), "%s/parts/0001/part.bin", db);
	snprintf(pbin, sizeof(pbin), "%s/parts/0001/part.bin", da);
	size_t len, lb;
	char *mine = test_read_file(pbin, &len), *theirs = test_read_file(path, &lb);
	CHECK(mine && theirs && test_write_file(pbin, theirs, lb));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, NULL), 2);
	CHECK_CONTAINS(err, "0001/part.bin: run on another source");
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	CHECK(mine && test_write_file(pbin, mine, len));
	free(mine);
	free(theirs);
	/* -o the split's folder or a part's: refused, the parts kept */
	static const char *const inside[] = { "", "/", "/parts", "/parts/0000", "/../sa" };
	for (size_t i = 0; i < sizeof(inside) / sizeof(inside[0]); i++) {
		snprintf(path, sizeof(path), "%s%s", da, inside[i]);
		CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, "-o", path, NULL), 2);
		CHECK_CONTAINS(err, "the split's own folder or its parts");
	}
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, NULL), 0);
	snprintf(path, sizeof(path), "%s/elsewhere", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, "-o", path, NULL), 0);
	/* a jobs file that cannot be written leaves the earlier split as it was */
	snprintf(path, sizeof(path), "%s/no/such/folder/jobs.sh", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", ta, "--split", "1", "--emit-jobs", path,
			  "--out", da, NULL), 2);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", ta, "--split", "1", "--emit-jobs", "",
			  "--out", da, NULL), 2);
	CHECK_CONTAINS(err, "--emit-jobs: expected a file name");
	/* a FIFO for a part: an error, not a merge blocked in open() */
	CHECK(remove(pbin) == 0);
	CHECK(mkfifo(pbin, 0666) == 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", da, NULL), 2);
	CHECK_CONTAINS(err, "0001/part.bin: not a regular file");
	/* a range past the source's frames counts nothing: an error */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", ta, "--quiet", "--frame-range", "2:4",
			  "--out", db, NULL), 2);
	CHECK_CONTAINS(err, "--frame-range 2:4 counts no frame: the trace has 2 frames (0..1)");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "2", "--frame-range",
			  "5:", "--out", db, NULL), 2);
	CHECK_CONTAINS(err, "--frame-range 5: counts no frame: the scene has 2 frames");
}

/* A split's jobs run from anywhere (texture files named by absolute path
 * in split.ini), `--emit-jobs -` keeps stdout to the jobs, and an open
 * range of every frame is still a range (part.bin, [result.frame_range]). */
TEST(split_jobs_name_textures_absolutely_and_stdout_is_the_jobs)
{
	const char *tmp = test_tmpdir("split_paths");
	char dir[1100], path[1200];
	snprintf(dir, sizeof(dir), "%s/split", tmp);
	/* the binary itself: its stdout is the pipe's */
	char cmd[2600];
	snprintf(cmd, sizeof(cmd), "'%s' run --frames 2 --width 48 --height 32 --texture textures/brick.pgm "
		 "--split 2 --emit-jobs - --out '%s' 2>'%s/stderr.txt'", test_binary(), dir, tmp);
	FILE *pf = popen(cmd, "r");
	CHECK(pf != NULL);
	size_t got = pf ? fread(out, 1, sizeof(out) - 1, pf) : 0;
	out[got] = '\0';
	CHECK(pf && pclose(pf) == 0);
	/* stdout: the two job lines and nothing else; the summary on stderr */
	int lines = 0;
	for (const char *p = out; (p = strchr(p, '\n')); p++)
		lines++;
	CHECK_EQ(lines, 2);
	CHECK(strstr(out, "--frame-range 0:1") && strstr(out, "--frame-range 1:2"));
	snprintf(path, sizeof(path), "%s/stderr.txt", tmp);
	char *e = test_read_file(path, &(size_t){ 0 });
	CHECK(e && strstr(e, "wrote 2 jobs to -"));
	free(e);
	snprintf(path, sizeof(path), "%s/split.ini", dir);
	char *ini = test_read_file(path, &(size_t){ 0 });
	CHECK(ini && strstr(ini, "source = /") && strstr(ini, "/textures/brick.pgm"));
	free(ini);
	/* a sweep's jobs the same */
	char sw[1100];
	snprintf(sw, sizeof(sw), "%s/sweep", tmp);
	snprintf(path, sizeof(path), "%s/sweep-jobs.txt", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--width", "48", "--height", "32",
			  "--texture", "textures/brick.pgm", "--set", "l1.size_kb=1,4", "--emit-jobs", path,
			  "--out", sw, NULL), 0);
	snprintf(path, sizeof(path), "%s/base.ini", sw);
	ini = test_read_file(path, &(size_t){ 0 });
	CHECK(ini && strstr(ini, "source = /") && strstr(ini, "/textures/brick.pgm"));
	free(ini);
	/* every frame, as a range */
	char o[1100];
	snprintf(o, sizeof(o), "%s/all", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--frames", "2", "--width", "48",
			  "--height", "32", "--frame-range", "0:", "--warmup", "0", "--set",
			  "quality.reference=false", "--out", o, NULL), 0);
	snprintf(path, sizeof(path), "%s/part.bin", o);
	CHECK(test_file_exists(path));
	snprintf(path, sizeof(path), "%s/report.txt", o);
	char *t = test_read_file(path, &(size_t){ 0 });
	CHECK(t && strstr(t, "[result.frame_range]\nfirst = 0\nwarmup_first = 0\n"));
	free(t);
}

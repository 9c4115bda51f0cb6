/* test_output.c — outputs never clobber what is not ours (symlinks, FIFOs,
 * devices), and an output folder holds one run's set, whole (stale files of
 * earlier runs removed, failed runs leave the previous set, cut-short
 * commits finished, sweeps resumed). */
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_output.h"
#include "test.h"

static char out[8192], err[8192];

/* The visible entries of a folder, sorted and joined by spaces. */
static void listing(const char *dir, char *buf, size_t n)
{
	struct dirent **e;
	int k = scandir(dir, &e, NULL, alphasort);
	size_t used = 0;
	buf[0] = '\0';
	for (int i = 0; i < k; i++) {
		if (e[i]->d_name[0] != '.' && used < n)
			used += (size_t)snprintf(buf + used, n - used, "%s%s", used ? " " : "", e[i]->d_name);
		free(e[i]);
	}
	if (k >= 0)
		free(e);
}

static int trace_gen(const char *path)
{
	return test_cli(out, sizeof(out), err, sizeof(err), "trace", "gen", "--quiet",
			"--width", "8", "--height", "6", "-o", path, (char *)NULL);
}

TEST(output_symlink_stays_a_link_and_its_target_is_written)
{
	const char *tmp = test_tmpdir("out_symlink");
	char target[1100], link[1100], ref[1100], dangling[1100], made[1100];
	snprintf(target, sizeof(target), "%s/target.trace", tmp);
	snprintf(link, sizeof(link), "%s/link.trace", tmp);
	snprintf(ref, sizeof(ref), "%s/ref.trace", tmp);
	CHECK_EQ(trace_gen(ref), 0);
	CHECK(test_write_file(target, "old\n", 4));
	CHECK(symlink("target.trace", link) == 0);   /* relative to the link's folder */
	CHECK_EQ(trace_gen(link), 0);
	struct stat st;
	CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
	CHECK(test_same_file(target, ref));
	/* a dangling link: the file it names is created */
	snprintf(dangling, sizeof(dangling), "%s/dangling.trace", tmp);
	snprintf(made, sizeof(made), "%s/made.trace", tmp);
	CHECK(symlink("made.trace", dangling) == 0);
	CHECK_EQ(trace_gen(dangling), 0);
	CHECK(lstat(dangling, &st) == 0 && S_ISLNK(st.st_mode));
	CHECK(test_same_file(made, ref));
	/* a folder is refused, by name */
	CHECK(trace_gen(tmp) != 0);
	CHECK_CONTAINS(err, "is a folder");
}

TEST(output_fifo_reader_gets_the_bytes)
{
	const char *tmp = test_tmpdir("out_fifo");
	char fifo[1100], got[1100], ref[1100];
	snprintf(fifo, sizeof(fifo), "%s/pipe.trace", tmp);
	snprintf(got, sizeof(got), "%s/got.trace", tmp);
	snprintf(ref, sizeof(ref), "%s/ref.trace", tmp);
	CHECK_EQ(trace_gen(ref), 0);
	if (!CHECK(mkfifo(fifo, 0600) == 0))
		return;
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		/* the reader: copies the FIFO into a file */
		int in = open(fifo, O_RDONLY), o = open(got, O_WRONLY | O_CREAT | O_TRUNC, 0600);
		char buf[4096];
		ssize_t r;
		while (in >= 0 && o >= 0 && (r = read(in, buf, sizeof(buf))) > 0)
			if (write(o, buf, (size_t)r) != r)
				_exit(1);
		_exit(in >= 0 && o >= 0 ? 0 : 1);
	}
	if (!CHECK(pid > 0))
		return;
	CHECK_EQ(trace_gen(fifo), 0);
	int status = 0;
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	struct stat st;
	CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
	CHECK(test_same_file(got, ref));
}

TEST(output_device_stays_a_device)
{
	if (geteuid() != 0) {
		fprintf(stderr, "  skipped: mknod needs root\n");
		return;
	}
	const char *tmp = test_tmpdir("out_device");
	char null_dev[1100], full_dev[1100], din[1100];
	snprintf(null_dev, sizeof(null_dev), "%s/null", tmp);
	snprintf(full_dev, sizeof(full_dev), "%s/full", tmp);
	if (!CHECK(mknod(null_dev, S_IFCHR | 0666, makedev(1, 3)) == 0) ||
	    !CHECK(mknod(full_dev, S_IFCHR | 0666, makedev(1, 7)) == 0))
		return;
	struct stat st;
	CHECK_EQ(trace_gen(null_dev), 0);
	CHECK(stat(null_dev, &st) == 0 && S_ISCHR(st.st_mode));
	/* a full device: the write fails, the run says so and the node stays */
	CHECK(trace_gen(full_dev) != 0);
	CHECK_CONTAINS(err, "No space left on device");
	CHECK(stat(full_dev, &st) == 0 && S_ISCHR(st.st_mode));
	snprintf(din, sizeof(din), "%s/o", tmp);
	CHECK(test_cli(out, sizeof(out), err, sizeof(err), "run", "--quiet", "--width", "8",
		       "--height", "6", "--export-din", full_dev, "--out", din, (char *)NULL) != 0);
	CHECK(stat(full_dev, &st) == 0 && S_ISCHR(st.st_mode));
	/* a binary trace cannot go to a stream: refused, by name */
	char tmt[1100];
	snprintf(tmt, sizeof(tmt), "%s/x.tmt", tmp);
	CHECK(symlink("null", tmt) == 0);
	CHECK(trace_gen(tmt) != 0);
	CHECK_CONTAINS(err, "needs a seekable file");
}

static int small_run(const char *dir, const char *a, const char *b, const char *c)
{
	const char *args[16] = { "run", "--quiet", "--width", "16", "--height", "12",
				 "--out", dir };
	int n = 8;
	if (a)
		args[n++] = a;
	if (b)
		args[n++] = b;
	if (c)
		args[n++] = c;
	return test_cli_args(out, sizeof(out), err, sizeof(err), n, args);
}

TEST(output_dash_is_stdout)
{
	const char *tmp = test_tmpdir("out_dash");
	char got[1100], ref[1100];
	snprintf(got, sizeof(got), "%s/stdout.trace", tmp);
	snprintf(ref, sizeof(ref), "%s/ref.trace", tmp);
	CHECK_EQ(trace_gen(ref), 0);
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		int fd = open(got, O_WRONLY | O_CREAT | O_TRUNC, 0600);
		if (fd < 0 || dup2(fd, 1) < 0)
			_exit(2);
		_exit(trace_gen("-") == 0 && fflush(stdout) == 0 ? 0 : 1);
	}
	int status = 0;
	if (!CHECK(pid > 0))
		return;
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
	CHECK(test_same_file(got, ref));
}

TEST(output_folder_drops_its_own_stale_files_only)
{
	const char *tmp = test_tmpdir("out_stale");
	char dir[1100], mine[1200], list[2000];
	snprintf(dir, sizeof(dir), "%s/o", tmp);
	CHECK_EQ(small_run(dir, "--mode=timed", "--html", NULL), 0);
	listing(dir, list, sizeof(list));
	CHECK_CONTAINS(list, "index.html");
	CHECK_CONTAINS(list, "latency.png");
	snprintf(mine, sizeof(mine), "%s/notes.txt", dir);
	CHECK(test_write_file(mine, "the user's\n", 11));
	CHECK_EQ(small_run(dir, "--set", "out.images=false", NULL), 0);
	listing(dir, list, sizeof(list));
	CHECK(!strcmp(list, "notes.txt report.json report.txt"));
	if (strcmp(list, "notes.txt report.json report.txt"))
		fprintf(stderr, "  left: %s\n", list);
	/* the summary lists exactly what was written */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--width", "16",
			  "--height", "12", "--set", "out.images=false", "--out", dir, (char *)NULL), 0);
	CHECK_CONTAINS(out, "wrote ");
	CHECK_CONTAINS(out, ": report.txt and report.json in ");
	CHECK(!strstr(out, ".png"));
}

/* The folder lists `before` and each of its seven files holds old[f]. */
static bool unchanged(const char *dir, const char *before, const char *const *files,
		      char *const *old, const size_t *old_len)
{
	char list[2000], a[1200];
	listing(dir, list, sizeof(list));
	bool same = !strcmp(list, before);
	for (size_t f = 0; f < 7; f++) {
		size_t len;
		snprintf(a, sizeof(a), "%s/%s", dir, files[f]);
		char *now = test_read_file(a, &len);
		same &= now && old[f] && len == old_len[f] && !memcmp(now, old[f], len);
		free(now);
	}
	return same;
}

TEST(output_folder_keeps_the_previous_set_when_a_write_fails)
{
	const char *tmp = test_tmpdir("out_fail");
	char dir[1100], a[1200], before[2000];
	snprintf(dir, sizeof(dir), "%s/o", tmp);
	CHECK_EQ(small_run(dir, "--filter", "bilinear", NULL), 0);
	listing(dir, before, sizeof(before));
	static const char *const files[] = { "image.png", "reference.png", "error.png",
					     "workload.png", "misses.png", "report.txt", "report.json" };
	char *old[7];
	size_t old_len[7];
	for (size_t f = 0; f < 7; f++) {
		snprintf(a, sizeof(a), "%s/%s", dir, files[f]);
		old[f] = test_read_file(a, &old_len[f]);
		CHECK(old[f] != NULL);
	}
	/* the third file of the new set fails as a full disk would */
	for (int k = 1; k <= 7; k++) {
		char n[8];
		snprintf(n, sizeof(n), "%d", k);
		setenv("TMUSIM_FAIL_OUTPUT", n, 1);
		CHECK(small_run(dir, "--filter", "aniso16", "--mode=timed") != 0);
		unsetenv("TMUSIM_FAIL_OUTPUT");
		CHECK_CONTAINS(err, "No space left on device");
		CHECK(unchanged(dir, before, files, old, old_len));
	}
	/* SIGINT in the write phase, before any of the seven files: the same */
	for (int k = 1; k <= 7; k += 3) {
		char n[16];
		snprintf(n, sizeof(n), "sigint:%d", k);
		setenv("TMUSIM_FAIL_OUTPUT", n, 1);
		CHECK_EQ(small_run(dir, "--filter", "aniso16", NULL), 130);
		unsetenv("TMUSIM_FAIL_OUTPUT");
		CHECK_CONTAINS(err, "interrupted");
		CHECK(unchanged(dir, before, files, old, old_len));
	}
	for (size_t f = 0; f < 7; f++)
		free(old[f]);
	/* and no stage is left behind */
	DIR *d = opendir(dir);
	struct dirent *e;
	int stages = 0;
	while (d && (e = readdir(d)))
		stages += strncmp(e->d_name, ".tmusim-stage", 13) == 0;
	if (d)
		closedir(d);
	CHECK_EQ(stages, 0);
}

TEST(output_folder_finishes_a_commit_cut_short)
{
	const char *tmp = test_tmpdir("out_recover");
	char dir[1100], stage[1200], p[1300], err_msg[300];
	snprintf(dir, sizeof(dir), "%s/o", tmp);
	CHECK_EQ(small_run(dir, NULL, NULL, NULL), 0);   /* a complete old set */
	/* a dead process's commit, cut short after moving report.txt: its
	 * manifest is in the stage, image.png is still there to move */
	snprintf(stage, sizeof(stage), "%s/.tmusim-stage-999999999", dir);
	CHECK(mkdir(stage, 0777) == 0);
	snprintf(p, sizeof(p), "%s/.tmusim-manifest", stage);
	CHECK(test_write_file(p, "tmusim output set 1\nimage.png\nreport.txt\n", 41));
	snprintf(p, sizeof(p), "%s/image.png", stage);
	CHECK(test_write_file(p, "new image", 9));
	snprintf(p, sizeof(p), "%s/report.txt", dir);
	CHECK(test_write_file(p, "new report", 10));
	/* a dead process's stage that never got a manifest */
	char junk[1200];
	snprintf(junk, sizeof(junk), "%s/.tmusim-stage-999999998", dir);
	CHECK(mkdir(junk, 0777) == 0);
	struct cli_outset set;
	CHECK(cli_outset_begin(&set, dir, NULL, err_msg, sizeof(err_msg)) == 0);
	cli_outset_abort(&set);
	char list[2000];
	listing(dir, list, sizeof(list));
	CHECK(!strcmp(list, "image.png report.txt"));
	size_t len;
	char *img = test_read_file(strcat(strcpy(p, dir), "/image.png"), &len);
	CHECK(img && len == 9 && !memcmp(img, "new image", 9));
	free(img);
	CHECK(!test_file_exists(stage));
	CHECK(!test_file_exists(junk));
}

static int sweep(const char *dir, const char *values, const char *fail)
{
	if (fail)
		setenv("TMUSIM_FAIL_OUTPUT", fail, 1);
	const char *args[] = { "sweep", "--quiet", "--width", "16", "--height", "12",
			       "--set", values, "--set", "layout.kind=linear,blocked", "-j", "1",
			       "--out", dir };
	int rc = test_cli_args(out, sizeof(out), err, sizeof(err), 14, args);
	unsetenv("TMUSIM_FAIL_OUTPUT");
	return rc;
}

TEST(sweep_resumes_and_keeps_the_previous_sweep_until_done)
{
	const char *tmp = test_tmpdir("sweep_resume");
	char whole[1100], dir[1100], a[1200], b[1200];
	snprintf(whole, sizeof(whole), "%s/whole", tmp);
	snprintf(dir, sizeof(dir), "%s/cut", tmp);
	CHECK_EQ(sweep(whole, "l1.size_kb=1,4,16", NULL), 0);
	/* the folder first holds another, complete sweep */
	CHECK_EQ(sweep(dir, "l1.size_kb=2,8", NULL), 0);
	snprintf(a, sizeof(a), "%s/sweep.csv", dir);
	size_t len;
	char *old_csv = test_read_file(a, &len);
	/* the new sweep fails at its fourth file (sweep.ini, then points 0, 1
	 * and 2's reports): two points are done */
	CHECK(sweep(dir, "l1.size_kb=1,4,16", "4") != 0);
	CHECK_CONTAINS(err, "No space left on device");
	char *now = test_read_file(a, &len);
	CHECK(old_csv && now && !strcmp(old_csv, now));   /* the old sweep, whole */
	free(now);
	snprintf(b, sizeof(b), "%s/merged.csv", tmp);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "merge", dir, "-o", b,
			  (char *)NULL), 0);
	/* run again: only the missing points, the same CSV as one whole run */
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--width", "16",
			  "--height", "12", "--set", "l1.size_kb=1,4,16", "--set",
			  "layout.kind=linear,blocked", "-j", "1", "--out", dir, (char *)NULL), 0);
	CHECK_CONTAINS(err, "2 of 6 points already done");
	CHECK_CONTAINS(out, "(2 resumed)");
	CHECK_CONTAINS(err, "sweep: 3/6 points done");
	CHECK(!strstr(err, "sweep: 2/6 points done"));
	snprintf(b, sizeof(b), "%s/sweep.csv", whole);
	CHECK(test_same_file(a, b));
	snprintf(a, sizeof(a), "%s/points/0005/report.txt", dir);
	CHECK(test_file_exists(a));
	snprintf(a, sizeof(a), "%s/.tmusim-stage-named-sweep", dir);
	CHECK(!test_file_exists(a));
	free(old_csv);
}

TEST(output_replaced_file_keeps_its_mode_and_fifo_binary_is_refused_at_once)
{
	const char *tmp = test_tmpdir("out_mode");
	char f[1100], fifo[1100];
	snprintf(f, sizeof(f), "%s/t.trace", tmp);
	CHECK(test_write_file(f, "old\n", 4));
	CHECK(chmod(f, 0600) == 0);
	CHECK_EQ(trace_gen(f), 0);
	struct stat st;
	CHECK(stat(f, &st) == 0 && (st.st_mode & 07777) == 0600);
	/* no reader: refused before the FIFO is opened (opening would block) */
	snprintf(fifo, sizeof(fifo), "%s/p.tmt", tmp);
	CHECK(mkfifo(fifo, 0600) == 0);
	CHECK(trace_gen(fifo) != 0);
	CHECK_CONTAINS(err, "needs a seekable file");
}

TEST(output_folder_refuses_what_is_in_the_way_and_is_not_stuck)
{
	const char *tmp = test_tmpdir("out_inway");
	char dir[1100], p[1200], q[1300], before[2000], list[2000];
	snprintf(dir, sizeof(dir), "%s/o", tmp);
	CHECK_EQ(small_run(dir, NULL, NULL, NULL), 0);
	/* the user puts a folder where report.json is */
	snprintf(p, sizeof(p), "%s/report.json", dir);
	CHECK(remove(p) == 0 && mkdir(p, 0777) == 0);
	snprintf(q, sizeof(q), "%s/mine", p);
	CHECK(test_write_file(q, "x", 1));
	listing(dir, before, sizeof(before));
	snprintf(q, sizeof(q), "%s/image.png", dir);
	size_t len0, len1;
	char *img0 = test_read_file(q, &len0);
	CHECK(small_run(dir, "--filter", "aniso4", NULL) != 0);
	CHECK_CONTAINS(err, "report.json: a folder that tmusim did not write is in the way");
	listing(dir, list, sizeof(list));
	CHECK(!strcmp(list, before));
	char *img1 = test_read_file(q, &len1);
	CHECK(img0 && img1 && len0 == len1 && !memcmp(img0, img1, len0));   /* the old set */
	free(img0);
	free(img1);
	snprintf(q, sizeof(q), "%s/mine", p);
	CHECK(test_file_exists(q));   /* the user's file */
	/* moved out of the way, the next run works */
	CHECK(remove(q) == 0 && remove(p) == 0);
	CHECK_EQ(small_run(dir, NULL, NULL, NULL), 0);
	/* a hand-made manifest line too long to be a name is no name at all */
	snprintf(p, sizeof(p), "%s/user.txt", dir);
	CHECK(test_write_file(p, "u", 1));
	char man[600];
	int w = snprintf(man, sizeof(man), "tmusim output set 1\n");
	for (int i = 0; i < 255; i++)
		man[w++] = 'A';
	w += snprintf(man + w, sizeof(man) - (size_t)w, "user.txt\n");
	snprintf(q, sizeof(q), "%s/.tmusim-manifest", dir);
	CHECK(test_write_file(q, man, (size_t)w));
	CHECK_EQ(small_run(dir, NULL, NULL, NULL), 0);
	CHECK(test_file_exists(p));
}

TEST(output_folder_one_writer_of_a_named_stage)
{
	const char *tmp = test_tmpdir("out_lock");
	char dir[1100], stage[1200], msg[300];
	snprintf(dir, sizeof(dir), "%s/cut", tmp);
	/* another sweep holds the folder's sweep stage */
	struct cli_outset held;
	if (!CHECK(cli_outset_begin(&held, dir, "sweep", msg, sizeof(msg)) == 0))
		return;
	CHECK(sweep(dir, "l1.size_kb=1,4", NULL) != 0);
	CHECK_CONTAINS(err, "another tmusim sweep is writing this folder");
	/* a private stage held by a live run is left alone; one whose owner is
	 * gone (no lock held: a dead process, whatever its number) goes */
	struct cli_outset live;
	CHECK(cli_outset_begin(&live, dir, NULL, msg, sizeof(msg)) == 0);
	snprintf(stage, sizeof(stage), "%s/.tmusim-stage-1", dir);
	CHECK(mkdir(stage, 0777) == 0);
	CHECK_EQ(small_run(dir, NULL, NULL, NULL), 0);
	CHECK(test_file_exists(live.stage));
	CHECK(!test_file_exists(stage));
	cli_outset_abort(&live);
	CHECK(!test_file_exists(live.stage));
	cli_outset_abort(&held);
	CHECK(test_file_exists(held.stage));   /* a named stage stays for resuming */
	CHECK_EQ(sweep(dir, "l1.size_kb=1,4", NULL), 0);
	CHECK(!test_file_exists(held.stage));
}

TEST(sweep_emit_jobs_replaces_the_previous_sweep_whole)
{
	const char *tmp = test_tmpdir("sweep_jobs");
	char dir[1100], jobs[1100], p[1200], list[2000];
	snprintf(dir, sizeof(dir), "%s/s", tmp);
	snprintf(jobs, sizeof(jobs), "%s/jobs.sh", tmp);
	CHECK_EQ(sweep(dir, "l1.size_kb=1,4,16", NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "sweep", "--width", "16", "--height",
			  "12", "--set", "l1.size_kb=2,8", "--out", dir, "--emit-jobs", jobs, (char *)NULL), 0);
	listing(dir, list, sizeof(list));
	CHECK(!strcmp(list, "base.ini points sweep.ini"));
	snprintf(p, sizeof(p), "%s/points", dir);
	listing(p, list, sizeof(list));
	CHECK(!strcmp(list, ""));
	size_t len;
	char *j = test_read_file(jobs, &len);
	/* absolute paths: the jobs run from anywhere */
	CHECK(j && strstr(j, " --config '/") && strstr(j, "/base.ini' "));
	CHECK(j && strstr(j, " --out '/"));
	free(j);
	CHECK_CONTAINS(out, "sweep.csv)");
}

/* test_defects.c — the defects of issue 14 section 5, each with the input
 * that showed it: stdout write failures, thread limits, swept keys, error
 * messages, byte-order marks, labels and counts in the summary. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "test.h"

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
		CHECK_CONTAINS(err, "-j: bad thread count (got \"100\", expected 1..8)");
		args[n - 1] = "9";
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

/* test_signals.c — an interrupted run leaves no half-written file. */
#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "test.h"

/* Files in a folder (-1 if it cannot be read). */
static int count_files(const char *dir, bool *tmp_seen)
{
	DIR *d = opendir(dir);
	if (!d)
		return -1;
	int n = 0;
	struct dirent *e;
	while ((e = readdir(d))) {
		if (e->d_name[0] == '.')
			continue;
		n++;
		if (strstr(e->d_name, ".tmp"))
			*tmp_seen = true;
	}
	closedir(d);
	return n;
}

TEST(sigint_leaves_no_half_written_output)
{
	const char *tmp = test_tmpdir("sigint");
	char dir[1100];
	snprintf(dir, sizeof(dir), "%s/out", tmp);
	/* a run of many seconds (4 Mpx of me7 with its reference) */
	pid_t pid = fork();
	if (!CHECK(pid >= 0))
		return;
	if (pid == 0) {
		freopen("/dev/null", "w", stdout);
		freopen("/dev/null", "w", stderr);
		execl(test_binary(), "tmusim", "run", "--width", "2048", "--height", "2048", "--filter",
		      "me7", "--out", dir, (char *)NULL);
		_exit(127);
	}
	/* the output folder appears after the handlers are installed and the
	 * configuration and texture are checked, just before rendering */
	struct timespec ts = { 0, 10 * 1000 * 1000 };
	for (int i = 0; i < 3000 && !test_file_exists(dir); i++)
		nanosleep(&ts, NULL);
	nanosleep(&ts, NULL);
	kill(pid, SIGINT);
	int status = 0;
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status));
	CHECK_EQ(WEXITSTATUS(status), 130);
	bool tmp_seen = false;
	int n = count_files(dir, &tmp_seen);
	CHECK(n == 0 || n == -1);   /* the folder may exist; nothing in it */
	CHECK(!tmp_seen);
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The screen-sized passes after the requests notice SIGTERM: a replay of a
 * one-record 4096x4096 trace spends its time in the sky fill, the quality
 * pass and the image encoding, not in requests (the request loop always
 * polled; the passes did not, and such a run went on for seconds). SIGTERM
 * 0.2 s into the render must end it promptly with a non-zero code and no
 * file. The bound, 2.5 s, is 30 times the measured latency (0.07-0.09 s,
 * docs/reliability.md) so a loaded machine does not fail it; before the
 * passes polled, the run went on for 3.9 s after the signal. */
TEST(sigterm_stops_the_screen_passes_promptly)
{
	const char *tmp = test_tmpdir("sigterm");
	char csv[1100], trace[1100], dir[1100];
	snprintf(csv, sizeof(csv), "%s/one.csv", tmp);
	snprintf(trace, sizeof(trace), "%s/one.tmt", tmp);
	snprintf(dir, sizeof(dir), "%s/out", tmp);
	const char *rows = "x,y,s,t,dsdx,dtdx,dsdy,dtdy\n4095,4095,0.5,0.5,0.001,0,0,0.001\n";
	static char o[4096], e[4096];
	CHECK(test_write_file(csv, rows, strlen(rows)));
	if (!CHECK_EQ(test_cli(o, sizeof(o), e, sizeof(e), "trace", "import", "--csv", csv, "-o", trace,
			       "--quiet", NULL), 0))
		return;
	pid_t pid = fork();
	if (!CHECK(pid >= 0))
		return;
	if (pid == 0) {
		freopen("/dev/null", "w", stdout);
		freopen("/dev/null", "w", stderr);
		execl(test_binary(), "tmusim", "replay", trace, "--out", dir, (char *)NULL);
		_exit(127);
	}
	struct timespec ts = { 0, 10 * 1000 * 1000 };
	for (int i = 0; i < 3000 && !test_file_exists(dir); i++)
		nanosleep(&ts, NULL);
	struct timespec wait_render = { 0, 200 * 1000 * 1000 };
	nanosleep(&wait_render, NULL);
	double t0 = now_s();
	kill(pid, SIGTERM);
	int status = 0;
	double dt = 0;
	for (;;) {
		pid_t r = waitpid(pid, &status, WNOHANG);
		dt = now_s() - t0;
		if (r == pid)
			break;
		if (dt > 2.5) {
			kill(pid, SIGKILL);
			waitpid(pid, &status, 0);
			break;
		}
		nanosleep(&ts, NULL);
	}
	if (!CHECK(dt <= 2.5))
		fprintf(stderr, "  still running %.1f s after SIGTERM\n", dt);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) != 0);
	bool tmp_seen = false;
	int n = count_files(dir, &tmp_seen);
	CHECK(n == 0 || n == -1);
	CHECK(!tmp_seen);
	if (getenv("TMUSIM_TEST_VERBOSE"))
		fprintf(stderr, "  exited %.3f s after SIGTERM\n", dt);
}

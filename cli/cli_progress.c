/* cli_progress.c — the progress line (cli_progress.h). */
#include "cli_progress.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

void cli_progress_init(struct cli_progress *p, FILE *err, const char *what, const char *unit,
		       uint64_t total, bool shared)
{
	memset(p, 0, sizeof(*p));
	p->err = err;
	p->what = what;
	p->unit = unit;
	p->tty = isatty(fileno(err)) != 0;
	p->total = total;
	p->t0 = now_s();
	p->shared = shared;
	if (shared)
		pthread_mutex_init(&p->lock, NULL);
	for (int i = 0; i < CLI_PROGRESS_SLOTS; i++)
		p->slot[i].p = p;
}

static void show(struct cli_progress *p, uint64_t n)
{
	double t = now_s(), el = t - p->t0;
	/* TMUSIM_PROGRESS_SECONDS (the tests'): the delay and the plain lines' period */
	const char *e = getenv("TMUSIM_PROGRESS_SECONDS");
	double every = e ? atof(e) : 10.0;
	every = every >= 0 ? every : 10.0;
	double first = every < 1.0 ? every : 1.0;
	if (el < first || t - p->last < (p->tty ? fmin(0.25, every) : every))
		return;
	p->last = t;
	double rate = el > 0 ? n / el : 0;
	char tail[96] = "";
	if (p->total && n < p->total && rate > 0)
		snprintf(tail, sizeof(tail), " of %.2f M (%.0f%%), %.0f s left", p->total / 1e6,
			 100.0 * n / p->total, (p->total - n) / rate);
	fprintf(p->err, "%s%s: %.2f M %s%s, %.2f M/s%s", p->tty ? "\r" : "", p->what, n / 1e6, p->unit,
		tail, rate / 1e6, p->tty ? "\033[K" : "\n");
	fflush(p->err);
	p->shown = true;
}

void cli_progress_cb(void *ctx, uint64_t n)
{
	struct cli_progress_slot *sl = ctx;
	struct cli_progress *p = sl->p;
	if (!p->shared) {
		show(p, n);
		return;
	}
	pthread_mutex_lock(&p->lock);
	p->sum += n - sl->seen;
	sl->seen = n;
	show(p, p->sum);
	pthread_mutex_unlock(&p->lock);
}

void cli_progress_end(struct cli_progress *p)
{
	if (p->shown && p->tty)
		fprintf(p->err, "\r\033[K");
	if (p->shared)
		pthread_mutex_destroy(&p->lock);
}

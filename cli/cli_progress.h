/*
 * cli_progress.h — the progress line of a long command on stderr: on a
 * terminal one line rewritten at most 4 times a second, elsewhere a plain
 * line every 10 seconds, after the first second; the count so far, its
 * share of the expected total when known, the rate and the time left.
 * Several threads may feed one line (compare): each has a slot.
 */
#ifndef CLI_PROGRESS_H
#define CLI_PROGRESS_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#define CLI_PROGRESS_SLOTS 65

struct cli_progress;

struct cli_progress_slot {
	struct cli_progress *p;
	uint64_t seen;
};

struct cli_progress {
	FILE *err;
	const char *what, *unit;     /* "run", "requests" */
	bool tty;
	uint64_t total;              /* 0: unknown */
	double t0, last;
	bool shown;
	bool shared;                 /* several slots feed it (a lock) */
	pthread_mutex_t lock;
	uint64_t sum;
	struct cli_progress_slot slot[CLI_PROGRESS_SLOTS];
};

/* Starts a line (shared: several slots, each its own thread). */
void cli_progress_init(struct cli_progress *p, FILE *err, const char *what, const char *unit,
		       uint64_t total, bool shared);
/* A slot's count so far (ctx: &p->slot[i]); the sim_opts.progress shape. */
void cli_progress_cb(void *ctx, uint64_t n);
/* Clears the line on a terminal; frees the lock. */
void cli_progress_end(struct cli_progress *p);

#endif

/*
 * cli_din.h — `--export-din`: one Dinero IV din stream per L1 (per texture
 * unit), sectored accesses as sub-block records (traces/trace_export.h).
 */
#ifndef CLI_DIN_H
#define CLI_DIN_H

#include <stdio.h>

#include "cli_output.h"
#include "sim_run.h"
#include "trace_export.h"

struct cli_din {
	unsigned n;                   /* streams open: one per unit */
	struct cli_output *out;       /* n */
	struct trace_export *e;       /* n */
};

/* The stream of unit u of n for the path the user gave: the path itself
 * with one unit, else ".U" before its last extension ("l1.din" ->
 * "l1.0.din"; no extension: "l1" -> "l1.0"). Returns -1 if it does not fit. */
int cli_din_unit_path(const char *path, unsigned u, unsigned n, char *buf, size_t len);
/* Opens the n streams (temporary names) and hooks them into opts. Returns
 * 0, or -1 after printing a one-line error (nothing left open). */
int cli_din_open(struct cli_din *x, const char *path, unsigned n, struct sim_opts *opts, FILE *err);
/* Commits (ok) or removes the streams. Returns -1 if a commit failed. */
int cli_din_close(struct cli_din *x, int ok, FILE *err);

#endif

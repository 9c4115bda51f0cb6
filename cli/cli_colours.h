/*
 * cli_colours.h — `tmusim replay --check-colours`: each request of a
 * capture's trace (header "colours") filtered by tmusim, against the colour
 * the capturing renderer's sampler returned: PSNR overall, per texture, per
 * sampler and per request kind, and the worst samples with their inputs
 * (docs/capture.md, "Validation").
 */
#ifndef CLI_COLOURS_H
#define CLI_COLOURS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "sim_config.h"
#include "trace_file.h"

#define CLI_COLOURS_WORST 8

struct cli_colour_group {
	uint64_t n;                      /* samples */
	double se;                       /* summed squared error over r, g, b, a */
	double max_abs;                  /* largest channel difference */
	uint64_t over_step;              /* samples off by more than half an 8-bit step */
};

struct cli_colour_sample {
	uint64_t index;                  /* record number */
	struct trace_record rec;         /* its inputs and the captured colour */
	float got[4];                    /* tmusim's */
	double diff;                     /* largest channel difference */
};

struct cli_colour_check {
	uint64_t count;
	struct cli_colour_group all, tex[SIM_MAX_BINDINGS], smp[SIM_MAX_BINDINGS],
		kind[TRACE_KIND_COUNT];
	struct cli_colour_sample worst[CLI_COLOURS_WORST];
	unsigned n_worst;
};

/* sim_opts.sample_hook: one request's colour against its record's. */
/* Ties in the worst samples go to the lower record number, so the report is
 * the same whatever order the run filters in (timed mode interleaves units). */
void cli_colours_add(void *ctx, uint64_t index, const struct trace_record *rec, const float rgba[4]);
/* PSNR of a group, dB over [0, 1] colours (INFINITY when exact). */
double cli_colours_psnr(const struct cli_colour_group *g);
/* The report: the groups, then the worst samples. labels[k]: sampler k's filter. */
void cli_colours_report(FILE *f, const struct cli_colour_check *c, const char *const *labels);

#endif

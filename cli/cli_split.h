/*
 * cli_split.h — a run or replay split by frames into jobs and merged into
 * one report (docs/performance.md "Replays split by frames").
 *
 * `--frame-range A:B` counts frames A..B-1 of the source, `--warmup W`
 * sends the W frames before A through the memory model first, uncounted
 * (sim_opts.frame_first ...); such a run also writes part.bin, its counters
 * as merge reads them. `--split K --emit-jobs FILE` writes, instead of
 * running, K such commands over consecutive frame ranges into FILE and
 * prepares the output folder (split.ini, split.txt, parts/, merged/);
 * `tmusim merge DIR` adds the parts' counters into one report in
 * DIR/merged/.
 */
#ifndef CLI_SPLIT_H
#define CLI_SPLIT_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "sim_config.h"
#include "sim_run.h"

struct cli_split {
	bool ranged;                 /* --frame-range or --warmup given */
	bool warmup_given;
	uint32_t first, count;       /* --frame-range A:B: first A, count B - A (0: to the end) */
	uint32_t warmup;             /* --warmup W */
	unsigned parts;              /* --split K (0: none) */
	const char *jobs;            /* --emit-jobs FILE */
};

/* Takes --frame-range, --warmup, --split and --emit-jobs out of argv (from
 * argv[2]). 0, or an exit code (one line on err). */
int cli_split_take_flags(int *argc, char **argv, struct cli_split *sp, FILE *err);
/* Texture sources that name readable files, made absolute (the
 * configuration of jobs that run from anywhere: a split's, a sweep's). */
void cli_absolute_textures(struct sim_config *c);
/* The range into a run's options. */
void cli_split_opts(const struct cli_split *sp, struct sim_opts *o);
/* Writes a ranged run's counters (part.bin). 0, or -1 with the reason. */
int cli_split_write_part(const char *path, const struct sim_config *cfg,
			 const struct sim_result *res, char *msg, size_t n);
/* A --frame-range that starts past the source's frames (the trace's, or
 * scene.frames) counts nothing: an error. 0, or an exit code. */
int cli_split_check_range(const struct cli_split *sp, const struct sim_config *cfg,
			  const char *trace_path, FILE *err);
/* --split K --emit-jobs FILE of run (trace_path NULL) or replay: the jobs
 * and the folder cfg->out.dir. Returns 0 or an exit code. */
int cli_split_emit(const struct cli_split *sp, const struct sim_config *cfg,
		   const char *trace_path, const char *argv0, FILE *out, FILE *err);
/* Whether dir holds a split (split.txt). */
bool cli_split_is_split(const char *dir);
/* tmusim merge DIR [-o OUT] of a split: the parts' report in OUT (default
 * DIR/merged). Returns 0 or an exit code. */
int cli_split_merge(const char *dir, const char *outdir, FILE *out, FILE *err);

#endif

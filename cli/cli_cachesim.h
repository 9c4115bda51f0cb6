/*
 * cli_cachesim.h — `tmusim cachesim FILE`: a Dinero din trace (or tmusim's
 * binary form of one) through tmusim's L1 and L2 models, no rendering;
 * `--convert OUT` writes the binary form (docs/memory.md, "Replaying a din
 * trace").
 */
#ifndef CLI_CACHESIM_H
#define CLI_CACHESIM_H

#include <stdio.h>

/* The command's usage text (tmusim help shows it too). */
void cli_cachesim_usage(FILE *f);
/* `tmusim cachesim ...`; returns the exit code. */
int cli_cachesim_main(int argc, char **argv, FILE *out, FILE *err);

#endif

/*
 * cli_sweep.h — tmusim sweep and tmusim merge (docs/experiments.md).
 */
#ifndef CLI_SWEEP_H
#define CLI_SWEEP_H

#include <stdio.h>

int cli_sweep_main(int argc, char **argv, FILE *out, FILE *err);
int cli_merge_main(int argc, char **argv, FILE *out, FILE *err);
/* Writes s quoted for sh (single quotes). */
void cli_sh_arg(FILE *f, const char *s);

#endif

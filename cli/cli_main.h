/*
 * cli_main.h — the command-line front end as a function, so tests can run
 * commands in-process. Only this layer prints; it never calls exit().
 */
#ifndef CLI_MAIN_H
#define CLI_MAIN_H

#include <stdio.h>

/* Runs `tmusim argv[1] ...`; returns the process exit code (0 success,
 * 1 runtime failure, 2 bad usage or configuration). */
int cli_main(int argc, char **argv, FILE *out, FILE *err);

#endif

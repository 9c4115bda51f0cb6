/*
 * cli_diff.h — tmusim diff A B: every result of two runs side by side with
 * the ratio, the largest changes first; -o DIR writes diff.csv, diff.png
 * (the images' difference) and, with --html, index.html.
 */
#ifndef CLI_DIFF_H
#define CLI_DIFF_H

#include <stdio.h>

int cli_diff_main(int argc, char **argv, FILE *out, FILE *err);

#endif

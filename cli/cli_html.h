/*
 * cli_html.h — self-contained index.html for run, compare and sweep: images
 * inline (base64), SVG plots inline, tables, configuration, version.
 */
#ifndef CLI_HTML_H
#define CLI_HTML_H

#include <stdbool.h>
#include <stddef.h>

#include "sim_config.h"

/* From the files of a run's output folder (images, report.txt). */
int cli_html_run(const char *path, const char *dir, const char *title, char *err, size_t errlen);
/* From compare's folder (compare.csv, contact.png, quality_cost.svg). */
int cli_html_compare(const char *path, const char *dir, const char *title, char *err,
		     size_t errlen);
/* From a sweep's folder (sweep.csv, sweep.svg, sweep.ini). */
int cli_html_sweep(const char *path, const char *dir, const struct sim_config *cfg, char *err,
		   size_t errlen);

/* tmusim diff's page: both images (their folders; "" for none), the
 * difference (diff.png in dir when with_diff) and diff.csv. */
int cli_html_diff(const char *path, const char *dir_a, const char *dir_b, const char *dir,
		  bool with_diff, const char *title, char *err, size_t errlen);

#endif

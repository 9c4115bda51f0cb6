/*
 * cli_report.h — report.txt (INI-style; the resolved configuration first, so
 * the file is itself a valid --config) and report.json, and the short stdout
 * summary. Reports hold no wall-clock figures, so they are bit-identical
 * across runs of the same input and configuration.
 */
#ifndef CLI_REPORT_H
#define CLI_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include "sim_config.h"
#include "sim_run.h"

int cli_report_write_txt(const char *path, const char *command, const struct sim_config *cfg,
			 const struct sim_result *res, char *err, size_t errlen);
int cli_report_write_json(const char *path, const char *command, const struct sim_config *cfg,
			  const struct sim_result *res, char *err, size_t errlen);
void cli_report_summary(FILE *out, const struct sim_config *cfg,
			const struct sim_result *res);
/* A quality figure as text: printf's fmt, "n/a" for a value that could not
 * be computed (NaN: an SSIM window does not fit, no pixel in the subset),
 * "inf" for an infinite PSNR (identical images). Returns buf. */
const char *cli_report_metric(char *buf, size_t n, const char *fmt, double v);

/* A quality band's name in report keys and compare.csv columns: e1_8,
 * e8_16, e16_inf. */
void cli_report_band_name(const struct sim_quality_band *b, char *buf, size_t n);

#endif

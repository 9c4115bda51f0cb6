/*
 * cli_html.c — self-contained index.html reports: the PNG images inline as
 * base64 data URIs, SVG plots inline, tables from the CSV and report.txt
 * files of the output folder, the resolved configuration and the version.
 */
#include "cli_html.h"

#include <stdlib.h>
#include <string.h>

#include "cli_output.h"

static char *slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	char *buf = NULL;
	if (fseek(f, 0, SEEK_END) == 0) {
		long n = ftell(f);
		rewind(f);
		buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
		if (buf) {
			*len = fread(buf, 1, (size_t)n, f);
			buf[*len] = '\0';
		}
	}
	fclose(f);
	return buf;
}

/* A file of dir, whole (NULL if missing). */
static char *slurp_in(const char *dir, const char *name, size_t *len)
{
	char path[SIM_PATH_MAX + 64];
	snprintf(path, sizeof(path), "%s/%s", dir, name);
	return slurp(path, len);
}

static void esc(FILE *f, const char *s, size_t n)
{
	for (size_t i = 0; i < n && s[i]; i++) {
		char c = s[i];
		if (c == '<')
			fputs("&lt;", f);
		else if (c == '>')
			fputs("&gt;", f);
		else if (c == '&')
			fputs("&amp;", f);
		else
			fputc(c, f);
	}
}

static void begin(FILE *f, const char *title)
{
	fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>");
	esc(f, title, strlen(title));
	fprintf(f, "</title>\n<style>\n"
		"body{font-family:sans-serif;margin:24px;max-width:1200px}\n"
		"table{border-collapse:collapse;margin:8px 0 20px}\n"
		"td,th{border:1px solid #ccc;padding:2px 5px;font-size:12px;text-align:right}\n"
		".wide{overflow-x:auto;max-width:100%%}\n"
		"th{position:sticky;top:0;white-space:normal;word-break:break-all;min-width:4.5em;max-width:9em}\n"
		"th{background:#f0f0f0}td:first-child{text-align:left}\n"
		"img{max-width:100%%;border:1px solid #ddd;margin:4px 0}\n"
		"figure{display:inline-block;margin:8px;vertical-align:top}\n"
		"figcaption{font-size:13px;color:#444}\n"
		"</style>\n</head>\n<body>\n<h1>");
	esc(f, title, strlen(title));
	fprintf(f, "</h1>\n");
}

static void end(FILE *f)
{
	fprintf(f, "<p style=\"color:#777;font-size:12px\">written by tmusim %s</p>\n</body>\n</html>\n",
		TMUSIM_VERSION);
}

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/* An image file of dir inline (nothing if missing). */
static void png(FILE *f, const char *dir, const char *name, const char *caption)
{
	size_t n;
	unsigned char *d = (unsigned char *)slurp_in(dir, name, &n);
	if (!d)
		return;
	fprintf(f, "<figure><img alt=\"%s\" src=\"data:image/png;base64,", name);
	char buf[4096];
	size_t used = 0;
	for (size_t i = 0; i < n; i += 3) {
		uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
			     (i + 2 < n ? d[i + 2] : 0);
		buf[used++] = b64[v >> 18 & 63];
		buf[used++] = b64[v >> 12 & 63];
		buf[used++] = i + 1 < n ? b64[v >> 6 & 63] : '=';
		buf[used++] = i + 2 < n ? b64[v & 63] : '=';
		if (used == sizeof(buf)) {
			fwrite(buf, 1, used, f);
			used = 0;
			/* an interrupt stops the page: its commit is then refused */
			if (cli_interrupted())
				break;
		}
	}
	fwrite(buf, 1, used, f);
	fprintf(f, "\"><figcaption>");
	esc(f, caption, strlen(caption));
	fprintf(f, "</figcaption></figure>\n");
	free(d);
}

static void svg(FILE *f, const char *dir, const char *name)
{
	size_t n;
	char *d = slurp_in(dir, name, &n);
	if (!d)
		return;
	fprintf(f, "<figure>\n%s</figure>\n", d);
	free(d);
}

/* A CSV file of dir as a table (quoted cells kept as text). */
static void csv_table(FILE *f, const char *dir, const char *name)
{
	size_t n;
	char *d = slurp_in(dir, name, &n);
	if (!d)
		return;
	/* a wide CSV (compare.csv has 40 columns) scrolls inside the page and
	 * its header names wrap, instead of widening the page */
	fprintf(f, "<div class=\"wide\"><table>\n");
	bool head = true;
	for (char *line = d; *line;) {
		char *nl = strchr(line, '\n');
		size_t len = nl ? (size_t)(nl - line) : strlen(line);
		fprintf(f, "<tr>");
		size_t i = 0;
		while (i <= len) {
			size_t j = i;
			bool q = i < len && line[i] == '"';
			if (q) {
				j = i + 1;
				while (j < len && !(line[j] == '"' && (j + 1 == len || line[j + 1] == ',')))
					j++;
				j++;
			} else {
				while (j < len && line[j] != ',')
					j++;
			}
			fprintf(f, head ? "<th>" : "<td>");
			esc(f, line + i + (q ? 1 : 0), j - i - (q ? 2 : 0));
			fprintf(f, head ? "</th>" : "</td>");
			i = j + 1;
		}
		fprintf(f, "</tr>\n");
		head = false;
		line += len + (nl ? 1 : 0);
	}
	fprintf(f, "</table></div>\n");
	free(d);
}

/* report.txt: [result.*] sections as tables, the configuration folded. */
static void report_tables(FILE *f, const char *dir)
{
	size_t n;
	char *d = slurp_in(dir, "report.txt", &n);
	if (!d)
		return;
	char *res = strstr(d, "\n[result.");
	size_t cfg_len = res ? (size_t)(res - d) : n;
	bool open = false;
	for (char *line = res ? res + 1 : d + n; *line;) {
		char *nl = strchr(line, '\n');
		size_t len = nl ? (size_t)(nl - line) : strlen(line);
		if (line[0] == '[') {
			if (open)
				fprintf(f, "</table>\n");
			fprintf(f, "<h3>");
			esc(f, line + 8, len > 9 ? len - 9 : 0);
			fprintf(f, "</h3>\n<table>\n");
			open = true;
		} else if (len) {
			char *eq = memchr(line, '=', len);
			if (eq && eq > line) {
				fprintf(f, "<tr><td>");
				esc(f, line, (size_t)(eq - line - 1));
				fprintf(f, "</td><td>");
				esc(f, eq + 2, len - (size_t)(eq + 2 - line));
				fprintf(f, "</td></tr>\n");
			}
		}
		line += len + (nl ? 1 : 0);
	}
	if (open)
		fprintf(f, "</table>\n");
	fprintf(f, "<details><summary>resolved configuration (report.txt, a valid --config)</summary><pre>");
	esc(f, d, cfg_len);
	fprintf(f, "</pre></details>\n");
	free(d);
}

/* A text file of dir, folded under a summary line. */
static void details(FILE *f, const char *dir, const char *name, const char *summary)
{
	size_t n;
	char *d = slurp_in(dir, name, &n);
	if (!d)
		return;
	fprintf(f, "<details><summary>%s</summary><pre>", summary);
	esc(f, d, n);
	fprintf(f, "</pre></details>\n");
	free(d);
}

static int finish(struct cli_output *o, char *err, size_t errlen)
{
	end(o->f);
	return cli_output_commit(o, err, errlen);
}

int cli_html_run(const char *path, const char *dir, const char *title, char *err, size_t errlen)
{
	struct cli_output o;
	if (cli_output_open(&o, path, err, errlen) < 0)
		return -1;
	begin(o.f, title);
	png(o.f, dir, "image.png", "filtered image");
	png(o.f, dir, "reference.png", "ideal EWA reference");
	png(o.f, dir, "error.png", "|error| against the reference");
	png(o.f, dir, "workload.png", "bilinear ops per pixel");
	png(o.f, dir, "misses.png", "L1 misses per pixel");
	png(o.f, dir, "latency.png", "timed: cycles from setup to done per pixel");
	report_tables(o.f, dir);
	return finish(&o, err, errlen);
}

int cli_html_compare(const char *path, const char *dir, const char *title, char *err,
		     size_t errlen)
{
	struct cli_output o;
	if (cli_output_open(&o, path, err, errlen) < 0)
		return -1;
	begin(o.f, title);
	svg(o.f, dir, "quality_cost.svg");
	fprintf(o.f, "<h2>compare.csv</h2>\n");
	csv_table(o.f, dir, "compare.csv");
	png(o.f, dir, "contact.png", "the same crop for every filter, where the footprints are most eccentric (2x)");
	details(o.f, dir, "compare.ini", "compare.ini (the resolved configuration)");
	return finish(&o, err, errlen);
}

int cli_html_sweep(const char *path, const char *dir, const struct sim_config *cfg, char *err,
		   size_t errlen)
{
	(void)cfg;
	struct cli_output o;
	if (cli_output_open(&o, path, err, errlen) < 0)
		return -1;
	begin(o.f, "tmusim sweep");
	svg(o.f, dir, "sweep.svg");
	fprintf(o.f, "<h2>sweep.csv</h2>\n");
	csv_table(o.f, dir, "sweep.csv");
	details(o.f, dir, "sweep.ini", "sweep.ini (swept keys and the base configuration)");
	return finish(&o, err, errlen);
}

int cli_html_diff(const char *path, const char *dir_a, const char *dir_b, const char *dir,
		  bool with_diff, const char *title, char *err, size_t errlen)
{
	struct cli_output o;
	if (cli_output_open(&o, path, err, errlen) < 0)
		return -1;
	begin(o.f, title);
	if (dir_a[0])
		png(o.f, dir_a, "image.png", "A: image.png");
	if (dir_b[0])
		png(o.f, dir_b, "image.png", "B: image.png");
	if (with_diff)
		png(o.f, dir, "diff.png", "|B - A|");
	fprintf(o.f, "<h2>diff.csv</h2>\n");
	csv_table(o.f, dir, "diff.csv");
	return finish(&o, err, errlen);
}

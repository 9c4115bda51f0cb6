/* trace_csv.c — the CSV dump reader of tmusim trace import (trace_csv.h). */
#include "trace_csv.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "trace_file.h"
#include "tmusim_alloc.h"

enum { C_X, C_Y, C_S, C_T, C_DSDX, C_DTDX, C_DSDY, C_DTDY, C_FRAME, C_TEXTURE,
       C_SAMPLER, C_KIND, C_R, C_DRDX, C_DRDY, C_LOD, C_LAYER, C_IX, C_IY, C_LEVEL, C_COMP, C_COUNT };
static const char *const names[C_COUNT] = { "x", "y", "s", "t", "dsdx", "dtdx", "dsdy", "dtdy",
					    "frame", "texture", "sampler", "kind", "r", "drdx",
					    "drdy", "lod", "layer", "ix", "iy", "level", "comp" };

static int tmu_kind_by_name(const char *s)
{
	for (int i = 0; i < TRACE_KIND_COUNT; i++) {
		char low[16];
		size_t n = strlen(s);
		if (n >= sizeof(low))
			return -1;
		for (size_t j = 0; j <= n; j++)
			low[j] = (char)tolower((unsigned char)s[j]);
		if (strcmp(low, trace_kind_names[i]) == 0)
			return i;
	}
	return -1;
}

struct trace_csv {
	FILE *f;
	char name[1024];
	int col[C_COUNT];       /* field index of each column, -1 if absent */
	int n_fields;           /* fields the header names */
	uint64_t line;
	char *buf;              /* the current line, NUL-terminated */
	size_t cap;
};

/* Reads one line (without its newline) into c->buf: 1, 0 at the end of the
 * file, -1 too long or out of memory (err written). */
static int read_line(struct trace_csv *c, char *err, size_t errlen)
{
	size_t n = 0;
	int ch;
	while ((ch = getc(c->f)) != EOF && ch != '\n') {
		if (n == TRACE_CSV_LINE_MAX) {
			snprintf(err, errlen, "%s:%llu: line too long (limit %u bytes)", c->name,
				 (unsigned long long)c->line + 1, TRACE_CSV_LINE_MAX);
			return -1;
		}
		if (n + 1 >= c->cap) {
			size_t ncap = c->cap * 2;
			char *nb = tmusim_realloc(c->buf, ncap);
			if (!nb) {
				snprintf(err, errlen, "%s:%llu: out of memory", c->name,
					 (unsigned long long)c->line + 1);
				return -1;
			}
			c->buf = nb;
			c->cap = ncap;
		}
		c->buf[n++] = (char)ch;
	}
	if (ferror(c->f)) {
		snprintf(err, errlen, "%s:%llu: read error (%s)", c->name,
			 (unsigned long long)c->line + 1, strerror(errno));
		return -1;
	}
	if (ch == EOF && n == 0)
		return 0;
	c->buf[n] = '\0';
	c->line++;
	return 1;
}

/* The next comma-separated field at *p, blanks trimmed; *p moves past the
 * comma, or to NULL after the last field. */
static char *next_field(char **p)
{
	char *s = *p;
	char *end = strchr(s, ',');
	if (end) {
		*end = '\0';
		*p = end + 1;
	} else {
		*p = NULL;
	}
	while (*s == ' ' || *s == '\t')
		s++;
	size_t n = strlen(s);
	while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
		s[--n] = '\0';
	return s;
}

static bool blank(const char *s)
{
	while (*s == ' ' || *s == '\t' || *s == '\r')
		s++;
	return !*s;
}

struct trace_csv *trace_csv_open(FILE *f, const char *name, char *err, size_t errlen)
{
	struct trace_csv *c = tmusim_calloc(1, sizeof(*c));
	if (!c || !(c->buf = tmusim_malloc(c->cap = 256))) {
		tmusim_free(c);
		snprintf(err, errlen, "%s: out of memory", name);
		return NULL;
	}
	c->f = f;
	snprintf(c->name, sizeof(c->name), "%s", name);
	for (int i = 0; i < C_COUNT; i++)
		c->col[i] = -1;
	int g = read_line(c, err, errlen);
	if (g <= 0) {
		if (g == 0)
			snprintf(err, errlen, "%s: empty (expected a header line naming the columns)", name);
		trace_csv_close(c);
		return NULL;
	}
	char *p = c->buf;
	if (strncmp(p, "\xEF\xBB\xBF", 3) == 0)   /* a UTF-8 byte-order mark */
		p += 3;
	/* every name, to find the ones named twice */
	while (p) {
		char *field = next_field(&p);
		for (char *q = field; *q; q++)
			*q = (char)tolower((unsigned char)*q);
		for (int i = 0; i < C_COUNT; i++) {
			if (strcmp(field, names[i]) != 0)
				continue;
			if (c->col[i] >= 0) {
				snprintf(err, errlen, "%s:1: column %s named twice (fields %d and %d)", name,
					 names[i], c->col[i] + 1, c->n_fields + 1);
				trace_csv_close(c);
				return NULL;
			}
			c->col[i] = c->n_fields;
		}
		if (c->n_fields == INT32_MAX - 1)
			break;
		c->n_fields++;
	}
	/* with a kind column, a row's kind says which columns it needs (absent
	 * ones read as 0); without one every row is an implicit request */
	for (int i = 0; i < (c->col[C_KIND] >= 0 ? C_S : C_FRAME); i++) {
		if (c->col[i] < 0) {
			snprintf(err, errlen, "%s:1: no column %s (expected x, y, s, t, dsdx, dtdx, dsdy, dtdy)",
				 name, names[i]);
			trace_csv_close(c);
			return NULL;
		}
	}
	return c;
}

int trace_csv_next(struct trace_csv *c, struct trace_record *rec, char *err, size_t errlen)
{
	for (;;) {
		int g = read_line(c, err, errlen);
		if (g <= 0)
			return g;
		if (blank(c->buf))
			continue;
		unsigned long long ln = (unsigned long long)c->line;
		double v[C_COUNT] = { 0 };
		int field = 0;
		char *p = c->buf;
		while (p) {
			char *s = next_field(&p);
			for (int i = 0; i < C_COUNT; i++) {
				if (c->col[i] != field)
					continue;
				char *end;
				errno = 0;
				int k = i == C_KIND ? tmu_kind_by_name(s) : -1;
				if (k >= 0) {
					v[i] = k;
					continue;
				}
				v[i] = strtod(s, &end);
				if (!*s || *end || errno || !isfinite(v[i])) {
					snprintf(err, errlen, "%s:%llu: column %s: bad number (got \"%.40s\")",
						 c->name, ln, names[i], s);
					return -1;
				}
			}
			field++;
			if (field > c->n_fields) {
				snprintf(err, errlen, "%s:%llu: more fields than the header's %d", c->name, ln,
					 c->n_fields);
				return -1;
			}
		}
		if (field < c->n_fields) {
			snprintf(err, errlen, "%s:%llu: %d fields (the header names %d)", c->name, ln, field,
				 c->n_fields);
			return -1;
		}
		static const int ints[6] = { C_X, C_Y, C_FRAME, C_TEXTURE, C_SAMPLER, C_COMP };
		for (int k = 0; k < 6; k++) {
			double x = v[ints[k]];
			if (x < 0 || x >= 4294967296.0) {
				snprintf(err, errlen, "%s:%llu: column %s: out of range (got %g)", c->name, ln,
					 names[ints[k]], x);
				return -1;
			}
			if (k >= 2 && x != floor(x)) {
				snprintf(err, errlen, "%s:%llu: column %s: not an integer (got %.17g)", c->name,
					 ln, names[ints[k]], x);
				return -1;
			}
		}
		static const int sints[4] = { C_LAYER, C_IX, C_IY, C_LEVEL };
		for (int k = 0; k < 4; k++) {
			double x = v[sints[k]];
			if (x < INT32_MIN || x > INT32_MAX || x != floor(x)) {
				snprintf(err, errlen, "%s:%llu: column %s: not a 32-bit integer (got %.17g)",
					 c->name, ln, names[sints[k]], x);
				return -1;
			}
		}
		if (v[C_KIND] != floor(v[C_KIND]) || v[C_KIND] < 0 || v[C_KIND] >= TRACE_KIND_COUNT) {
			snprintf(err, errlen, "%s:%llu: column kind: not a request kind (got %g, expected 0..4 or implicit, grad, lod, fetch, gather)",
				 c->name, ln, v[C_KIND]);
			return -1;
		}
		/* the columns this row's kind needs must exist (2D; a type's
		 * own coordinates, r and layer, are checked against the
		 * binding tables when the trace is written) */
		static const int need[TRACE_KIND_COUNT][7] = {
			{ C_S, C_T, C_DSDX, C_DTDX, C_DSDY, C_DTDY, -1 },
			{ C_S, C_T, C_DSDX, C_DTDX, C_DSDY, C_DTDY, -1 },
			{ C_S, C_T, C_LOD, -1 },
			{ C_IX, C_IY, C_LEVEL, -1 },
			{ C_S, C_T, C_COMP, -1 },
		};
		for (const int *n = need[(int)v[C_KIND]]; *n >= 0; n++)
			if (c->col[*n] < 0) {
				snprintf(err, errlen, "%s:%llu: a%s %s row needs a column %s", c->name, ln,
					 (int)v[C_KIND] == 0 ? "n" : "", trace_kind_names[(int)v[C_KIND]], names[*n]);
				return -1;
			}
		static const int floats[10] = { C_S, C_T, C_DSDX, C_DTDX, C_DSDY, C_DTDY, C_R, C_DRDX,
						 C_DRDY, C_LOD };
		for (int k = 0; k < 10; k++) {
			int i = floats[k];
			if (fabs(v[i]) > FLT_MAX) {
				snprintf(err, errlen, "%s:%llu: column %s: out of the fp32 range (got %g)",
					 c->name, ln, names[i], v[i]);
				return -1;
			}
		}
		if (v[C_FRAME] >= TRACE_MAX_FRAMES) {
			snprintf(err, errlen, "%s:%llu: column frame: out of range (got %.0f, expected 0..%u)",
				 c->name, ln, v[C_FRAME], TRACE_MAX_FRAMES - 1);
			return -1;
		}
		memset(rec, 0, sizeof(*rec));
		rec->x = (uint32_t)floor(v[C_X]);
		rec->y = (uint32_t)floor(v[C_Y]);
		rec->s = (float)v[C_S];
		rec->t = (float)v[C_T];
		rec->dsdx = (float)v[C_DSDX];
		rec->dtdx = (float)v[C_DTDX];
		rec->dsdy = (float)v[C_DSDY];
		rec->dtdy = (float)v[C_DTDY];
		rec->frame = (uint32_t)v[C_FRAME];
		rec->texture = (uint32_t)v[C_TEXTURE];
		rec->sampler = (uint32_t)v[C_SAMPLER];
		rec->kind = (uint32_t)v[C_KIND];
		rec->r = (float)v[C_R];
		rec->drdx = (float)v[C_DRDX];
		rec->drdy = (float)v[C_DRDY];
		rec->lod = (float)v[C_LOD];
		rec->layer = (int32_t)v[C_LAYER];
		rec->ix = (int32_t)v[C_IX];
		rec->iy = (int32_t)v[C_IY];
		rec->level = (int32_t)v[C_LEVEL];
		rec->comp = (uint32_t)v[C_COMP];
		return 1;
	}
}

uint64_t trace_csv_line(const struct trace_csv *c)
{
	return c->line;
}

void trace_csv_close(struct trace_csv *c)
{
	if (!c)
		return;
	tmusim_free(c->buf);
	tmusim_free(c);
}

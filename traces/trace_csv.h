/*
 * trace_csv.h — a renderer's derivative dump as CSV (tmusim trace import):
 * a header line naming the columns x, y, s, t, dsdx, dtdx, dsdy, dtdy in any
 * order, optionally frame and texture, other columns ignored; then one row
 * per request. Lines of any length up to TRACE_CSV_LINE_MAX; a UTF-8
 * byte-order mark before the header is skipped; blank lines are skipped.
 * Rejected, with NAME:LINE: a missing or twice-named column, a row with
 * fewer or more fields than the header, a bad or non-finite number, a
 * negative or fractional frame or texture, a frame at or above
 * TRACE_MAX_FRAMES, x or y outside 0..2^32-1.
 */
#ifndef TRACE_CSV_H
#define TRACE_CSV_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "trace_record.h"

#define TRACE_CSV_LINE_MAX (1u << 20)   /* bytes per line, the newline excluded */

struct trace_csv;

/* Reads the header line from f (owned by the caller, which closes it after
 * trace_csv_close). NULL with a reason naming `name` and the line. */
struct trace_csv *trace_csv_open(FILE *f, const char *name, char *err, size_t errlen);
/* Next row: 1 a record, 0 the end, -1 with a reason (NAME:LINE: ...). x and
 * y are floored (gl_FragCoord values have pixel centres at .5). */
int trace_csv_next(struct trace_csv *c, struct trace_record *rec, char *err, size_t errlen);
/* The line of the last row read (1 is the header). */
uint64_t trace_csv_line(const struct trace_csv *c);
void trace_csv_close(struct trace_csv *c);

#endif

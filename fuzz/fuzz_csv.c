/* fuzz_csv.c — libFuzzer target: the CSV dump reader of trace import
 * (traces/trace_csv.c), header and every row; every record it accepts must
 * satisfy what the importer relies on (finite fp32 values, a frame below the
 * limit). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "trace_csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	FILE *f = fmemopen((void *)data, size, "r");
	if (!f)
		return 0;
	char err[600];
	struct trace_csv *c = trace_csv_open(f, "fuzz", err, sizeof(err));
	struct trace_record rec;
	while (c && trace_csv_next(c, &rec, err, sizeof(err)) > 0) {
		if (!isfinite(rec.s) || !isfinite(rec.t) || !isfinite(rec.dsdx) || !isfinite(rec.dtdx) ||
		    !isfinite(rec.dsdy) || !isfinite(rec.dtdy) || rec.frame >= TRACE_MAX_FRAMES)
			abort();
	}
	trace_csv_close(c);
	fclose(f);
	return 0;
}

/* fuzz_trace.c — libFuzzer target: both trace readers (the form is detected
 * from the bytes), versions 1 and 2, header and every record; every record
 * accepted must satisfy what the driver relies on (docs/trace-format.md):
 * inside the screen, a texture, sampler and frame the header announces, a
 * known kind, an array layer inside the texture, a gather component 0..3,
 * finite coordinates. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "trace_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char err[600];
	static struct trace_header h;   /* large: not on the fuzzer's stack */
	struct trace_reader *r = trace_reader_open_mem(data, size, "fuzz", &h, err, sizeof(err));
	struct trace_record rec;
	while (r && trace_reader_next(r, &rec, err, sizeof(err)) > 0) {
		if (rec.x >= h.width || rec.y >= h.height || rec.texture >= h.n_textures ||
		    rec.frame >= h.frames || rec.sampler >= h.n_samplers || rec.kind >= TRACE_KIND_COUNT ||
		    (rec.kind == 4 && rec.comp > 3) || !isfinite(rec.s) || !isfinite(rec.t) ||
		    !isfinite(rec.r) || !isfinite(rec.dsdx) || !isfinite(rec.drdy) || !isfinite(rec.lod))
			abort();
		const struct trace_texture *t = &h.tex[rec.texture];
		if (t->type == TRACE_TEX_ARRAY && (rec.layer < 0 || (uint32_t)rec.layer >= t->depth))
			abort();
	}
	trace_reader_close(r);
	return 0;
}

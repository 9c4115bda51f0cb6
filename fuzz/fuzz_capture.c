/* fuzz_capture.c — libFuzzer target: the capture format's reader (every
 * chunk of what it accepts). */
#include <stddef.h>
#include <stdint.h>

#include "trace_capture.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char err[1400];
	struct trace_capture *c = trace_capture_open_mem(data, size, "fuzz", err, sizeof(err));
	struct trace_capture_chunk ch;
	while (c && trace_capture_next(c, &ch, err, sizeof(err)) > 0)
		;
	trace_capture_close(c);
	return 0;
}

/* fuzz_dds.c — libFuzzer target: the DDS parser (legacy and DX10 headers,
 * BC1/BC3/BC7/BC4/BC5 decode of what it accepts). */
#include <stddef.h>
#include <stdint.h>

#include "tmu_dds.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char err[400];
	tmu_texture_destroy(tmu_dds_parse(data, size, err, sizeof(err)));
	return 0;
}

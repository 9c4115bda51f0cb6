/*
 * tmu_dds.h — DDS texture input (legacy and DX10 headers; RGBA8, BC1, BC3,
 * BC7, BC4, BC5; mip chains; 2D textures, 2D arrays, cube maps and volumes). The texture keeps its compression: its levels hold the
 * decoded texels, the memory model places 4x4 blocks.
 */
#ifndef TMU_DDS_H
#define TMU_DDS_H

#include <stddef.h>
#include <stdint.h>

#include "tmu_texture.h"

/* Parses a DDS file held in memory. NULL with a reason on any bad field. */
struct tmu_texture *tmu_dds_parse(const uint8_t *buf, size_t len, char *err, size_t errlen);
/* Reads and parses a file; errors are prefixed with the path. */
struct tmu_texture *tmu_dds_load(const char *path, char *err, size_t errlen);

#endif

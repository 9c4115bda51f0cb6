/*
 * cli_pngread.h — reads back the PNGs tmusim writes (for `tmusim diff`):
 * 8-bit grey or RGB, not interlaced, any of the five row filters, the zlib
 * stream inflated by a decoder of our own (stored, fixed and dynamic
 * blocks; every code checked complete, every distance inside the output,
 * the Adler-32 and every chunk CRC checked). Anything else is refused with
 * one line naming the file.
 */
#ifndef CLI_PNGREAD_H
#define CLI_PNGREAD_H

#include <stddef.h>
#include <stdint.h>

/* Reads path into *pixels (width * height * channels bytes, malloc'd; the
 * caller frees). 0, or -1 with a reason naming the file. */
int cli_png_read(const char *path, uint8_t **pixels, uint32_t *width, uint32_t *height,
		 unsigned *channels, char *err, size_t errlen);

#endif

/*
 * cli_png.h — a small PNG writer of our own: 8-bit RGB or grey, filter type 0
 * per row, the zlib stream made of stored (uncompressed) deflate blocks with
 * its Adler-32, and a CRC-32 on every chunk (PNG spec, RFC 1950, RFC 1951).
 * Stored blocks make writing fast and the format trivially checkable; the
 * price is file size (width * height * channels bytes plus ~0.1%).
 */
#ifndef CLI_PNG_H
#define CLI_PNG_H

#include <stddef.h>
#include <stdint.h>

/* CRC-32 (ISO 3309, as PNG uses it) and Adler-32 (RFC 1950). */
uint32_t cli_crc32(uint32_t crc, const uint8_t *p, size_t n);
uint32_t cli_adler32(uint32_t a, const uint8_t *p, size_t n);

/*
 * Writes pixels (rows top first, channels 1 = grey or 3 = RGB) to path via a
 * temporary name. Returns 0, or -1 with a reason.
 */
int cli_png_write(const char *path, const uint8_t *pixels, uint32_t width,
		  uint32_t height, unsigned channels, char *err, size_t errlen);

#endif

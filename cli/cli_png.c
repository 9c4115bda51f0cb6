/* cli_png.c — PNG encoding with stored deflate blocks. */
#include "cli_png.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_output.h"

static uint32_t crc_table[256];
static pthread_once_t crc_once = PTHREAD_ONCE_INIT;

static void crc_init(void)
{
	for (uint32_t i = 0; i < 256; i++) {
		uint32_t c = i;
		for (int k = 0; k < 8; k++)
			c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
		crc_table[i] = c;
	}
}

uint32_t cli_crc32(uint32_t crc, const uint8_t *p, size_t n)
{
	const uint32_t *table = crc_table;
	pthread_once(&crc_once, crc_init);
	crc = ~crc;
	for (size_t i = 0; i < n; i++)
		crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
	return ~crc;
}

uint32_t cli_adler32(uint32_t a, const uint8_t *p, size_t n)
{
	uint32_t s1 = a & 0xffff, s2 = a >> 16;
	while (n) {
		size_t k = n < 5552 ? n : 5552;   /* largest run without overflow */
		n -= k;
		while (k--) {
			s1 += *p++;
			s2 += s1;
		}
		s1 %= 65521;
		s2 %= 65521;
	}
	return (s2 << 16) | s1;
}

static void be32(uint8_t *p, uint32_t v)
{
	p[0] = (uint8_t)(v >> 24);
	p[1] = (uint8_t)(v >> 16);
	p[2] = (uint8_t)(v >> 8);
	p[3] = (uint8_t)v;
}

static void chunk(FILE *f, const char *type, const uint8_t *data, size_t n)
{
	uint8_t hdr[8];
	be32(hdr, (uint32_t)n);
	memcpy(hdr + 4, type, 4);
	fwrite(hdr, 1, 8, f);
	if (n)
		fwrite(data, 1, n, f);
	uint32_t crc = cli_crc32(cli_crc32(0, hdr + 4, 4), data, n);
	uint8_t c[4];
	be32(c, crc);
	fwrite(c, 1, 4, f);
}

int cli_png_write(const char *path, const uint8_t *pixels, uint32_t width,
		  uint32_t height, unsigned channels, char *err, size_t errlen)
{
	if (width == 0 || height == 0 || (channels != 1 && channels != 3)) {
		snprintf(err, errlen, "%s: bad image shape %ux%u x %u", path, width, height, channels);
		return -1;
	}
	size_t row = (size_t)width * channels + 1;
	size_t raw = row * height;
	size_t nblocks = raw / 65535 + 1;
	size_t zlen = 2 + raw + 5 * nblocks + 4;
	uint8_t *z = malloc(zlen);
	uint8_t *filtered = malloc(raw);
	if (!z || !filtered) {
		free(z);
		free(filtered);
		snprintf(err, errlen, "%s: out of memory for a %ux%u image", path, width, height);
		return -1;
	}
	for (uint32_t y = 0; y < height; y++) {
		filtered[y * row] = 0;   /* filter type None */
		memcpy(filtered + y * row + 1, pixels + (size_t)y * width * channels, row - 1);
	}
	size_t zp = 0;
	z[zp++] = 0x78;              /* CM 8, CINFO 7 (32 KB window) */
	z[zp++] = 0x01;              /* FLEVEL 0, FCHECK: 0x7801 % 31 == 0 */
	for (size_t off = 0; off < raw || off == 0; ) {
		size_t n = raw - off < 65535 ? raw - off : 65535;
		int last = off + n == raw;
		z[zp++] = (uint8_t)last; /* BFINAL, BTYPE 00 */
		z[zp++] = (uint8_t)n;
		z[zp++] = (uint8_t)(n >> 8);
		z[zp++] = (uint8_t)~n;
		z[zp++] = (uint8_t)(~n >> 8);
		memcpy(z + zp, filtered + off, n);
		zp += n;
		off += n;
		if (last)
			break;
	}
	be32(z + zp, cli_adler32(1, filtered, raw));
	zp += 4;
	free(filtered);

	struct cli_output out;
	if (cli_output_open(&out, path, err, errlen) < 0) {
		free(z);
		return -1;
	}
	static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
	fwrite(sig, 1, 8, out.f);
	uint8_t ihdr[13];
	be32(ihdr, width);
	be32(ihdr + 4, height);
	ihdr[8] = 8;                              /* bit depth */
	ihdr[9] = channels == 3 ? 2 : 0;          /* colour type RGB or grey */
	ihdr[10] = ihdr[11] = ihdr[12] = 0;       /* deflate, adaptive filters, no interlace */
	chunk(out.f, "IHDR", ihdr, 13);
	static const uint8_t srgb_intent[1] = { 0 };  /* values are sRGB-encoded */
	chunk(out.f, "sRGB", srgb_intent, 1);
	chunk(out.f, "IDAT", z, zp);
	chunk(out.f, "IEND", NULL, 0);
	free(z);
	return cli_output_commit(&out, err, errlen);
}

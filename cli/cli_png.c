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

/* A stored-block zlib stream written straight to the file, one row at a
 * time: the stream's length is known up front (2 + raw + 5 per block + 4),
 * so the IDAT chunk's header is written first and its CRC-32 and the
 * Adler-32 are kept running; nothing image-sized is held. */
struct zstream {
	FILE *f;
	uint32_t crc, adler;
	size_t raw, off;             /* filtered bytes in all, and so far */
	size_t block_left;           /* bytes left in the current stored block */
};

static void z_put(struct zstream *z, const uint8_t *p, size_t n)
{
	fwrite(p, 1, n, z->f);
	z->crc = cli_crc32(z->crc, p, n);
}

/* Appends filtered bytes: block headers where a block starts. */
static void z_data(struct zstream *z, const uint8_t *p, size_t n)
{
	while (n) {
		if (!z->block_left) {
			size_t m = z->raw - z->off < 65535 ? z->raw - z->off : 65535;
			uint8_t h[5] = { (uint8_t)(z->off + m == z->raw), /* BFINAL, BTYPE 00 */
					 (uint8_t)m, (uint8_t)(m >> 8), (uint8_t)~m, (uint8_t)(~m >> 8) };
			z_put(z, h, 5);
			z->block_left = m;
		}
		size_t k = n < z->block_left ? n : z->block_left;
		z_put(z, p, k);
		z->adler = cli_adler32(z->adler, p, k);
		z->off += k;
		z->block_left -= k;
		p += k;
		n -= k;
	}
}

int cli_png_write_rows(const char *path, uint32_t width, uint32_t height, unsigned channels,
		       cli_png_row_fn row_fn, void *ctx, char *err, size_t errlen)
{
	if (width == 0 || height == 0 || (channels != 1 && channels != 3)) {
		snprintf(err, errlen, "%s: bad image shape %ux%u x %u", path, width, height, channels);
		return -1;
	}
	size_t row = (size_t)width * channels + 1;
	size_t raw = row * height;
	size_t nblocks = (raw + 65534) / 65535;
	uint64_t zlen = 2 + (uint64_t)raw + 5 * (uint64_t)nblocks + 4;
	if (zlen > 0x7fffffffu) {
		snprintf(err, errlen, "%s: a %ux%u image is beyond a PNG chunk (%llu bytes, limit 2^31 - 1)",
			 path, width, height, (unsigned long long)zlen);
		return -1;
	}
	uint8_t *buf = malloc(row);
	if (!buf) {
		snprintf(err, errlen, "%s: out of memory for a %ux%u image row", path, width, height);
		return -1;
	}
	struct cli_output out;
	if (cli_output_open(&out, path, err, errlen) < 0) {
		free(buf);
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

	uint8_t hdr[8];
	be32(hdr, (uint32_t)zlen);
	memcpy(hdr + 4, "IDAT", 4);
	fwrite(hdr, 1, 8, out.f);
	struct zstream z = { out.f, cli_crc32(0, hdr + 4, 4), 1, raw, 0, 0 };
	static const uint8_t zhdr[2] = { 0x78, 0x01 };  /* CM 8, CINFO 7; FLEVEL 0, 0x7801 % 31 == 0 */
	z_put(&z, zhdr, 2);
	for (uint32_t y = 0; y < height; y++) {
		if (cli_interrupted())
			break;   /* the commit below refuses and removes the file */
		buf[0] = 0;   /* filter type None */
		row_fn(ctx, y, buf + 1);
		z_data(&z, buf, row);
	}
	free(buf);
	uint8_t a[4], c[4];
	be32(a, z.adler);
	z_put(&z, a, 4);
	be32(c, z.crc);
	fwrite(c, 1, 4, out.f);
	chunk(out.f, "IEND", NULL, 0);
	return cli_output_commit(&out, err, errlen);
}

struct plain_rows {
	const uint8_t *pixels;
	size_t stride;
};

static void plain_row(void *ctx, uint32_t y, uint8_t *row)
{
	const struct plain_rows *p = ctx;
	memcpy(row, p->pixels + (size_t)y * p->stride, p->stride);
}

int cli_png_write(const char *path, const uint8_t *pixels, uint32_t width,
		  uint32_t height, unsigned channels, char *err, size_t errlen)
{
	struct plain_rows p = { pixels, (size_t)width * channels };
	return cli_png_write_rows(path, width, height, channels, plain_row, &p, err, errlen);
}

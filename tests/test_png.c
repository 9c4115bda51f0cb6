/*
 * test_png.c — the PNG writer: chunk CRCs, IHDR, and the zlib stream decoded
 * here (header, stored deflate blocks with LEN/NLEN, Adler-32) and compared
 * with the pixels written. The writer emits stored blocks only; a block of
 * another type fails the test rather than being skipped.
 */
#include <stdlib.h>
#include <string.h>

#include "cli_png.h"
#include "test.h"

static uint32_t rd32(const uint8_t *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* Inflates a zlib stream of stored blocks into out (cap bytes); returns the
 * length or -1 on any format error. */
static long inflate_stored(const uint8_t *z, size_t n, uint8_t *out, size_t cap)
{
	if (n < 6 || (z[0] & 0x0f) != 8 || ((z[0] << 8) | z[1]) % 31 != 0 || (z[1] & 0x20))
		return -1;
	size_t p = 2, o = 0;
	for (;;) {
		if (p + 5 > n)
			return -1;
		int final = z[p] & 1, type = (z[p] >> 1) & 3;
		if (type != 0)
			return -1;
		unsigned len = z[p + 1] | z[p + 2] << 8, nlen = z[p + 3] | z[p + 4] << 8;
		if ((len ^ 0xffff) != nlen || p + 5 + len > n || o + len > cap)
			return -1;
		memcpy(out + o, z + p + 5, len);
		o += len;
		p += 5 + len;
		if (final)
			break;
	}
	if (p + 4 != n || rd32(z + p) != cli_adler32(1, out, o))
		return -1;
	return (long)o;
}

TEST(checksums_known_values)
{
	CHECK_EQ(cli_crc32(0, (const uint8_t *)"123456789", 9), 0xcbf43926u);
	CHECK_EQ(cli_adler32(1, (const uint8_t *)"Wikipedia", 9), 0x11e60398u);
	/* incremental == one shot */
	CHECK_EQ(cli_crc32(cli_crc32(0, (const uint8_t *)"1234", 4), (const uint8_t *)"56789", 5),
		 0xcbf43926u);
}

static void roundtrip(uint32_t w, uint32_t h, unsigned ch)
{
	const char *dir = test_tmpdir("png");
	char path[1100];
	snprintf(path, sizeof(path), "%s/t.png", dir);
	size_t npx = (size_t)w * h * ch;
	uint8_t *px = malloc(npx);
	for (size_t i = 0; i < npx; i++)
		px[i] = (uint8_t)(i * 7 + (i >> 9));
	char err[300];
	if (!CHECK(cli_png_write(path, px, w, h, ch, err, sizeof(err)) == 0)) {
		free(px);
		return;
	}
	CHECK(!test_file_exists(strcat(strcpy((char[1200]){ 0 }, path), ".tmp")));
	size_t len;
	uint8_t *f = (uint8_t *)test_read_file(path, &len);
	if (!CHECK(f != NULL) || !CHECK(len > 8 && memcmp(f, "\x89PNG\r\n\x1a\n", 8) == 0)) {
		free(f);
		free(px);
		return;
	}
	uint8_t *idat = malloc(len);
	size_t idat_len = 0, p = 8;
	int chunks = 0, saw_end = 0, bad_crc = 0;
	while (p + 12 <= len) {
		uint32_t n = rd32(f + p);
		if (p + 12 + n > len)
			break;
		const uint8_t *type = f + p + 4;
		bad_crc |= cli_crc32(0, type, 4 + n) != rd32(f + p + 8 + n);
		if (chunks == 0) {
			CHECK(memcmp(type, "IHDR", 4) == 0);
			CHECK_EQ(rd32(f + p + 8), w);
			CHECK_EQ(rd32(f + p + 12), h);
			CHECK_EQ(f[p + 16], 8);
			CHECK_EQ(f[p + 17], ch == 3 ? 2 : 0);
		}
		if (memcmp(type, "IDAT", 4) == 0) {
			memcpy(idat + idat_len, f + p + 8, n);
			idat_len += n;
		}
		saw_end |= memcmp(type, "IEND", 4) == 0;
		chunks++;
		p += 12 + n;
	}
	CHECK(!bad_crc);
	CHECK(saw_end && p == len);
	size_t raw_cap = (w * ch + 1) * (size_t)h;
	uint8_t *raw = malloc(raw_cap + 1);
	long got = inflate_stored(idat, idat_len, raw, raw_cap + 1);
	if (CHECK(got == (long)raw_cap)) {
		int bad = 0;
		for (uint32_t y = 0; y < h; y++) {
			bad |= raw[y * (w * ch + 1)] != 0;
			bad |= memcmp(raw + y * (w * ch + 1) + 1, px + (size_t)y * w * ch, w * ch) != 0;
		}
		CHECK(!bad);
	}
	free(raw);
	free(idat);
	free(f);
	free(px);
}

TEST(png_writer_round_trip)
{
	roundtrip(3, 2, 3);
	roundtrip(1, 1, 1);
	roundtrip(300, 250, 3);   /* > 65535 bytes: several stored blocks */
	char err[300];
	uint8_t px[3] = { 0 };
	CHECK(cli_png_write("/nonexistent-dir/x.png", px, 1, 1, 3, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "cannot write");
}

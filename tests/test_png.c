/*
 * test_png.c — the PNG writer: chunk CRCs, IHDR, and the zlib stream decoded
 * here by an inflater of the test's own (stored, fixed and dynamic blocks,
 * every code checked complete, distances inside the output, Adler-32), the
 * row filters undone, and compared with the pixels written.
 */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "cli_png.h"
#include "test.h"

static uint32_t rd32(const uint8_t *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* --- an inflater of the test's own (RFC 1950, 1951): stored, fixed and
 * dynamic blocks, every format check a decoder makes --- */

struct bits {
	const uint8_t *z;
	size_t n, p;
	unsigned bit;
	bool bad;
};

static unsigned getb(struct bits *b, unsigned n)
{
	unsigned v = 0;
	for (unsigned i = 0; i < n; i++) {
		if (b->p >= b->n) {
			b->bad = true;
			return 0;
		}
		v |= (unsigned)((b->z[b->p] >> b->bit) & 1u) << i;
		if (++b->bit == 8) {
			b->bit = 0;
			b->p++;
		}
	}
	return v;
}

struct huff {
	uint16_t count[16], sym[320];
};

/* Canonical code from lengths; -1 when over-subscribed (an incomplete
 * code is allowed only for one code of one bit, as zlib's inflate does). */
static int huff_build(struct huff *h, const uint8_t *len, unsigned n)
{
	uint16_t offs[16];
	memset(h->count, 0, sizeof(h->count));
	for (unsigned i = 0; i < n; i++)
		h->count[len[i]]++;
	h->count[0] = 0;
	int left = 1;
	for (unsigned b = 1; b < 16; b++) {
		left = left * 2 - h->count[b];
		if (left < 0)
			return -1;
	}
	offs[1] = 0;
	for (unsigned b = 1; b < 15; b++)
		offs[b + 1] = (uint16_t)(offs[b] + h->count[b]);
	for (unsigned i = 0; i < n; i++)
		if (len[i])
			h->sym[offs[len[i]]++] = (uint16_t)i;
	return left;   /* 0: complete */
}

static int huff_decode(struct bits *b, const struct huff *h)
{
	int code = 0, first = 0, index = 0;
	for (unsigned l = 1; l < 16; l++) {
		code |= (int)getb(b, 1);
		int count = h->count[l];
		if (code - count < first)
			return h->sym[index + (code - first)];
		index += count;
		first += count;
		first <<= 1;
		code <<= 1;
	}
	b->bad = true;
	return -1;
}

static const uint16_t t_lbase[29] = { 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
				      35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258 };
static const uint8_t t_lext[29] = { 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2,
				    3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0 };
static const uint16_t t_dbase[30] = { 1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193,
				      257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145,
				      8193, 12289, 16385, 24577 };
static const uint8_t t_dext[30] = { 0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8,
				    9, 9, 10, 10, 11, 11, 12, 12, 13, 13 };

/* Inflates a zlib stream into out (cap bytes); the length, or -1 on any
 * format error; *dynamic counts the dynamic blocks. */
static long inflate_zlib(const uint8_t *z, size_t n, uint8_t *out, size_t cap, int *dynamic)
{
	*dynamic = 0;
	if (n < 6 || (z[0] & 0x0f) != 8 || ((z[0] << 8) | z[1]) % 31 != 0 || (z[1] & 0x20))
		return -1;
	struct bits b = { z, n - 4, 2, 0, false };
	size_t o = 0;
	int final;
	do {
		final = (int)getb(&b, 1);
		unsigned type = getb(&b, 2);
		if (type == 0) {
			if (b.bit) {
				b.bit = 0;
				b.p++;
			}
			if (b.p + 4 > b.n)
				return -1;
			unsigned len = b.z[b.p] | b.z[b.p + 1] << 8, nlen = b.z[b.p + 2] | b.z[b.p + 3] << 8;
			if ((len ^ 0xffff) != nlen || b.p + 4 + len > b.n || o + len > cap)
				return -1;
			memcpy(out + o, b.z + b.p + 4, len);
			o += len;
			b.p += 4 + len;
			continue;
		}
		if (type == 3)
			return -1;
		struct huff lh, dh;
		uint8_t lens[320];
		if (type == 1) {
			for (unsigned i = 0; i < 288; i++)
				lens[i] = i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8;
			huff_build(&lh, lens, 288);
			for (unsigned i = 0; i < 30; i++)
				lens[i] = 5;
			huff_build(&dh, lens, 30);
		} else {
			(*dynamic)++;
			unsigned hlit = getb(&b, 5) + 257, hdist = getb(&b, 5) + 1, hclen = getb(&b, 4) + 4;
			static const uint8_t ord[19] = { 16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13,
							 2, 14, 1, 15 };
			uint8_t cl[19] = { 0 };
			for (unsigned i = 0; i < hclen; i++)
				cl[ord[i]] = (uint8_t)getb(&b, 3);
			struct huff ch;
			if (hlit > 286 || hdist > 30 || huff_build(&ch, cl, 19) != 0)
				return -1;
			unsigned i = 0;
			while (i < hlit + hdist && !b.bad) {
				int sym = huff_decode(&b, &ch);
				if (sym < 16) {
					lens[i++] = (uint8_t)sym;
					continue;
				}
				unsigned rep = sym == 16 ? 3 + getb(&b, 2) : sym == 17 ? 3 + getb(&b, 3) : 11 + getb(&b, 7);
				if ((sym == 16 && i == 0) || i + rep > hlit + hdist)
					return -1;
				uint8_t v = sym == 16 ? lens[i - 1] : 0;
				while (rep--)
					lens[i++] = v;
			}
			if (b.bad || !lens[256])
				return -1;
			int cl_left = huff_build(&lh, lens, hlit), dl_left = huff_build(&dh, lens + hlit, hdist);
			if (cl_left != 0 || dl_left < 0)
				return -1;
		}
		for (;;) {
			int sym = huff_decode(&b, &lh);
			if (b.bad || sym < 0)
				return -1;
			if (sym < 256) {
				if (o == cap)
					return -1;
				out[o++] = (uint8_t)sym;
				continue;
			}
			if (sym == 256)
				break;
			sym -= 257;
			if (sym >= 29)
				return -1;
			unsigned len = t_lbase[sym] + getb(&b, t_lext[sym]);
			int ds = huff_decode(&b, &dh);
			if (ds < 0 || ds >= 30)
				return -1;
			unsigned dist = t_dbase[ds] + getb(&b, t_dext[ds]);
			if (b.bad || dist > o || o + len > cap)
				return -1;
			for (unsigned k = 0; k < len; k++, o++)
				out[o] = out[o - dist];
		}
	} while (!final && !b.bad);
	if (b.bad)
		return -1;
	size_t end = b.p + (b.bit ? 1 : 0);
	if (end != n - 4 || rd32(z + end) != cli_adler32(1, out, o))
		return -1;
	return (long)o;
}

/* Undoes the PNG row filters in place of the raw stream: row y's bytes into
 * px; false on a bad filter type. */
static bool unfilter(const uint8_t *raw, uint32_t w, uint32_t h, unsigned ch, uint8_t *px)
{
	size_t row = (size_t)w * ch;
	for (uint32_t y = 0; y < h; y++) {
		const uint8_t *f = raw + y * (row + 1);
		uint8_t *cur = px + y * row;
		const uint8_t *prev = y ? cur - row : NULL;
		if (f[0] > 4)
			return false;
		for (size_t i = 0; i < row; i++) {
			int a = i >= ch ? cur[i - ch] : 0, b = prev ? prev[i] : 0, c = i >= ch && prev ? prev[i - ch] : 0;
			int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
			int pred = f[0] == 0 ? 0 : f[0] == 1 ? a : f[0] == 2 ? b : f[0] == 3 ? (a + b) / 2
				 : (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
			cur[i] = (uint8_t)(f[1 + i] + pred);
		}
	}
	return true;
}

TEST(checksums_known_values)
{
	CHECK_EQ(cli_crc32(0, (const uint8_t *)"123456789", 9), 0xcbf43926u);
	CHECK_EQ(cli_adler32(1, (const uint8_t *)"Wikipedia", 9), 0x11e60398u);
	/* incremental == one shot */
	CHECK_EQ(cli_crc32(cli_crc32(0, (const uint8_t *)"1234", 4), (const uint8_t *)"56789", 5),
		 0xcbf43926u);
}

static void roundtrip_px(uint32_t w, uint32_t h, unsigned ch, const uint8_t *src, size_t *compressed);

static void roundtrip(uint32_t w, uint32_t h, unsigned ch)
{
	size_t npx = (size_t)w * h * ch;
	uint8_t *px = malloc(npx);
	for (size_t i = 0; i < npx; i++)
		px[i] = (uint8_t)(i * 7 + (i >> 9));
	roundtrip_px(w, h, ch, px, NULL);
	free(px);
}

/* Writes src through the PNG writer and reads it back through the test's
 * own inflater and unfilter; *compressed: the zlib stream's bytes. */
static void roundtrip_px(uint32_t w, uint32_t h, unsigned ch, const uint8_t *src, size_t *compressed)
{
	const char *dir = test_tmpdir("png");
	char path[1100];
	snprintf(path, sizeof(path), "%s/t.png", dir);
	size_t npx = (size_t)w * h * ch;
	const uint8_t *px = src;
	char err[300];
	if (!CHECK(cli_png_write(path, px, w, h, ch, err, sizeof(err)) == 0))
		return;
	CHECK(!test_file_exists(strcat(strcpy((char[1200]){ 0 }, path), ".tmp")));
	size_t len;
	uint8_t *f = (uint8_t *)test_read_file(path, &len);
	if (!CHECK(f != NULL) || !CHECK(len > 8 && memcmp(f, "\x89PNG\r\n\x1a\n", 8) == 0)) {
		free(f);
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
	uint8_t *raw = malloc(raw_cap + 1), *back = malloc(npx);
	int dyn = 0;
	long got = inflate_zlib(idat, idat_len, raw, raw_cap + 1, &dyn);
	if (CHECK(got == (long)raw_cap)) {
		CHECK(dyn >= 1);   /* compressed, not stored */
		CHECK(unfilter(raw, w, h, ch, back) && memcmp(back, px, npx) == 0);
	}
	if (compressed)
		*compressed = idat_len;
	free(back);
	free(raw);
	free(idat);
	free(f);
}

TEST(png_writer_round_trip)
{
	roundtrip(3, 2, 3);
	roundtrip(1, 1, 1);
	roundtrip(300, 250, 3);   /* > 64 KB: several IDAT chunks, window slides */
	roundtrip(1000, 700, 1);  /* > 2 x 32 KB windows and > 16384 symbols: several blocks */
	/* compressible content compresses: a smooth gradient, a checker, noise */
	uint32_t w = 512, h = 384;
	uint8_t *img = malloc((size_t)w * h * 3);
	uint32_t seed = 1;
	for (int kind = 0; kind < 3; kind++) {
		for (uint32_t y = 0; y < h; y++)
			for (uint32_t x = 0; x < w; x++)
				for (int c = 0; c < 3; c++) {
					seed = seed * 1103515245u + 12345u;
					img[((size_t)y * w + x) * 3 + c] =
						kind == 0 ? (uint8_t)(x / 2 + y / 3 + c * 20)
						: kind == 1 ? (uint8_t)((((x / 16) ^ (y / 16)) & 1) ? 230 : 20)
						: (uint8_t)(seed >> 24);
				}
		size_t z = 0;
		roundtrip_px(w, h, 3, img, &z);
		size_t raw = (size_t)w * h * 3;
		if (kind < 2)
			CHECK(z < raw / 20);     /* smooth and flat images: < 5% */
		else
			CHECK(z < raw + raw / 50);   /* noise: at most 2% over */
	}
	free(img);
	char err[300];
	uint8_t px[3] = { 0 };
	CHECK(cli_png_write("/nonexistent-dir/x.png", px, 1, 1, 3, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "cannot write");
}

#include "cli_svg.h"

/* Plots that do not exaggerate: a positive metric's axis starts at zero,
 * a narrow band far from zero is drawn as a broken axis, said in the label;
 * a scatter marks its Pareto front. */
TEST(svg_axes_start_at_zero_or_say_they_are_broken)
{
	struct cli_svg_chart *c = calloc(1, sizeof(*c));
	char *text = NULL;
	size_t len = 0;
	snprintf(c->ylabel, sizeof(c->ylabel), "dram.bytes_per_pixel");
	c->n_series = 1;
	c->s[0].n = 3;
	const double ys[3] = { 8.38, 8.50, 8.58 }, ys2[3] = { 2, 6, 10 };
	for (int i = 0; i < 3; i++) {
		c->s[0].x[i] = i + 1;
		c->s[0].y[i] = ys[i];
	}
	FILE *f = open_memstream(&text, &len);
	cli_svg_write(f, c);
	fclose(f);
	CHECK_CONTAINS(text, "(axis from 8.3");
	CHECK_CONTAINS(text, "not 0)");
	free(text);
	for (int i = 0; i < 3; i++)
		c->s[0].y[i] = ys2[i];
	f = open_memstream(&text, &len);
	cli_svg_write(f, c);
	fclose(f);
	CHECK(strstr(text, "axis from") == NULL);
	CHECK_CONTAINS(text, "text-anchor=\"end\">0</text>");   /* the zero tick */
	free(text);
	/* scatter: (1, 10) (2, 30) (3, 20) (4, 40): the front is 10, 30, 40 */
	c->scatter = true;
	c->s[0].n = 4;
	const double sx[4] = { 1, 2, 3, 4 }, sy[4] = { 10, 30, 20, 40 };
	for (int i = 0; i < 4; i++) {
		c->s[0].x[i] = sx[i];
		c->s[0].y[i] = sy[i];
	}
	f = open_memstream(&text, &len);
	cli_svg_write(f, c);
	fclose(f);
	CHECK_CONTAINS(text, "the Pareto front");
	const char *pl = strstr(text, "stroke-dasharray");
	int pts = 0;
	if (CHECK(pl != NULL)) {
		const char *q = strstr(pl, "points=\"") + 8;
		for (; *q != '"'; q++)
			pts += *q == ',';
	}
	CHECK_EQ(pts, 3);
	free(text);
	free(c);
}

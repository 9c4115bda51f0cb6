/* cli_pngread.c — PNG input of tmusim's own PNGs (cli_pngread.h). */
#include "cli_pngread.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_png.h"

static uint32_t rd32(const uint8_t *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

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


#define PNG_MAX_DIM 16384u
#define PNG_MAX_FILE (1u << 30)

int cli_png_read(const char *path, uint8_t **pixels, uint32_t *width, uint32_t *height,
		 unsigned *channels, char *err, size_t errlen)
{
	*pixels = NULL;
	struct stat sb;
	if (stat(path, &sb) != 0) {
		snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
		return -1;
	}
	if (!S_ISREG(sb.st_mode) || sb.st_size < 8 || (uint64_t)sb.st_size > PNG_MAX_FILE) {
		snprintf(err, errlen, "%s: not a PNG file tmusim can read (%s)", path,
			 S_ISDIR(sb.st_mode) ? "a folder" : "size");
		return -1;
	}
	FILE *f = fopen(path, "rb");
	size_t len = (size_t)sb.st_size;
	uint8_t *d = f ? malloc(len) : NULL, *idat = d ? malloc(len) : NULL, *raw = NULL, *px = NULL;
	int rc = -1;
	if (!f || !d || !idat || fread(d, 1, len, f) != len) {
		snprintf(err, errlen, "%s: %s", path, !f ? strerror(errno) : "read error or out of memory");
		goto out;
	}
	if (memcmp(d, "\x89PNG\r\n\x1a\n", 8) != 0) {
		snprintf(err, errlen, "%s: byte 0: not a PNG (bad signature)", path);
		goto out;
	}
	size_t p = 8, idat_len = 0;
	uint32_t w = 0, h = 0;
	unsigned ch = 0;
	bool end = false;
	while (p + 12 <= len && !end) {
		uint32_t n = rd32(d + p);
		if (n > len - p - 12) {
			snprintf(err, errlen, "%s: byte %zu: chunk past the end of the file", path, p);
			goto out;
		}
		const uint8_t *type = d + p + 4, *data = d + p + 8;
		if (cli_crc32(0, type, 4 + n) != rd32(d + p + 8 + n)) {
			snprintf(err, errlen, "%s: byte %zu: chunk CRC mismatch", path, p);
			goto out;
		}
		if (!memcmp(type, "IHDR", 4)) {
			if (n != 13 || data[8] != 8 || (data[9] != 0 && data[9] != 2) || data[10] || data[11] ||
			    data[12]) {
				snprintf(err, errlen, "%s: IHDR: not 8-bit grey or RGB without interlace (tmusim's PNGs are)", path);
				goto out;
			}
			w = rd32(data);
			h = rd32(data + 4);
			ch = data[9] == 2 ? 3 : 1;
			if (w < 1 || h < 1 || w > PNG_MAX_DIM || h > PNG_MAX_DIM) {
				snprintf(err, errlen, "%s: IHDR: size %ux%u out of range (1..%u)", path, w, h, PNG_MAX_DIM);
				goto out;
			}
		} else if (!memcmp(type, "IDAT", 4)) {
			memcpy(idat + idat_len, data, n);
			idat_len += n;
		} else if (!memcmp(type, "IEND", 4)) {
			end = true;
		}
		p += 12 + n;
	}
	if (!w || !end) {
		snprintf(err, errlen, "%s: %s", path, !w ? "no IHDR chunk" : "no IEND chunk (truncated)");
		goto out;
	}
	size_t row = (size_t)w * ch, need = (row + 1) * h;
	raw = malloc(need + 1);
	px = malloc(row * h);
	if (!raw || !px) {
		snprintf(err, errlen, "%s: out of memory for a %ux%u image", path, w, h);
		goto out;
	}
	int dyn;
	long got = inflate_zlib(idat, idat_len, raw, need + 1, &dyn);
	if (got != (long)need || !unfilter(raw, w, h, ch, px)) {
		snprintf(err, errlen, "%s: bad image data (%s)", path,
			 got < 0 ? "the zlib stream does not decode" : got != (long)need ? "wrong size" : "bad row filter");
		goto out;
	}
	*pixels = px;
	px = NULL;
	*width = w;
	*height = h;
	*channels = ch;
	rc = 0;
out:
	if (f)
		fclose(f);
	free(d);
	free(idat);
	free(raw);
	free(px);
	return rc;
}

/*
 * tmu_image.c — netpbm (P5, P6, P7) parsing with strict size checks.
 */
#include "tmu_image.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "tmusim_alloc.h"

struct cursor {
	const uint8_t *buf;
	size_t len, pos;
};

static int is_space(int c)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* Skips whitespace and '#' comments (to end of line). */
static void skip_ws(struct cursor *c)
{
	while (c->pos < c->len) {
		int ch = c->buf[c->pos];
		if (ch == '#') {
			while (c->pos < c->len && c->buf[c->pos] != '\n')
				c->pos++;
		} else if (is_space(ch)) {
			c->pos++;
		} else {
			break;
		}
	}
}

/* Reads a decimal number of at most 9 digits (so no overflow). */
static int read_uint(struct cursor *c, uint32_t *out, const char *what,
		     char *err, size_t errlen)
{
	skip_ws(c);
	size_t start = c->pos;
	uint32_t v = 0;
	while (c->pos < c->len && c->buf[c->pos] >= '0' && c->buf[c->pos] <= '9') {
		if (c->pos - start >= 9) {
			snprintf(err, errlen, "byte %zu: %s has too many digits", start, what);
			return -1;
		}
		v = v * 10 + (uint32_t)(c->buf[c->pos] - '0');
		c->pos++;
	}
	if (c->pos == start) {
		if (c->pos >= c->len)
			snprintf(err, errlen, "byte %zu: truncated header (expected %s)", c->pos, what);
		else
			snprintf(err, errlen, "byte %zu: expected %s, got '%c'", c->pos, what,
				 (c->buf[c->pos] >= 32 && c->buf[c->pos] < 127) ? c->buf[c->pos] : '?');
		return -1;
	}
	*out = v;
	return 0;
}

/* Copies the next whitespace-delimited token of a PAM header line. */
static int read_token(struct cursor *c, char *tok, size_t toklen)
{
	while (c->pos < c->len && (c->buf[c->pos] == ' ' || c->buf[c->pos] == '\t'))
		c->pos++;
	size_t n = 0;
	while (c->pos < c->len && !is_space(c->buf[c->pos])) {
		if (n + 1 >= toklen)
			return -1;
		tok[n++] = (char)c->buf[c->pos++];
	}
	tok[n] = '\0';
	return n ? 0 : -1;
}

static int check_raster(uint32_t w, uint32_t h, uint32_t maxval, unsigned depth,
			size_t avail, size_t pos, char *err, size_t errlen)
{
	char why[160];
	if (tmu_texture_size_check(w, h, why, sizeof(why)) < 0) {
		snprintf(err, errlen, "image header: %s", why);
		return -1;
	}
	if (maxval != 255) {
		snprintf(err, errlen, "image header: max value %u not supported (expected 255)",
			 maxval);
		return -1;
	}
	uint64_t need = (uint64_t)w * h * depth;   /* < 2^30: checked above */
	if (need > avail) {
		snprintf(err, errlen,
			 "byte %zu: truncated raster (%ux%u x %u needs %llu bytes, file has %zu)",
			 pos, w, h, depth, (unsigned long long)need, avail);
		return -1;
	}
	return 0;
}

/* Expands depth-channel samples into 1 or 4 channels. */
static int fill_image(struct tmu_image *img, const uint8_t *src, uint32_t w, uint32_t h,
		      unsigned depth, char *err, size_t errlen)
{
	unsigned ch = depth == 1 ? 1 : 4;
	size_t n = (size_t)w * h;
	uint8_t *px = tmusim_malloc(n * ch);
	if (!px) {
		snprintf(err, errlen, "out of memory for a %ux%u image", w, h);
		return -1;
	}
	for (size_t i = 0; i < n; i++) {
		const uint8_t *s = src + i * depth;
		uint8_t *d = px + i * ch;
		switch (depth) {
		case 1: d[0] = s[0]; break;
		case 2: d[0] = d[1] = d[2] = s[0]; d[3] = s[1]; break;
		case 3: d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = 255; break;
		default: memcpy(d, s, 4); break;
		}
	}
	img->width = w;
	img->height = h;
	img->channels = ch;
	img->pixels = px;
	return 0;
}

static int parse_pam(struct cursor *c, struct tmu_image *img, char *err, size_t errlen)
{
	uint32_t w = 0, h = 0, depth = 0, maxval = 0;
	char tuple[32] = "";
	int have_w = 0, have_h = 0, have_d = 0, have_m = 0;
	for (;;) {
		/* Each header line: a keyword and its value, or a comment. */
		while (c->pos < c->len && is_space(c->buf[c->pos]))
			c->pos++;
		if (c->pos >= c->len) {
			snprintf(err, errlen, "byte %zu: truncated PAM header (no ENDHDR)", c->pos);
			return -1;
		}
		if (c->buf[c->pos] == '#') {
			while (c->pos < c->len && c->buf[c->pos] != '\n')
				c->pos++;
			continue;
		}
		size_t at = c->pos;
		char key[16];
		if (read_token(c, key, sizeof(key)) < 0) {
			snprintf(err, errlen, "byte %zu: bad PAM header keyword", at);
			return -1;
		}
		if (strcmp(key, "ENDHDR") == 0) {
			if (c->pos >= c->len || c->buf[c->pos] != '\n') {
				snprintf(err, errlen, "byte %zu: ENDHDR must end its line", c->pos);
				return -1;
			}
			c->pos++;
			break;
		}
		uint32_t *num = NULL;
		if (strcmp(key, "WIDTH") == 0) { num = &w; have_w = 1; }
		else if (strcmp(key, "HEIGHT") == 0) { num = &h; have_h = 1; }
		else if (strcmp(key, "DEPTH") == 0) { num = &depth; have_d = 1; }
		else if (strcmp(key, "MAXVAL") == 0) { num = &maxval; have_m = 1; }
		if (num) {
			if (read_uint(c, num, key, err, errlen) < 0)
				return -1;
		} else if (strcmp(key, "TUPLTYPE") == 0) {
			if (read_token(c, tuple, sizeof(tuple)) < 0) {
				snprintf(err, errlen, "byte %zu: bad TUPLTYPE", c->pos);
				return -1;
			}
		} else {
			snprintf(err, errlen, "byte %zu: unknown PAM header keyword '%s'", at, key);
			return -1;
		}
	}
	if (!have_w || !have_h || !have_d || !have_m) {
		snprintf(err, errlen, "PAM header: missing %s",
			 !have_w ? "WIDTH" : !have_h ? "HEIGHT" : !have_d ? "DEPTH" : "MAXVAL");
		return -1;
	}
	if (depth < 1 || depth > 4) {
		snprintf(err, errlen, "PAM header: DEPTH %u not supported (expected 1..4)", depth);
		return -1;
	}
	static const char *const tuples[5] = { "", "GRAYSCALE", "GRAYSCALE_ALPHA",
					       "RGB", "RGB_ALPHA" };
	if (tuple[0] && strcmp(tuple, tuples[depth]) != 0) {
		snprintf(err, errlen, "PAM header: TUPLTYPE %s does not match DEPTH %u (expected %s)",
			 tuple, depth, tuples[depth]);
		return -1;
	}
	if (check_raster(w, h, maxval, depth, c->len - c->pos, c->pos, err, errlen) < 0)
		return -1;
	return fill_image(img, c->buf + c->pos, w, h, depth, err, errlen);
}

int tmu_image_parse_netpbm(const uint8_t *buf, size_t len, struct tmu_image *img,
			   char *err, size_t errlen)
{
	memset(img, 0, sizeof(*img));
	struct cursor c = { buf, len, 0 };
	if (len < 2 || buf[0] != 'P' || (buf[1] != '5' && buf[1] != '6' && buf[1] != '7')) {
		snprintf(err, errlen, "byte 0: not a binary netpbm image (expected magic P5, P6 or P7)");
		return -1;
	}
	c.pos = 2;
	if (c.pos < len && !is_space(buf[c.pos])) {
		snprintf(err, errlen, "byte 2: expected whitespace after the magic");
		return -1;
	}
	if (buf[1] == '7')
		return parse_pam(&c, img, err, errlen);
	uint32_t w, h, maxval;
	if (read_uint(&c, &w, "width", err, errlen) < 0 ||
	    read_uint(&c, &h, "height", err, errlen) < 0 ||
	    read_uint(&c, &maxval, "max value", err, errlen) < 0)
		return -1;
	/* Exactly one whitespace byte separates the header from the raster. */
	if (c.pos >= len || !is_space(buf[c.pos])) {
		snprintf(err, errlen, "byte %zu: expected one whitespace byte before the raster",
			 c.pos);
		return -1;
	}
	c.pos++;
	unsigned depth = buf[1] == '5' ? 1 : 3;
	if (check_raster(w, h, maxval, depth, len - c.pos, c.pos, err, errlen) < 0)
		return -1;
	return fill_image(img, buf + c.pos, w, h, depth, err, errlen);
}

int tmu_image_load(const char *path, struct tmu_image *img, char *err, size_t errlen)
{
	char why[256];
	memset(img, 0, sizeof(*img));
	FILE *f = fopen(path, "rb");
	if (!f) {
		snprintf(err, errlen, "%s: cannot open (%s)", path, strerror(errno));
		return -1;
	}
	int rc = -1;
	uint8_t *buf = NULL;
	if (fseek(f, 0, SEEK_END) != 0)
		goto out_read_error;
	long size = ftell(f);
	if (size < 0 || fseek(f, 0, SEEK_SET) != 0)
		goto out_read_error;
	if ((unsigned long)size > TMU_IMAGE_MAX_FILE) {
		snprintf(err, errlen, "%s: file of %ld bytes is too large (limit %u)", path,
			 size, TMU_IMAGE_MAX_FILE);
		goto out_close;
	}
	buf = tmusim_malloc((size_t)size + 1);
	if (!buf) {
		snprintf(err, errlen, "%s: out of memory", path);
		goto out_close;
	}
	if (fread(buf, 1, (size_t)size, f) != (size_t)size)
		goto out_read_error;
	if (tmu_image_parse_netpbm(buf, (size_t)size, img, why, sizeof(why)) < 0) {
		snprintf(err, errlen, "%s: %s", path, why);
		goto out_close;
	}
	rc = 0;
	goto out_close;

out_read_error:
	snprintf(err, errlen, "%s: read error (%s)", path, strerror(errno));
out_close:
	tmusim_free(buf);
	fclose(f);
	return rc;
}

void tmu_image_free(struct tmu_image *img)
{
	if (!img)
		return;
	tmusim_free(img->pixels);
	img->pixels = NULL;
}

struct tmu_texture *tmu_texture_from_image(const struct tmu_image *img,
					   enum tmu_format format,
					   char *err, size_t errlen)
{
	struct tmu_texture *tex = tmu_texture_create(format, img->width, img->height, 0,
						     err, errlen);
	if (!tex)
		return NULL;
	size_t n = (size_t)img->width * img->height;
	uint8_t *d = tex->level[0].data;
	const float *srgb = tmu_srgb8_table(), *unorm = tmu_unorm8_table();
	for (size_t i = 0; i < n; i++) {
		const uint8_t *s = img->pixels + i * img->channels;
		if (format == TMU_FORMAT_RGBA16F) {
			/* an image file is sRGB-encoded: its linear values, as
			 * rgba8_srgb would decode them, rounded to halves */
			uint16_t *h = tmu_level_halves(&tex->level[0]) + 4 * i;
			bool grey = img->channels == 1;
			h[0] = tmu_float_to_half(srgb[s[0]]);
			h[1] = tmu_float_to_half(srgb[s[grey ? 0 : 1]]);
			h[2] = tmu_float_to_half(srgb[s[grey ? 0 : 2]]);
			h[3] = grey ? 0x3c00u : tmu_float_to_half(unorm[s[3]]);
			continue;
		}
		if (format == TMU_FORMAT_R8_UNORM) {
			d[i] = img->channels == 1 ? s[0]
				: (uint8_t)((2126u * s[0] + 7152u * s[1] + 722u * s[2] + 5000u) / 10000u);
		} else if (img->channels == 1) {
			d[4 * i] = d[4 * i + 1] = d[4 * i + 2] = s[0];
			d[4 * i + 3] = 255;
		} else {
			memcpy(d + 4 * i, s, 4);
		}
		if (format == TMU_FORMAT_RG8_UNORM) {   /* red and green; (r, g, 0, 1) */
			d[4 * i + 2] = 0;
			d[4 * i + 3] = 255;
		}
	}
	if (tmu_texture_build_mips(tex) < 0) {
		snprintf(err, errlen, "out of memory building mip levels");
		tmu_texture_destroy(tex);
		return NULL;
	}
	return tex;
}

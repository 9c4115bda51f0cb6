/* trace_capture.c — the reader of capture/'s format (trace_capture.h). */
#include "trace_capture.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "tmusim_alloc.h"
#include "trace_file.h"

#define MAX_DIM 16384u
#define MAX_LEVELS 15u

struct trace_capture {
	FILE *f;                         /* NULL: reading mem */
	const uint8_t *mem;
	size_t mem_len;
	uint64_t off;
	char name[1100];                 /* the stream, as messages name it */
	char dir[1100];
	struct trace_capture_texture *tex;
	uint32_t n_tex, cap_tex;
	struct trace_capture_sampler *smp;
	uint32_t n_smp, cap_smp;
	bool have_draw;
	struct trace_capture_draw draw;  /* the last DRAW: the quads' framebuffer */
};

static uint32_t le32(const uint8_t *p)
{
	return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

float trace_capture_f(uint32_t word)
{
	float f;
	memcpy(&f, &word, sizeof(f));
	return f;
}

/* Reads n bytes; returns how many there were. */
static size_t get(struct trace_capture *c, uint8_t *out, size_t n)
{
	size_t got;
	if (c->f) {
		got = fread(out, 1, n, c->f);
	} else {
		size_t left = c->off < c->mem_len ? c->mem_len - (size_t)c->off : 0;
		got = n < left ? n : left;
		memcpy(out, c->mem + c->off, got);
	}
	c->off += got;
	return got;
}

static struct trace_capture *finish_open(struct trace_capture *c, char *err, size_t errlen)
{
	uint8_t h[16];
	size_t got = get(c, h, sizeof(h));
	if (got < 8 || memcmp(h, TRACE_CAPTURE_MAGIC, 8) != 0) {
		snprintf(err, errlen, "%s: not a tmusim capture (expected the magic \"TMUSIMC\\0\" at byte 0)",
			 c->name);
	} else if (got < sizeof(h)) {
		snprintf(err, errlen, "%s: byte %zu: truncated header (16 bytes)", c->name, got);
	} else if (le32(h + 8) != TRACE_CAPTURE_VERSION) {
		snprintf(err, errlen, "%s: byte 8: capture version %u (this tmusim reads %d)", c->name,
			 le32(h + 8), TRACE_CAPTURE_VERSION);
	} else if (le32(h + 12) != 0) {
		snprintf(err, errlen, "%s: byte 12: flags %u (expected 0)", c->name, le32(h + 12));
	} else {
		return c;
	}
	trace_capture_close(c);
	return NULL;
}

struct trace_capture *trace_capture_open(const char *path, char *err, size_t errlen)
{
	struct trace_capture *c = tmusim_calloc(1, sizeof(*c));
	if (!c) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	size_t pl = strlen(path);
	if (pl >= 500) {
		snprintf(err, errlen, "%.60s...: capture path too long", path);
		tmusim_free(c);
		return NULL;
	}
	/* a folder, or its capture.tmc */
	struct stat sb;
	bool file = pl >= 4 && strcmp(path + pl - 4, ".tmc") == 0 &&
		    !(stat(path, &sb) == 0 && S_ISDIR(sb.st_mode));   /* a folder named *.tmc is one */
	if (file) {
		snprintf(c->name, sizeof(c->name), "%s", path);
		const char *slash = strrchr(path, '/');
		if (slash)
			snprintf(c->dir, sizeof(c->dir), "%.*s", (int)(slash - path), path);
		else
			snprintf(c->dir, sizeof(c->dir), ".");
		if (!c->dir[0])
			snprintf(c->dir, sizeof(c->dir), "/");
	} else {
		snprintf(c->dir, sizeof(c->dir), "%s", path);
		snprintf(c->name, sizeof(c->name), "%s%scapture.tmc", path,
			 pl && path[pl - 1] == '/' ? "" : "/");
	}
	c->f = fopen(c->name, "rb");
	if (!c->f) {
		snprintf(err, errlen, "%s: cannot open (%s)", c->name, strerror(errno));
		tmusim_free(c);
		return NULL;
	}
	return finish_open(c, err, errlen);
}

struct trace_capture *trace_capture_open_mem(const void *data, size_t len, const char *name,
					     char *err, size_t errlen)
{
	struct trace_capture *c = tmusim_calloc(1, sizeof(*c));
	if (!c) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	c->mem = data;
	c->mem_len = len;
	snprintf(c->name, sizeof(c->name), "%s", name);
	snprintf(c->dir, sizeof(c->dir), ".");
	return finish_open(c, err, errlen);
}

void trace_capture_close(struct trace_capture *c)
{
	if (!c)
		return;
	if (c->f)
		fclose(c->f);
	tmusim_free(c->tex);
	tmusim_free(c->smp);
	tmusim_free(c);
}

const char *trace_capture_dir(const struct trace_capture *c)
{
	return c->dir;
}

const char *trace_capture_name(const struct trace_capture *c)
{
	return c->name;
}

const struct trace_capture_texture *trace_capture_texture(const struct trace_capture *c, uint32_t id)
{
	return id < c->n_tex ? &c->tex[id] : NULL;
}

const struct trace_capture_sampler *trace_capture_sampler(const struct trace_capture *c, uint32_t id)
{
	return id < c->n_smp ? &c->smp[id] : NULL;
}

/* Grows a table to hold one more entry. */
static int grow(void **p, uint32_t *cap, uint32_t n, size_t size)
{
	if (n < *cap)
		return 0;
	uint32_t nc = *cap ? *cap * 2 : 16;
	void *q = tmusim_realloc(*p, (size_t)nc * size);
	if (!q)
		return -1;
	*p = q;
	*cap = nc;
	return 0;
}

static const uint32_t payload_bytes[6] = { 0, 4, 20, 128, 76, 276 };

/* A file name of the folder: a plain name ending in .dds, NUL padded. */
static bool safe_name(const uint8_t *p, size_t n, char *out)
{
	size_t len = strnlen((const char *)p, n);
	if (len == 0 || len == n)
		return false;
	for (size_t i = len; i < n; i++)
		if (p[i])
			return false;
	memcpy(out, p, len);
	out[len] = 0;
	if (strchr(out, '/') || strchr(out, '\\') || out[0] == '.' || len < 5 ||
	    strcmp(out + len - 4, ".dds") != 0)
		return false;
	for (size_t i = 0; i < len; i++)
		if ((unsigned char)out[i] < 0x20 || (unsigned char)out[i] >= 0x7f)
			return false;
	return true;
}

static int texture_chunk(struct trace_capture *c, const uint8_t *p, struct trace_capture_texture *t,
			 const char *at, char *err, size_t errlen)
{
	memset(t, 0, sizeof(*t));
	t->id = le32(p);
	t->type = le32(p + 4);
	t->width = le32(p + 8);
	t->height = le32(p + 12);
	t->depth = le32(p + 16);
	t->levels = le32(p + 20);
	uint32_t srgb = le32(p + 24);
	if (t->id != c->n_tex || t->id >= TRACE_CAPTURE_MAX_IDS) {
		snprintf(err, errlen, "%s: TEXTURE id %u (expected %u: ids count up from 0, at most %d)", at,
			 t->id, c->n_tex, TRACE_CAPTURE_MAX_IDS);
		return -1;
	}
	if (t->type >= TRACE_TEX_TYPE_COUNT) {
		snprintf(err, errlen, "%s: TEXTURE %u: type %u (expected 0 2d, 1 array, 2 cube, 3 3d)", at,
			 t->id, t->type);
		return -1;
	}
	bool ok = t->width >= 1 && t->width <= MAX_DIM && t->height >= 1 && t->height <= MAX_DIM &&
		  t->depth >= 1 && t->depth <= 2048 && t->levels >= 1 && t->levels <= MAX_LEVELS;
	if (ok && t->type == TRACE_TEX_2D)
		ok = t->depth == 1;
	if (ok && t->type == TRACE_TEX_CUBE)
		ok = t->depth == 6 && t->width == t->height;
	if (!ok) {
		snprintf(err, errlen, "%s: TEXTURE %u: bad size %ux%ux%u, %u levels (1..%u texels a side, a 2d depth 1, a cube 6 square faces, 1..%u levels)",
			 at, t->id, t->width, t->height, t->depth, t->levels, MAX_DIM, MAX_LEVELS);
		return -1;
	}
	if (srgb > 1 || le32(p + 28) != 0) {
		snprintf(err, errlen, "%s: TEXTURE %u: srgb %u, reserved %u (expected 0 or 1, and 0)", at,
			 t->id, srgb, le32(p + 28));
		return -1;
	}
	t->srgb = srgb;
	if (!safe_name(p + 32, 64, t->file)) {
		snprintf(err, errlen, "%s: TEXTURE %u: bad file name (a plain NAME.dds of the capture's folder, NUL padded)",
			 at, t->id);
		return -1;
	}
	size_t fl = strnlen((const char *)p + 96, 32);
	if (fl == 32) {
		snprintf(err, errlen, "%s: TEXTURE %u: format name not NUL terminated", at, t->id);
		return -1;
	}
	memcpy(t->format, p + 96, fl);
	t->format[fl] = 0;
	for (size_t i = 0; i < fl; i++)
		if ((unsigned char)t->format[i] < 0x20 || (unsigned char)t->format[i] >= 0x7f)
			t->format[i] = '?';
	if (grow((void **)&c->tex, &c->cap_tex, c->n_tex, sizeof(*c->tex)) < 0) {
		snprintf(err, errlen, "out of memory");
		return -1;
	}
	c->tex[c->n_tex++] = *t;
	return 0;
}

static int sampler_chunk(struct trace_capture *c, const uint8_t *p, struct trace_capture_sampler *s,
			 const char *at, char *err, size_t errlen)
{
	memset(s, 0, sizeof(*s));
	s->id = le32(p);
	for (int i = 0; i < 3; i++)
		s->wrap[i] = le32(p + 4 + 4 * i);
	s->min_img = le32(p + 16);
	s->min_mip = le32(p + 20);
	s->mag_img = le32(p + 24);
	s->max_aniso = le32(p + 28);
	s->lod_bias = trace_capture_f(le32(p + 32));
	s->min_lod = trace_capture_f(le32(p + 36));
	s->max_lod = trace_capture_f(le32(p + 40));
	for (int i = 0; i < 4; i++)
		s->border[i] = trace_capture_f(le32(p + 44 + 4 * i));
	uint32_t seamless = le32(p + 60), compare = le32(p + 64), normalized = le32(p + 68),
		 reserved = le32(p + 72);
	if (s->id != c->n_smp || s->id >= TRACE_CAPTURE_MAX_IDS) {
		snprintf(err, errlen, "%s: SAMPLER id %u (expected %u: ids count up from 0, at most %d)", at,
			 s->id, c->n_smp, TRACE_CAPTURE_MAX_IDS);
		return -1;
	}
	if (s->wrap[0] > 4 || s->wrap[1] > 4 || s->wrap[2] > 4 || s->min_img > 1 || s->min_mip > 2 ||
	    s->mag_img > 1 || s->max_aniso > 16 || seamless > 1 || compare > 1 || normalized > 1 ||
	    reserved) {
		snprintf(err, errlen, "%s: SAMPLER %u: a state out of range (wrap 0..4, filters 0..1, mip 0..2, max_aniso 0..16, flags 0..1, reserved 0)",
			 at, s->id);
		return -1;
	}
	/* lod clamps may be +-infinity in GL terms (+-1000 in Mesa's), never NaN */
	if (!isfinite(s->lod_bias) || isnan(s->min_lod) || isnan(s->max_lod) ||
	    !isfinite(s->border[0]) || !isfinite(s->border[1]) || !isfinite(s->border[2]) ||
	    !isfinite(s->border[3])) {
		snprintf(err, errlen, "%s: SAMPLER %u: lod bias, lod clamps or border not finite", at, s->id);
		return -1;
	}
	/* GL clamps the bias to MAX_TEXTURE_LOD_BIAS, softpipe's 16 */
	if (s->lod_bias < -16 || s->lod_bias > 16) {
		snprintf(err, errlen, "%s: SAMPLER %u: lod bias %g (expected -16..16, softpipe's MAX_TEXTURE_LOD_BIAS)",
			 at, s->id, (double)s->lod_bias);
		return -1;
	}
	s->seamless = seamless;
	s->compare = compare;
	s->normalized = normalized;
	if (grow((void **)&c->smp, &c->cap_smp, c->n_smp, sizeof(*c->smp)) < 0) {
		snprintf(err, errlen, "out of memory");
		return -1;
	}
	c->smp[c->n_smp++] = *s;
	return 0;
}

static int quad_chunk(struct trace_capture *c, const uint8_t *p, struct trace_capture_quad *q,
		      const char *at, char *err, size_t errlen)
{
	q->x0 = le32(p);
	q->y0 = le32(p + 4);
	q->texture = le32(p + 8);
	q->sampler = le32(p + 12);
	q->kind = p[16];
	q->mask = p[17];
	q->comp = p[18];
	for (int l = 0; l < 4; l++)
		for (int w = 0; w < TCL_WORDS; w++)
			q->word[l][w] = le32(p + 20 + 64 * l + 4 * w);
	if (!c->have_draw) {
		snprintf(err, errlen, "%s: QUAD before any DRAW", at);
		return -1;
	}
	bool no_smp = q->sampler == TRACE_CAPTURE_NO_SAMPLER && q->kind == 3;
	if (q->texture >= c->n_tex || (q->sampler >= c->n_smp && !no_smp)) {
		snprintf(err, errlen, "%s: QUAD names %s %u, not declared before it (%u textures, %u samplers so far)",
			 at, q->texture >= c->n_tex ? "texture" : "sampler",
			 q->texture >= c->n_tex ? q->texture : q->sampler, c->n_tex, c->n_smp);
		return -1;
	}
	for (int l = 0; l < 4; l++)
		if (q->mask >> l & 1 && q->word[l][TCL_OFFSETS] >> 24) {
			snprintf(err, errlen, "%s: QUAD lane %d: offsets word 0x%08x (bits 24-31 must be 0)", at, l,
				 q->word[l][TCL_OFFSETS]);
			return -1;
		}
	if (q->kind > 4 || q->mask == 0 || q->mask > 15 || q->comp > 3 || p[19] ||
	    (q->comp && q->kind != 4)) {
		snprintf(err, errlen, "%s: QUAD: kind %u, mask %u, comp %u, reserved %u (expected kind 0..4, mask 1..15, comp 0..3 for a gather, else 0, reserved 0)",
			 at, q->kind, q->mask, q->comp, p[19]);
		return -1;
	}
	for (int l = 0; l < 4; l++) {
		if (!(q->mask >> l & 1))
			continue;
		uint32_t x = q->x0 + (uint32_t)(l & 1), y = q->y0 + (uint32_t)(l >> 1);
		if (q->x0 >= MAX_DIM || q->y0 >= MAX_DIM || x >= c->draw.fb_width || y >= c->draw.fb_height) {
			snprintf(err, errlen, "%s: QUAD lane %d: pixel (%u, %u) outside the draw's %ux%u framebuffer",
				 at, l, x, y, c->draw.fb_width, c->draw.fb_height);
			return -1;
		}
		for (int w = 0; w < TCL_OFFSETS; w++) {
			bool ints = q->kind == 3 && w <= TCL_LOD;
			if (!ints && !isfinite(trace_capture_f(q->word[l][w]))) {
				static const char *const names[TCL_OFFSETS] = {
					"s", "t", "r", "layer", "lod", "dsdx", "dtdx", "drdx", "dsdy",
					"dtdy", "drdy", "red", "green", "blue", "alpha" };
				snprintf(err, errlen, "%s: QUAD lane %d: %s is not finite", at, l, names[w]);
				return -1;
			}
		}
	}
	return 0;
}

int trace_capture_next(struct trace_capture *c, struct trace_capture_chunk *ch, char *err,
		       size_t errlen)
{
	uint8_t b[8], p[276];
	memset(ch, 0, sizeof(*ch));
	ch->offset = c->off;
	size_t got = get(c, b, 8);
	if (got == 0)
		return 0;
	char at[1200];
	snprintf(at, sizeof(at), "%s: byte %llu", c->name, (unsigned long long)ch->offset);
	if (got < 8) {
		snprintf(err, errlen, "%s: truncated chunk header (8 bytes)", at);
		return -1;
	}
	uint32_t tag = le32(b), size = le32(b + 4);
	if (tag < 1 || tag > 5) {
		snprintf(err, errlen, "%s: unknown chunk tag %u (expected 1 FRAME, 2 DRAW, 3 TEXTURE, 4 SAMPLER, 5 QUAD)",
			 at, tag);
		return -1;
	}
	static const char *const names[6] = { "", "FRAME", "DRAW", "TEXTURE", "SAMPLER", "QUAD" };
	if (size != payload_bytes[tag]) {
		snprintf(err, errlen, "%s: %s chunk of %u bytes (expected %u)", at, names[tag], size,
			 payload_bytes[tag]);
		return -1;
	}
	if (get(c, p, size) != size) {
		snprintf(err, errlen, "%s: truncated %s chunk (%u bytes)", at, names[tag], size);
		return -1;
	}
	ch->tag = tag;
	switch (tag) {
	case TRACE_CAPTURE_FRAME:
		ch->u.frame = le32(p);
		if (ch->u.frame >= TRACE_MAX_FRAMES) {
			snprintf(err, errlen, "%s: FRAME %u (at most %u)", at, ch->u.frame, TRACE_MAX_FRAMES - 1);
			return -1;
		}
		return 1;
	case TRACE_CAPTURE_DRAW: {
		struct trace_capture_draw *d = &ch->u.draw;
		d->frame = le32(p);
		d->draw = le32(p + 4);
		d->fb_width = le32(p + 8);
		d->fb_height = le32(p + 12);
		d->target = le32(p + 16);
		if (d->frame >= TRACE_MAX_FRAMES || d->fb_width < 1 || d->fb_width > MAX_DIM ||
		    d->fb_height < 1 || d->fb_height > MAX_DIM || d->target > 1) {
			snprintf(err, errlen, "%s: DRAW: frame %u, framebuffer %ux%u, target %u (expected frame below %u, 1..%u a side, target 0 or 1)",
				 at, d->frame, d->fb_width, d->fb_height, d->target, TRACE_MAX_FRAMES, MAX_DIM);
			return -1;
		}
		c->draw = *d;
		c->have_draw = true;
		return 1;
	}
	case TRACE_CAPTURE_TEXTURE:
		return texture_chunk(c, p, &ch->u.texture, at, err, errlen) < 0 ? -1 : 1;
	case TRACE_CAPTURE_SAMPLER:
		return sampler_chunk(c, p, &ch->u.sampler, at, err, errlen) < 0 ? -1 : 1;
	default:
		return quad_chunk(c, p, &ch->u.quad, at, err, errlen) < 0 ? -1 : 1;
	}
}

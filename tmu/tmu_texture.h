/*
 * tmu_texture.h — a texture: format, mip chain, texel storage and decode.
 *
 * Models: a 2D texture as the texture unit sees it in memory: every level
 * stored in its encoded format (8-bit codes, or IEEE halves for RGBA16F;
 * as hardware stores mip levels), rows
 * tightly packed, level k of size max(1, W >> k) x max(1, H >> k) (GL). The
 * memory layout in bytes is memsim's business; this is only the content.
 * Mip levels are built by an area-weighted box filter in linear space, which
 * is the 2x2 box for even sizes and handles odd sizes exactly (each output
 * texel averages the input area it covers; docs/decisions.md). RGBA16F
 * levels average the halves' values in double and store them rounded to
 * float and then to the nearest half (ties to even), not clamped.
 * Types (docs/math.md 11): a 2D texture is one slice; a 2D array and a cube
 * map (6 faces, layers 0..5 = +X, -X, +Y, -Y, +Z, -Z) hold `layers` slices
 * of the same size at every level; a 3D texture's level k holds
 * max(1, D >> k) slices. A level's slices are stored one after another
 * (texel (x, y, z) at index (z * height + y) * width + x).
 * Leaves out: cube-map arrays; borders stored in the texture.
 */
#ifndef TMU_TEXTURE_H
#define TMU_TEXTURE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "tmu_bc.h"
#include "tmu_format.h"

#define TMU_MAX_LEVELS 16         /* enough for 32768 texels */
#define TMU_MAX_DIM    16384u     /* largest width or height accepted */
#define TMU_MAX_BYTES  (3ull << 29) /* largest texture, all levels at 4 B/texel: 1.5 GiB
                                      (RGBA16F: at its 8 B/texel) */

/* What a texture is: how its slices are addressed and filtered. */
enum tmu_tex_type {
	TMU_TEX_2D,
	TMU_TEX_2D_ARRAY,   /* layer chosen per request, never filtered across */
	TMU_TEX_CUBE,       /* 6 square faces; the request gives a direction */
	TMU_TEX_3D,         /* slices filtered like rows; mips reduce all three axes */
	TMU_TEX_TYPE_COUNT
};

extern const char *const tmu_tex_type_names[TMU_TEX_TYPE_COUNT];

#define TMU_MAX_LAYERS 2048u      /* array layers (GL's minimum MAX_ARRAY_TEXTURE_LAYERS) */
#define TMU_MAX_DEPTH  2048u      /* 3D depth (GL's minimum MAX_3D_TEXTURE_SIZE) */

struct tmu_level {
	uint32_t width, height;   /* texels, >= 1 */
	uint32_t depth;           /* slices at this level, >= 1: 1 (2D), layers
	                             (array), 6 (cube), max(1, D >> k) (3D) */
	uint8_t *data;            /* width * height * bytes-per-texel, row-major;
	                             RGBA16F: 4 uint16_t halves a texel (tmu_level_halves) */
};

/* An RGBA16F level's texels as halves, r g b a (the data is from malloc,
 * so aligned for uint16_t, and only ever accessed as uint16_t). */
static inline uint16_t *tmu_level_halves(const struct tmu_level *l)
{
	return (uint16_t *)(void *)l->data;
}

struct tmu_texture {
	enum tmu_format format;
	enum tmu_tex_type type;
	uint32_t width, height;   /* level 0, texels */
	uint32_t depth;           /* level 0's slices: 1, layers, 6 or the 3D depth */
	unsigned levels;          /* 1 .. TMU_MAX_LEVELS */
	struct tmu_level level[TMU_MAX_LEVELS];
	const float *decode;      /* colour-channel decode table of the format */
	const float *decode_alpha;/* alpha decode table (UNORM) */
	const double *decode_d, *decode_alpha_d;   /* the same, widened */
	enum tmu_compression compression; /* stored block-compressed: level data holds
	                             the decoded texels, memory holds 4x4 blocks */
};

/* Number of levels of a full chain down to 1x1: floor(log2(max(w, h))) + 1. */
unsigned tmu_full_levels(uint32_t width, uint32_t height);

/*
 * Checks that a texture of this size can be made: 1 <= w, h <= TMU_MAX_DIM and
 * the whole chain fits TMU_MAX_BYTES at 4 bytes a texel (tmu_texture_create
 * checks RGBA16F's 8). Returns 0, or -1 with a reason in err.
 */
int tmu_texture_size_check(uint32_t width, uint32_t height, char *err, size_t errlen);

/*
 * Allocates a zeroed texture with `levels` levels (0 = the full chain).
 * Returns NULL with a reason in err on a bad size or allocation failure.
 */
struct tmu_texture *tmu_texture_create(enum tmu_format format, uint32_t width,
				       uint32_t height, unsigned levels,
				       char *err, size_t errlen);
/*
 * The same for any type: `depth` is the array's layers, 6 for a cube map
 * (whose faces must be square), the 3D depth, 1 for 2D. The full chain of
 * a 3D texture reduces all three axes (floor(log2(max(w, h, d))) + 1).
 */
struct tmu_texture *tmu_texture_create_typed(enum tmu_format format, enum tmu_tex_type type,
					     uint32_t width, uint32_t height, uint32_t depth,
					     unsigned levels, char *err, size_t errlen);
void tmu_texture_destroy(struct tmu_texture *tex);

/*
 * Compresses every level (every slice of it) to c (BC1, BC3, BC7, BC4, BC5) and replaces the
 * texels by their decoded blocks, so the filters see exactly what the
 * hardware would (BC4: (r, 0, 0, 255), BC5: (r, g, 0, 255)).
 * Needs an RGBA8 texture. Returns 0, or -1 with a reason.
 */
int tmu_texture_compress(struct tmu_texture *tex, enum tmu_compression c, char *err, size_t errlen);

/* Rebuilds levels 1..levels-1 from level 0 (area box, linear space): each
 * slice of an array or cube on its own in 2D, a 3D texture's in x, y and z.
 * Returns 0, or -1 if scratch memory could not be allocated. */
int tmu_texture_build_mips(struct tmu_texture *tex);

/*
 * Decoded linear RGBA of one texel; x, y, z must already be wrapped into the
 * level (0 <= x < width, 0 <= y < height, 0 <= z < depth).
 */
static inline void tmu_texel_fetch_z(const struct tmu_texture *tex, unsigned level,
				     uint32_t x, uint32_t y, uint32_t z, float rgba[4])
{
	const struct tmu_level *l = &tex->level[level];
	size_t i = ((size_t)z * l->height + y) * l->width + x;
	if (tex->format == TMU_FORMAT_R8_UNORM) {
		float v = tex->decode[l->data[i]];
		rgba[0] = rgba[1] = rgba[2] = v;
		rgba[3] = 1.0f;
	} else if (tex->format == TMU_FORMAT_RGBA16F) {
		const uint16_t *h = tmu_level_halves(l) + 4 * i;
		rgba[0] = tmu_half_to_float(h[0]);
		rgba[1] = tmu_half_to_float(h[1]);
		rgba[2] = tmu_half_to_float(h[2]);
		rgba[3] = tmu_half_to_float(h[3]);
	} else {
		const uint8_t *p = l->data + 4 * i;
		rgba[0] = tex->decode[p[0]];
		rgba[1] = tex->decode[p[1]];
		rgba[2] = tex->decode[p[2]];
		rgba[3] = tex->decode_alpha[p[3]];
	}
}

/* Slice 0 (a 2D texture's only one). */
static inline void tmu_texel_fetch(const struct tmu_texture *tex, unsigned level,
				   uint32_t x, uint32_t y, float rgba[4])
{
	tmu_texel_fetch_z(tex, level, x, y, 0, rgba);
}

#endif

/*
 * tmu_format.h — texel formats and their decode to linear float.
 *
 * Models: the storage formats a texture unit reads (8-bit UNORM and sRGB) and
 * the exact decode a sampler applies before weighting. R8 is returned with the
 * swizzle (r, r, r, 1) so a grey texture displays as grey (GL's LUMINANCE
 * convention rather than GL_RED's (r, 0, 0, 1); docs/decisions.md). RG8 is
 * returned as GL returns RG textures, (r, g, 0, 1); it is held as RGBA8
 * texels (b = 0, a = 255) in level data and occupies 2 bytes a texel in the
 * modelled texture memory (tmu_format_mem_bytes). IEEE 754 half floats
 * (binary16) convert to and from float exactly (round to nearest even).
 * RGBA16F holds four halves a texel (8 bytes, native byte order) in level
 * data and in memory; it is linear and decodes without a clamp (HDR).
 * Leaves out: block-compressed formats (tmu_bc.h), other float formats.
 * References: IEC 61966-2-1 (sRGB transfer function); GL 4.6 section 8.24;
 * IEEE 754-2008 section 3.6 (binary16).
 */
#ifndef TMU_FORMAT_H
#define TMU_FORMAT_H

#include <stdbool.h>
#include <stdint.h>

enum tmu_format {
	TMU_FORMAT_R8_UNORM,
	TMU_FORMAT_RGBA8_UNORM,
	TMU_FORMAT_RGBA8_SRGB,
	TMU_FORMAT_RG8_UNORM,       /* two channels, linear */
	TMU_FORMAT_RGBA16F,         /* four IEEE halves, linear, not clamped */
	TMU_FORMAT_COUNT
};

/* Lower-case name used by config keys and reports ("rgba8_srgb"). */
const char *tmu_format_name(enum tmu_format f);
/* Parses a name; returns 0 or -1 if unknown. */
int tmu_format_parse(const char *name, enum tmu_format *out);

/* Bytes per texel of a level's data (1 for R8, 8 for RGBA16F, else 4: RG8
 * is held as RGBA8). */
unsigned tmu_format_bytes(enum tmu_format f);
/* Bytes per texel in the modelled texture memory: 1 (R8), 2 (RG8), 4,
 * 8 (RGBA16F). */
unsigned tmu_format_mem_bytes(enum tmu_format f);
bool tmu_format_is_srgb(enum tmu_format f);
/* True for RGBA16F, whose level data is halves, not 8-bit codes (the
 * 8-bit decode tables do not apply to it). */
bool tmu_format_is_float(enum tmu_format f);

/*
 * The 256-entry decode table of a format's colour channels: value i maps to
 * linear float. Alpha always decodes as UNORM (tmu_unorm8_table).
 */
const float *tmu_format_decode_table(enum tmu_format f);
const float *tmu_unorm8_table(void);
const float *tmu_srgb8_table(void);
/* The same tables widened to double (exactly the float values), for the
 * executor's double accumulation without a conversion per texel. */
const double *tmu_format_decode_table_d(enum tmu_format f);
const double *tmu_unorm8_table_d(void);

/* sRGB encode of a linear value in [0, 1] (clamped) to 8 bits, rounded to
 * nearest; tmu_srgb_encode8(tmu_srgb8_table()[i]) == i for every i. */
uint8_t tmu_srgb_encode8(float linear);
/* The definition tmu_srgb_encode8 follows: the curve in double, then
 * round half up. tmu_srgb_encode8 finds the same value in a table of the
 * 255 points where it steps (tests compare the two). */
uint8_t tmu_srgb_encode8_exact(float linear);
/* UNORM encode: round(clamp(v, 0, 1) * 255). */
uint8_t tmu_unorm_encode8(float v);

/* IEEE half (binary16) to float: exact for every one of the 65536 values
 * (subnormals, infinities; a NaN keeps its sign and payload bits). */
float tmu_half_to_float(uint16_t h);
/* Float to half, rounded to nearest, ties to even; overflow goes to
 * infinity; a NaN stays NaN with the top 10 bits of its payload (0x200
 * if those are all zero), so every half NaN survives the round trip. */
uint16_t tmu_float_to_half(float f);

#endif

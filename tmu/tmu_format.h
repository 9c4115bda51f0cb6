/*
 * tmu_format.h — texel formats and their decode to linear float.
 *
 * Models: the storage formats a texture unit reads (8-bit UNORM and sRGB) and
 * the exact decode a sampler applies before weighting. R8 is returned with the
 * swizzle (r, r, r, 1) so a grey texture displays as grey (GL's LUMINANCE
 * convention rather than GL_RED's (r, 0, 0, 1); docs/decisions.md).
 * Leaves out: block-compressed formats (a later issue), float formats.
 * References: IEC 61966-2-1 (sRGB transfer function); GL 4.6 section 8.24.
 */
#ifndef TMU_FORMAT_H
#define TMU_FORMAT_H

#include <stdbool.h>
#include <stdint.h>

enum tmu_format {
	TMU_FORMAT_R8_UNORM,
	TMU_FORMAT_RGBA8_UNORM,
	TMU_FORMAT_RGBA8_SRGB,
	TMU_FORMAT_COUNT
};

/* Lower-case name used by config keys and reports ("rgba8_srgb"). */
const char *tmu_format_name(enum tmu_format f);
/* Parses a name; returns 0 or -1 if unknown. */
int tmu_format_parse(const char *name, enum tmu_format *out);

/* Bytes per texel in memory (1 or 4). */
unsigned tmu_format_bytes(enum tmu_format f);
bool tmu_format_is_srgb(enum tmu_format f);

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

#endif

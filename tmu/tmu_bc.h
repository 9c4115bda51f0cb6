/*
 * tmu_bc.h — block-compressed texture formats: BC1 (8 bytes per 4x4 texels),
 * BC3 (16), BC7 (16), BC4 (8, one channel) and BC5 (16, two channels),
 * decoded exactly per the Direct3D 11 functional specification (BC4/BC5 are
 * OpenGL's RGTC1/RGTC2, ATI's 3Dc), and encoders of reasonable quality for
 * all five (BC7 in mode 6), so any texture can be compressed for experiments.
 *
 * Blocks hold 4x4 texels; decoded texels are RGBA8 in row-major order
 * (texel i at x = i % 4, y = i / 4), 64 bytes. Palette arithmetic: BC1 and
 * BC3 colour thirds and halves round to nearest ((2a + b + 1) / 3,
 * (a + b + 1) / 2), BC3 alpha sevenths and fifths likewise; BC7 uses its
 * 6-bit weights, ((64 - w) e0 + w e1 + 32) >> 6. BC4 and BC5 are UNORM and
 * decode to (R, 0, 0, 255) and (R, G, 0, 255) as OpenGL returns RED and RG
 * textures; each channel is a BC3 alpha block (two 8-bit endpoints, 3-bit
 * indices; e0 > e1: eight values, else six and 0, 255), rounded to nearest
 * as BC3 alpha is. Leaves out: BC2, BC6H, the SNORM variants of BC4/BC5.
 * References: Direct3D 11.3 functional specification, sections 19.5
 * (BC1-BC3), 19.5.7-19.5.10 (BC4, BC5) and 19.5.11 (BC7, tables P2, P3,
 * A2, A3a, A3b); OpenGL ARB_texture_compression_rgtc.
 */
#ifndef TMU_BC_H
#define TMU_BC_H

#include <stdbool.h>
#include <stdint.h>

enum tmu_compression {
	TMU_COMPRESSION_NONE,
	TMU_COMPRESSION_BC1,
	TMU_COMPRESSION_BC3,
	TMU_COMPRESSION_BC7,
	TMU_COMPRESSION_BC4,        /* one channel (red), UNORM */
	TMU_COMPRESSION_BC5,        /* two channels (red, green), UNORM */
	TMU_COMPRESSION_COUNT
};

extern const char *const tmu_compression_names[TMU_COMPRESSION_COUNT];

/* Bytes per 4x4 block (0 for none): 8 for BC1 and BC4, else 16. */
unsigned tmu_bc_block_bytes(enum tmu_compression c);
/* Bytes per decoded texel as a cache holding decoded texels stores it:
 * 1 for BC4 (R8), 2 for BC5 (RG8), 4 otherwise (0 for none). */
unsigned tmu_bc_texel_bytes(enum tmu_compression c);

/* BC1: four_colour forces the four-colour palette (as in BC3's colour
 * block); otherwise c0 <= c1 selects three colours and transparent black. */
void tmu_bc1_decode(const uint8_t block[8], uint8_t out[64], bool four_colour);
void tmu_bc3_decode(const uint8_t block[16], uint8_t out[64]);
/* BC7, every mode; the reserved mode (no mode bit) decodes to transparent black. */
void tmu_bc7_decode(const uint8_t block[16], uint8_t out[64]);
/* BC4: one channel into red, (R, 0, 0, 255); BC5: red from bytes 0-7,
 * green from bytes 8-15, (R, G, 0, 255). */
void tmu_bc4_decode(const uint8_t block[8], uint8_t out[64]);
void tmu_bc5_decode(const uint8_t block[16], uint8_t out[64]);
/* One BC4 channel block to 16 values (the palette rule above). */
void tmu_bc4_decode_channel(const uint8_t block[8], uint8_t v[16]);
/* Decodes one block of any format. */
void tmu_bc_decode(enum tmu_compression c, const uint8_t *block, uint8_t out[64]);

/* Encoders: 16 RGBA8 texels in, one block out. BC1 uses three colours and
 * transparent black when a texel's alpha is below 128. */
void tmu_bc1_encode(const uint8_t in[64], uint8_t block[8]);
void tmu_bc3_encode(const uint8_t in[64], uint8_t block[16]);
void tmu_bc7_encode(const uint8_t in[64], uint8_t block[16]);
/* BC4 encodes the red channel, BC5 red and green (the other channels are
 * ignored): for each channel both palette modes are tried, each from its
 * range (eight values: max, min; six values: min, max of the texels other
 * than 0 and 255), refined by a deterministic local search over the two
 * endpoints (steps 8, 4, 2, 1) that keeps the mode's endpoint order; the
 * block with the smaller squared error wins, the eight-value one on a tie. */
void tmu_bc4_encode(const uint8_t in[64], uint8_t block[8]);
void tmu_bc5_encode(const uint8_t in[64], uint8_t block[16]);
/* One channel's 16 values to a BC4 block; returns its squared error. */
unsigned tmu_bc4_encode_channel(const uint8_t v[16], uint8_t block[8]);
void tmu_bc_encode(enum tmu_compression c, const uint8_t in[64], uint8_t *block);

#endif

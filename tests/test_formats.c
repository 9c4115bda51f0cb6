/* test_formats.c — BC4 and BC5 against hand-computed blocks, their encoders'
 * round trips on the shipped textures, and the one- and two-channel formats
 * through the filters and the memory model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "tmu_bc.h"
#include "tmu_image.h"
#include "tmu_quality.h"
#include "test.h"

/* Three-bit indices of texels 0..15, packed little-endian (done by hand:
 * texel i takes bits 3i..3i+2 of the 48-bit field). */
static const uint8_t ramp_down_up[6] = { 0x88, 0xc6, 0xfa, 0x77, 0x39, 0x05 };   /* 0..7, 7..0 */
static const uint8_t cycle8[6] = { 0x88, 0xc6, 0xfa, 0x88, 0xc6, 0xfa };         /* i % 8 */
static const uint8_t alt67[6] = { 0xbe, 0xef, 0xfb, 0xbe, 0xef, 0xfb };          /* 6, 7, 6, 7, ... */

TEST(bc4_bc5_decode_hand_computed_blocks)
{
	uint8_t out[64], v[16];
	/* eight values, e0 = 255 > e1 = 0: (7-i)/7 * 255 + i/7 * 0 rounded to
	 * nearest, ((7-i) 255 + 3) / 7 = 219, 182, 146, 109, 73, 36 */
	static const int full[8] = { 255, 0, 219, 182, 146, 109, 73, 36 };
	static const int ramp_idx[16] = { 0, 1, 2, 3, 4, 5, 6, 7, 7, 6, 5, 4, 3, 2, 1, 0 };
	uint8_t b4[8] = { 255, 0 };
	memcpy(b4 + 2, ramp_down_up, 6);
	tmu_bc4_decode(b4, out);
	for (int i = 0; i < 16; i++) {
		const uint8_t *p = out + 4 * i;
		CHECK(p[0] == full[ramp_idx[i]] && p[1] == 0 && p[2] == 0 && p[3] == 255);
	}
	/* eight values, e0 = 200 > e1 = 100: ((7-i) 200 + i 100 + 3) / 7 */
	static const int e8[8] = { 200, 100, 186, 171, 157, 143, 129, 114 };
	b4[0] = 200;
	b4[1] = 100;
	memcpy(b4 + 2, cycle8, 6);
	tmu_bc4_decode_channel(b4, v);
	for (int i = 0; i < 16; i++)
		CHECK_EQ(v[i], e8[i % 8]);
	/* six values and 0, 255, e0 = 50 <= e1 = 150: ((5-i) 50 + i 150 + 2) / 5 */
	static const int e6[8] = { 50, 150, 70, 90, 110, 130, 0, 255 };
	b4[0] = 50;
	b4[1] = 150;
	tmu_bc4_decode_channel(b4, v);
	for (int i = 0; i < 16; i++)
		CHECK_EQ(v[i], e6[i % 8]);
	/* equal endpoints are the six-value mode: codes 6 and 7 are still 0, 255 */
	b4[0] = b4[1] = 77;
	memcpy(b4 + 2, alt67, 6);
	tmu_bc4_decode_channel(b4, v);
	for (int i = 0; i < 16; i++)
		CHECK_EQ(v[i], i % 2 ? 255 : 0);
	/* every index 2: bits 010 010 010 ... = bytes 0x92 0x24 0x49 twice;
	 * (4 * 77 + 1 * 77 + 2) / 5 = 77 */
	b4[2] = 0x92; b4[3] = 0x24; b4[4] = 0x49; b4[5] = 0x92; b4[6] = 0x24; b4[7] = 0x49;
	tmu_bc4_decode_channel(b4, v);
	for (int i = 0; i < 16; i++)
		CHECK_EQ(v[i], 77);
	/* BC5: red from bytes 0-7 (eight values, 255..0), green from 8-15 (six
	 * values, 10 <= 20: 10, 20, 12, 14, 16, 18, 0, 255), blue 0, alpha 255 */
	static const int g6[8] = { 10, 20, 12, 14, 16, 18, 0, 255 };
	uint8_t b5[16] = { 255, 0 };
	memcpy(b5 + 2, ramp_down_up, 6);
	b5[8] = 10;
	b5[9] = 20;
	memcpy(b5 + 10, cycle8, 6);
	tmu_bc5_decode(b5, out);
	for (int i = 0; i < 16; i++) {
		const uint8_t *p = out + 4 * i;
		CHECK(p[0] == full[ramp_idx[i]] && p[1] == g6[i % 8] && p[2] == 0 && p[3] == 255);
	}
	/* the generic entry points and the sizes */
	uint8_t o2[64];
	tmu_bc_decode(TMU_COMPRESSION_BC5, b5, o2);
	CHECK(memcmp(out, o2, 64) == 0);
	tmu_bc_decode(TMU_COMPRESSION_BC4, b5, o2);
	CHECK(o2[0] == 255 && o2[1] == 0 && o2[4] == 0 && o2[8] == 219);
	CHECK_EQ(tmu_bc_block_bytes(TMU_COMPRESSION_BC4), 8);
	CHECK_EQ(tmu_bc_block_bytes(TMU_COMPRESSION_BC5), 16);
	CHECK_EQ(tmu_bc_texel_bytes(TMU_COMPRESSION_BC4), 1);
	CHECK_EQ(tmu_bc_texel_bytes(TMU_COMPRESSION_BC5), 2);
	CHECK_EQ(tmu_bc_texel_bytes(TMU_COMPRESSION_BC7), 4);
	CHECK(strcmp(tmu_compression_names[TMU_COMPRESSION_BC4], "bc4") == 0);
	CHECK(strcmp(tmu_compression_names[TMU_COMPRESSION_BC5], "bc5") == 0);
}

TEST(bc4_encoder_modes_and_exact_blocks)
{
	uint8_t v[16], b[8], d[16];
	/* a constant block is exact */
	memset(v, 93, 16);
	CHECK_EQ(tmu_bc4_encode_channel(v, b), 0);
	tmu_bc4_decode_channel(b, d);
	CHECK(memcmp(v, d, 16) == 0);
	/* a block the eight-value palette holds exactly: 255, 0 and the sevenths */
	static const uint8_t sev[8] = { 255, 0, 219, 182, 146, 109, 73, 36 };
	for (int i = 0; i < 16; i++)
		v[i] = sev[(i * 5) % 8];
	CHECK_EQ(tmu_bc4_encode_channel(v, b), 0);
	CHECK(b[0] > b[1]);
	tmu_bc4_decode_channel(b, d);
	CHECK(memcmp(v, d, 16) == 0);
	/* 0 and 255 with a cluster between: the six-value mode keeps both
	 * extremes exact and spends its six values on the cluster */
	static const uint8_t mix[16] = { 0, 255, 100, 102, 104, 106, 108, 110,
					 0, 255, 101, 103, 105, 107, 109, 110 };
	unsigned err = tmu_bc4_encode_channel(mix, b);
	CHECK(b[0] <= b[1]);
	tmu_bc4_decode_channel(b, d);
	CHECK(d[0] == 0 && d[1] == 255 && d[8] == 0 && d[9] == 255);
	unsigned sum = 0;
	for (int i = 0; i < 16; i++)
		sum += (unsigned)((d[i] - mix[i]) * (d[i] - mix[i]));
	CHECK_EQ(err, sum);
	CHECK(err <= 16);
	/* deterministic: the same block twice */
	uint8_t b2[8];
	tmu_bc4_encode_channel(mix, b2);
	CHECK(memcmp(b, b2, 8) == 0);
	/* the search beats the plain min/max palette on a smooth ramp */
	for (int i = 0; i < 16; i++)
		v[i] = (uint8_t)(40 + 9 * i);
	err = tmu_bc4_encode_channel(v, b);
	/* the plain min/max palette: its eight values are texels 0..7 of a
	 * block whose indices cycle 0..7 */
	uint8_t mm[8] = { (uint8_t)(40 + 9 * 15), 40 };
	uint8_t pal[16];
	memcpy(mm + 2, cycle8, 6);
	tmu_bc4_decode_channel(mm, pal);
	unsigned best_mm = 0;
	for (int i = 0; i < 16; i++) {
		unsigned bd = UINT32_MAX;
		for (int k = 0; k < 8; k++) {
			unsigned e = (unsigned)((pal[k] - v[i]) * (pal[k] - v[i]));
			bd = e < bd ? e : bd;
		}
		best_mm += bd;
	}
	fprintf(stderr, "  ramp 40..175: search %u, min/max %u squared error\n", err, best_mm);
	CHECK(err < best_mm);
	/* BC5 encodes red and green independently, ignoring blue and alpha */
	uint8_t in[64], b5[16], out[64];
	for (int i = 0; i < 16; i++) {
		in[4 * i] = (uint8_t)(100 + 2 * i);
		in[4 * i + 1] = (uint8_t)(200 - 3 * i);
		in[4 * i + 2] = 99;
		in[4 * i + 3] = 3;
	}
	tmu_bc5_encode(in, b5);
	for (int i = 0; i < 16; i++)
		v[i] = in[4 * i];
	tmu_bc4_encode_channel(v, b);
	CHECK(memcmp(b5, b, 8) == 0);
	tmu_bc5_decode(b5, out);
	for (int i = 0; i < 16; i++) {
		CHECK(abs(out[4 * i] - in[4 * i]) <= 4 && abs(out[4 * i + 1] - in[4 * i + 1]) <= 4);
		CHECK(out[4 * i + 2] == 0 && out[4 * i + 3] == 255);
	}
}

/* PSNR of one or two channels of a w x h image through an encoder. */
static double channel_psnr(enum tmu_compression c, const uint8_t *px, unsigned ch, uint32_t w,
			   uint32_t h, unsigned nch)
{
	w &= ~3u;
	h &= ~3u;
	double se = 0;
	for (uint32_t by = 0; by < h; by += 4) {
		for (uint32_t bx = 0; bx < w; bx += 4) {
			uint8_t in[64] = { 0 }, blk[16], dec[64];
			for (int i = 0; i < 16; i++) {
				const uint8_t *s = px + ch * ((size_t)(by + i / 4) * w + bx + i % 4);
				for (unsigned k = 0; k < nch; k++)
					in[4 * i + k] = s[k];
			}
			tmu_bc_encode(c, in, blk);
			tmu_bc_decode(c, blk, dec);
			for (int i = 0; i < 16; i++)
				for (unsigned k = 0; k < nch; k++) {
					double d = (double)in[4 * i + k] - dec[4 * i + k];
					se += d * d;
				}
		}
	}
	double mse = se / ((double)w * h * nch);
	return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY;
}

TEST(bc4_bc5_encoders_round_trip_within_stated_psnr)
{
	char msg[300];
	/* BC4: every shipped grey texture (stated in docs/memory.md) */
	static const char *const grey[] = { "textures/brick.pgm", "textures/grass.pgm",
					    "textures/gravel.pgm" };
	static const double floor_db[3] = { 46.5, 38.0, 40.0 };   /* measured 47.04, 38.37, 40.34 */
	for (int f = 0; f < 3; f++) {
		struct tmu_image img;
		if (!CHECK(tmu_image_load(grey[f], &img, msg, sizeof(msg)) == 0) || !CHECK(img.channels == 1))
			continue;
		/* cropped to whole blocks: rows of width & ~3 */
		uint32_t w = img.width & ~3u;
		uint8_t *px = malloc((size_t)w * img.height);
		for (uint32_t y = 0; y < img.height; y++)
			memcpy(px + (size_t)y * w, img.pixels + (size_t)y * img.width, w);
		double p = channel_psnr(TMU_COMPRESSION_BC4, px, 1, w, img.height, 1);
		fprintf(stderr, "  bc4 %s: %.2f dB\n", grey[f], p);
		CHECK(p > floor_db[f]);
		free(px);
		tmu_image_free(&img);
	}
	/* BC5: red and green of the astronaut photograph */
	struct tmu_image img;
	if (CHECK(tmu_image_load("textures/astronaut.ppm", &img, msg, sizeof(msg)) == 0)) {
		uint32_t w = img.width & ~3u;
		uint8_t *px = malloc((size_t)w * img.height * 2);
		for (uint32_t y = 0; y < img.height; y++)
			for (uint32_t x = 0; x < w; x++)
				memcpy(px + 2 * ((size_t)y * w + x),
				       img.pixels + img.channels * ((size_t)y * img.width + x), 2);
		double p = channel_psnr(TMU_COMPRESSION_BC5, px, 2, w, img.height, 2);
		fprintf(stderr, "  bc5 textures/astronaut.ppm (R, G): %.2f dB\n", p);
		CHECK(p > 43.5);                 /* measured 43.97 */
		free(px);
		tmu_image_free(&img);
	}
	/* BC5: a tangent-space normal map (x, y to 8 bits) from gravel.pgm as a
	 * height field, central differences, wrapping */
	if (CHECK(tmu_image_load("textures/gravel.pgm", &img, msg, sizeof(msg)) == 0)) {
		uint32_t w = img.width, h = img.height;
		uint8_t *n = malloc((size_t)w * h * 2);
		for (uint32_t y = 0; y < h; y++)
			for (uint32_t x = 0; x < w; x++) {
				const uint8_t *H = img.pixels;
				double dx = ((double)H[y * w + (x + 1) % w] - H[y * w + (x + w - 1) % w]) / 255.0;
				double dy = ((double)H[((y + 1) % h) * w + x] - H[((y + h - 1) % h) * w + x]) / 255.0;
				double nx = -2 * dx, ny = -2 * dy, len = sqrt(nx * nx + ny * ny + 1);
				n[2 * ((size_t)y * w + x)] = (uint8_t)lround((nx / len * 0.5 + 0.5) * 255);
				n[2 * ((size_t)y * w + x) + 1] = (uint8_t)lround((ny / len * 0.5 + 0.5) * 255);
			}
		double p = channel_psnr(TMU_COMPRESSION_BC5, n, 2, w, h, 2);
		fprintf(stderr, "  bc5 normal map of textures/gravel.pgm: %.2f dB\n", p);
		CHECK(p > 39.5);                 /* measured 40.10 */
		free(n);
		tmu_image_free(&img);
	}
}

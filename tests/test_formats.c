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
#include "tmu_procedural.h"
#include "tmu_quality.h"
#include "tmu_unit.h"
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

static uint32_t fbits(float f)
{
	uint32_t b;
	memcpy(&b, &f, sizeof(b));
	return b;
}

static float bitsf(uint32_t b)
{
	float f;
	memcpy(&f, &b, sizeof(f));
	return f;
}

/* The reference rounding: the nearest finite half to a finite float by
 * bisection over the (ordered) positive halves, the even one on a tie,
 * infinity at or past 65520 (the tie between 65504 and 2^16). */
static uint16_t half_reference(float f)
{
	double a = fabs((double)f);
	uint16_t sign = (fbits(f) >> 31) ? 0x8000 : 0;
	if (a >= 65520.0)
		return sign | 0x7c00;
	unsigned lo = 0, hi = 0x7bff;            /* largest half <= a lies in [lo, hi] */
	while (lo < hi) {
		unsigned mid = (lo + hi + 1) / 2;
		if ((double)tmu_half_to_float((uint16_t)mid) <= a)
			lo = mid;
		else
			hi = mid - 1;
	}
	double below = tmu_half_to_float((uint16_t)lo);
	if (below == a || lo == 0x7bff)
		return sign | (uint16_t)lo;
	double above = tmu_half_to_float((uint16_t)(lo + 1));
	double db = a - below, da = above - a;
	unsigned pick = db < da ? lo : da < db ? lo + 1 : (lo & 1 ? lo + 1 : lo);
	return sign | (uint16_t)pick;
}

TEST(half_float_conversion_exact)
{
	/* every half through float and back, bit for bit (NaNs included) */
	unsigned bad = 0;
	for (uint32_t h = 0; h < 65536; h++)
		bad += tmu_float_to_half(tmu_half_to_float((uint16_t)h)) != h;
	CHECK_EQ(bad, 0);
	/* known values */
	CHECK(tmu_half_to_float(0x3c00) == 1.0f);
	CHECK(tmu_half_to_float(0xc000) == -2.0f);
	CHECK(tmu_half_to_float(0x7bff) == 65504.0f);
	CHECK(tmu_half_to_float(0x0400) == 0x1p-14f);          /* smallest normal */
	CHECK(tmu_half_to_float(0x0001) == 0x1p-24f);          /* smallest subnormal */
	CHECK(tmu_half_to_float(0x03ff) == 1023 * 0x1p-24f);   /* largest subnormal */
	CHECK(tmu_half_to_float(0x3555) == 0x1.554p-2f);       /* 0.333252 */
	CHECK(isinf(tmu_half_to_float(0x7c00)) && tmu_half_to_float(0xfc00) < 0);
	CHECK(isnan(tmu_half_to_float(0x7e00)));
	CHECK(fbits(tmu_half_to_float(0x8000)) == 0x80000000u);   /* -0 */
	/* every value between two neighbouring finite halves: the midpoint
	 * (a float exactly) goes to the even one, a float ulp either side to
	 * the nearer */
	unsigned bad_mid = 0;
	for (uint32_t h = 0; h < 0x7bff; h++) {
		float a = tmu_half_to_float((uint16_t)h), b = tmu_half_to_float((uint16_t)(h + 1));
		float mid = (float)(((double)a + b) / 2);
		uint16_t even = (uint16_t)(h & 1 ? h + 1 : h);
		bad_mid += tmu_float_to_half(mid) != even;
		bad_mid += tmu_float_to_half(nextafterf(mid, 0.0f)) != h;
		bad_mid += tmu_float_to_half(nextafterf(mid, INFINITY)) != h + 1;
		bad_mid += tmu_float_to_half(-mid) != (even | 0x8000);
	}
	CHECK_EQ(bad_mid, 0);
	/* the edges: overflow, the tie at 65520, underflow to zero at 2^-25 */
	CHECK_EQ(tmu_float_to_half(65519.996f), 0x7bff);
	CHECK_EQ(tmu_float_to_half(65520.0f), 0x7c00);
	CHECK_EQ(tmu_float_to_half(1e10f), 0x7c00);
	CHECK_EQ(tmu_float_to_half(-INFINITY), 0xfc00);
	CHECK_EQ(tmu_float_to_half(0x1p-25f), 0x0000);
	CHECK_EQ(tmu_float_to_half(nextafterf(0x1p-25f, 1.0f)), 0x0001);
	CHECK_EQ(tmu_float_to_half(0x1.8p-24f), 0x0002);      /* 1.5 units: tie to even 2 */
	CHECK_EQ(tmu_float_to_half(0x1p-30f), 0x0000);
	CHECK_EQ(tmu_float_to_half(-0x1p-30f), 0x8000);
	CHECK_EQ(tmu_float_to_half(1e-45f), 0x0000);           /* a float subnormal */
	CHECK_EQ(tmu_float_to_half(0x1.ffcp-15f), 0x0400);     /* rounds up into the normals */
	uint16_t n = tmu_float_to_half(bitsf(0x7f800001u));    /* NaN, payload only in low bits */
	CHECK((n & 0x7c00) == 0x7c00 && (n & 0x3ff) != 0);
	/* a million pseudo-random finite floats against the reference */
	uint64_t x = 0x9e3779b97f4a7c15ull;
	unsigned bad_ref = 0;
	for (int i = 0; i < 1000000; i++) {
		x ^= x << 13;
		x ^= x >> 7;
		x ^= x << 17;
		/* exponents around half's range: 2^-30 .. 2^17 */
		uint32_t b = (uint32_t)(x & 0x807fffffu) | (uint32_t)(97 + (x >> 40) % 48) << 23;
		float f = bitsf(b);
		bad_ref += tmu_float_to_half(f) != half_reference(f);
	}
	CHECK_EQ(bad_ref, 0);
}

/* One filtered sample of a texture through a texture unit. */
static void sample_one(const struct tmu_sampler_config *smp, const struct tmu_texture *tex,
		       double s, double t, double d, float out[4])
{
	char err[200];
	struct tmu_unit *u = tmu_unit_create(smp, tex, err, sizeof(err));
	struct tmu_request r = { .s = s, .t = t, .dsdx = d, .dtdx = 0.1 * d, .dsdy = -0.2 * d, .dtdy = d };
	out[0] = out[1] = out[2] = out[3] = NAN;
	if (u && tmu_unit_sample(u, &r, out) < 0)
		out[0] = NAN;
	tmu_unit_destroy(u);
}

TEST(one_and_two_channel_formats_filter_to_r001_and_rg01)
{
	/* a constant RGBA source (90, 180, 30, 200): BC4 keeps red, BC5 and RG8
	 * red and green; every filter, wrap and level returns (r, 0, 0, 1) or
	 * (r, g, 0, 1) in linear UNORM (no sRGB) */
	char err[200];
	struct tmu_image img = { 64, 32, 4, malloc(64 * 32 * 4) };
	if (!CHECK(img.pixels != NULL))
		return;
	for (size_t i = 0; i < 64 * 32; i++)
		memcpy(img.pixels + 4 * i, (uint8_t[4]){ 90, 180, 30, 200 }, 4);
	const float r = (float)(90 / 255.0), g = (float)(180 / 255.0);
	for (int k = 0; k < 3; k++) {
		struct tmu_texture *tex = tmu_texture_from_image(
			&img, k == 2 ? TMU_FORMAT_RG8_UNORM : TMU_FORMAT_RGBA8_UNORM, err, sizeof(err));
		if (!CHECK(tex != NULL))
			continue;
		if (k < 2)
			CHECK(tmu_texture_compress(tex, k == 0 ? TMU_COMPRESSION_BC4 : TMU_COMPRESSION_BC5,
						   err, sizeof(err)) == 0);
		const float want[4] = { r, k == 0 ? 0.0f : g, 0.0f, 1.0f };
		struct tmu_sampler_config smp;
		tmu_sampler_config_default(&smp);
		memcpy(smp.border, want, sizeof(want));   /* clamp-to-border: the same constant */
		int bad = 0;
		for (int f = 0; f < TMU_FILTER_COUNT; f++)
			for (int w = 0; w < TMU_WRAP_COUNT; w++)
				for (double d = 1.0 / 256; d < 200.0 / 64; d *= 1.7) {
					smp.filter = (enum tmu_filter)f;
					smp.wrap_s = smp.wrap_t = (enum tmu_wrap)w;
					float out[4];
					sample_one(&smp, tex, 0.37, -1.61, d, out);
					for (int c = 0; c < 4; c++)
						bad |= !(fabsf(out[c] - want[c]) <= 1e-6f);
				}
		CHECK(!bad);
		/* every level's texels hold (r, g, 0, 255) */
		for (unsigned lv = 0; lv < tex->levels; lv++) {
			float t[4];
			tmu_texel_fetch(tex, lv, 0, 0, t);
			CHECK(memcmp(t, want, sizeof(t)) == 0);
		}
		tmu_texture_destroy(tex);
	}
	free(img.pixels);
	/* RG8 cannot be block-compressed (an RGBA8 texture is needed) */
	struct tmu_texture *rg = tmu_texture_create(TMU_FORMAT_RG8_UNORM, 8, 8, 0, err, sizeof(err));
	if (CHECK(rg != NULL)) {
		CHECK(tmu_texture_compress(rg, TMU_COMPRESSION_BC5, err, sizeof(err)) < 0);
		CHECK_CONTAINS(err, "needs an RGBA8 texture (got rg8_unorm)");
	}
	tmu_texture_destroy(rg);
	CHECK_EQ(tmu_format_bytes(TMU_FORMAT_RG8_UNORM), 4);
	CHECK_EQ(tmu_format_mem_bytes(TMU_FORMAT_RG8_UNORM), 2);
	CHECK_EQ(tmu_format_mem_bytes(TMU_FORMAT_R8_UNORM), 1);
	CHECK_EQ(tmu_format_mem_bytes(TMU_FORMAT_RGBA8_SRGB), 4);
	enum tmu_format f;
	CHECK(tmu_format_parse("rg8_unorm", &f) == 0 && f == TMU_FORMAT_RG8_UNORM);
}

struct fmt_run {
	const char *format;
	bool decoded;                 /* memory.l1_holds = decoded */
	bool ok;
	struct sim_result r;
};

TEST(format_traffic_scales_with_bytes_per_texel)
{
	/* the same small run (a 256x256 procedural texture, trilinear, one
	 * texture unit) in every format: the taps are the same, the bytes move
	 * as the format's size says */
	static const char *const names[] = { "rgba8_unorm", "rg8_unorm", "r8_unorm", "bc1", "bc4",
					     "bc3", "bc5", "bc4", "bc5" };
	enum { RGBA8, RG8, R8, BC1, BC4, BC3, BC5, BC4D, BC5D, N };
	struct fmt_run *runs = calloc(N, sizeof(*runs));
	if (!CHECK(runs != NULL))
		return;
	char msg[600];
	for (int i = 0; i < N; i++) {
		runs[i].format = names[i];
		runs[i].decoded = i >= BC4D;
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 96;
		cfg.scene.height = 64;
		cfg.texture.size = 256;
		cfg.sampler.filter = TMU_FILTER_TRILINEAR;
		CHECK(sim_config_set(&cfg, "texture.format", runs[i].format, "t", msg, sizeof(msg)) == 0);
		if (runs[i].decoded)
			CHECK(sim_config_set(&cfg, "memory.l1_holds", "decoded", "t", msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		runs[i].ok = CHECK(tex != NULL) && CHECK(sim_run(&cfg, NULL, tex, &runs[i].r, msg, sizeof(msg)) == 0);
		tmu_texture_destroy(tex);
	}
	for (int i = 0; i < N; i++)
		if (!runs[i].ok)
			goto out;
	const struct sim_result *r = &runs[RGBA8].r;
	/* texel bytes of the chain: 4, 2, 1 B a texel; blocks of 8 and 16 B a 16 texels */
	uint64_t tb = runs[RGBA8].r.mem.texture_bytes;
	CHECK_EQ(runs[RG8].r.mem.texture_bytes * 2, tb);
	CHECK_EQ(runs[R8].r.mem.texture_bytes * 4, tb);
	CHECK_EQ(runs[BC4].r.mem.texture_bytes, runs[BC1].r.mem.texture_bytes);
	CHECK_EQ(runs[BC5].r.mem.texture_bytes, runs[BC3].r.mem.texture_bytes);
	CHECK_EQ(runs[BC5].r.mem.texture_bytes, 2 * runs[BC4].r.mem.texture_bytes);
	CHECK(runs[BC4].r.mem.texture_bytes * 7 < tb && runs[BC4].r.mem.texture_bytes * 9 > tb);   /* ~tb / 8 */
	static const unsigned texel_bytes[N] = { 4, 2, 1, 8, 8, 16, 16, 1, 2 };
	for (int i = 0; i < N; i++) {
		const struct sim_mem_result *m = &runs[i].r.mem;
		fprintf(stderr, "  %-11s%s L1 misses %llu, L1 bytes in %llu, DRAM bytes %llu\n", runs[i].format,
			runs[i].decoded ? " (decoded L1)" : "", (unsigned long long)m->l1.misses,
			(unsigned long long)m->l1.bytes_in, (unsigned long long)m->dram.bytes);
		/* the same taps in every format; conservation down the hierarchy */
		CHECK_EQ(runs[i].r.tmu.taps, r->tmu.taps);
		CHECK_EQ(m->hier.texel_reads, r->tmu.taps);
		CHECK_EQ(m->hier.texel_bytes, r->tmu.taps * texel_bytes[i]);
		CHECK_EQ(m->l1.accesses, m->l1.hits + m->l1.misses);
		CHECK_EQ(m->l2.bytes_in, m->hier.dram_bytes_requested);
		if (!runs[i].decoded)
			CHECK_EQ(m->l1.bytes_in, m->hier.l2_bytes_requested);
	}
	/* uncompressed: fewer bytes a texel, more texels a line, fewer misses */
	const struct sim_mem_result *a = &runs[RGBA8].r.mem, *b = &runs[RG8].r.mem, *c = &runs[R8].r.mem;
	CHECK(c->l1.misses < b->l1.misses && b->l1.misses < a->l1.misses);
	CHECK(c->dram.bytes < b->dram.bytes && b->dram.bytes < a->dram.bytes);
	/* BC4 moves exactly BC1's bytes and BC5 BC3's: same block size, same taps */
	CHECK_EQ(runs[BC4].r.mem.l1.misses, runs[BC1].r.mem.l1.misses);
	CHECK_EQ(runs[BC4].r.mem.dram.bytes, runs[BC1].r.mem.dram.bytes);
	CHECK_EQ(runs[BC5].r.mem.l1.misses, runs[BC3].r.mem.l1.misses);
	CHECK_EQ(runs[BC5].r.mem.dram.bytes, runs[BC3].r.mem.dram.bytes);
	CHECK(runs[BC4].r.mem.dram.bytes < runs[BC5].r.mem.dram.bytes);
	CHECK(runs[BC5].r.mem.dram.bytes < b->dram.bytes);
	/* decoded in the L1: the L1 behaves as R8 (BC4) and RG8 (BC5) do, the
	 * levels below move blocks */
	CHECK_EQ(runs[BC4D].r.mem.l1.misses, c->l1.misses);
	CHECK_EQ(runs[BC4D].r.mem.l1.bytes_in, c->l1.bytes_in);
	CHECK_EQ(runs[BC5D].r.mem.l1.misses, b->l1.misses);
	CHECK_EQ(runs[BC5D].r.mem.l1.bytes_in, b->l1.bytes_in);
	CHECK(runs[BC4D].r.mem.dram.bytes < c->dram.bytes);
	CHECK(runs[BC5D].r.mem.dram.bytes < b->dram.bytes);
out:
	for (int i = 0; i < N; i++)
		sim_result_free(&runs[i].r);
	free(runs);
}

TEST(new_formats_named_in_reports)
{
	static const char *const fmts[4] = { "bc4", "bc5", "rg8_unorm", "rgba16f" };
	const char *tmp = test_tmpdir("formats");
	for (int i = 0; i < 4; i++) {
		char d[1100], key[64], path[1200], want[128], out[4096], err[4096];
		snprintf(d, sizeof(d), "%s/%s", tmp, fmts[i]);
		snprintf(key, sizeof(key), "texture.format=%s", fmts[i]);
		if (!CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--set", key, "--set",
				       "scene.width=32", "--set", "scene.height=24", "--set", "texture.size=64",
				       "--out", d, NULL), 0))
			continue;
		snprintf(want, sizeof(want), "texture checker:16 64x64 %s (", fmts[i]);
		CHECK_CONTAINS(out, want);
		snprintf(path, sizeof(path), "%s/report.txt", d);
		size_t n;
		char *txt = test_read_file(path, &n);
		if (!CHECK(txt != NULL))
			continue;
		snprintf(want, sizeof(want), "\nformat = %s\n", fmts[i]);
		CHECK_CONTAINS(txt, want);
		snprintf(want, sizeof(want), "\ncompression = %s\n", i < 2 ? fmts[i] : "none");
		CHECK_CONTAINS(txt, want);
		snprintf(want, sizeof(want), "\nformat = %s\n", i < 2 ? "rgba8_unorm" : fmts[i]);
		CHECK_CONTAINS(txt, want);
		if (i == 3) {        /* and the JSON report */
			free(txt);
			snprintf(path, sizeof(path), "%s/report.json", d);
			txt = test_read_file(path, &n);
			if (!CHECK(txt != NULL))
				continue;
			CHECK_CONTAINS(txt, "\"rgba16f\"");
		}
		free(txt);
	}
}

/* --- RGBA16F ------------------------------------------------------------ */

/* A w x h RGBA16F texture of one value per channel, its chain built. */
static struct tmu_texture *f16_constant(uint32_t w, uint32_t h, const float v[4])
{
	char err[200];
	struct tmu_texture *t = tmu_texture_create(TMU_FORMAT_RGBA16F, w, h, 0, err, sizeof(err));
	if (!t)
		return NULL;
	uint16_t *d = tmu_level_halves(&t->level[0]);
	for (size_t i = 0; i < (size_t)w * h; i++)
		for (int c = 0; c < 4; c++)
			d[4 * i + c] = tmu_float_to_half(v[c]);
	if (tmu_texture_build_mips(t) < 0) {
		tmu_texture_destroy(t);
		return NULL;
	}
	return t;
}

TEST(rgba16f_constant_through_every_filter_is_exact)
{
	/* halves, some above 1 (not clamped): every filter, wrap and scale
	 * returns them exactly (the float path divides by the weights' sum,
	 * whose float weights can miss 1 by an ulp: without it 4.0 came back
	 * as 3.99999976) */
	const float consts[2][4] = { { 0.25f, 4.0f, 0.0078125f, 1.0f },
				     { 3.5f, 0.0f, 1000.0f, 0.5f } };
	static const uint32_t sizes[][2] = { { 64, 32 }, { 37, 19 } };
	for (int z = 0; z < 4; z++) {
		float want[4];
		memcpy(want, consts[z / 2], sizeof(want));
		if (z / 2)
			want[1] = tmu_half_to_float(tmu_float_to_half(0.3f));
		struct tmu_texture *tex = f16_constant(sizes[z % 2][0], sizes[z % 2][1], want);
		if (!CHECK(tex != NULL))
			return;
		int bad = 0;
		/* every level holds the constant: the float average of a constant */
		for (unsigned lv = 0; lv < tex->levels; lv++) {
			float t[4];
			tmu_texel_fetch(tex, lv, tex->level[lv].width - 1, 0, t);
			bad |= memcmp(t, want, sizeof(t)) != 0;
		}
		CHECK(!bad);
		struct tmu_sampler_config smp;
		tmu_sampler_config_default(&smp);
		memcpy(smp.border, want, sizeof(want));   /* clamp-to-border: the same constant */
		unsigned n = 0;
		for (int f = 0; f < TMU_FILTER_COUNT; f++)
			for (int w = 0; w < TMU_WRAP_COUNT; w++)
				for (double d = 1.0 / 256; d < 200.0 / 64; d *= 1.7) {
					smp.filter = (enum tmu_filter)f;
					smp.wrap_s = smp.wrap_t = (enum tmu_wrap)w;
					float out[4];
					sample_one(&smp, tex, 0.37, -1.61, d, out);
					for (int c = 0; c < 4; c++)
						bad |= out[c] != want[c];
					n++;
				}
		CHECK(!bad);
		CHECK(n > 10);
		tmu_texture_destroy(tex);
	}
}

TEST(rgba16f_hdr_value_filters_unclamped)
{
	/* 2x2, texel (0, 0) = 16 in every colour channel, the others 0.5; a
	 * magnified bilinear sample at the centre weighs each texel 1/4:
	 * (16 + 3 * 0.5) / 4 = 4.375, exactly */
	const float base[4] = { 0.5f, 0.5f, 0.5f, 1.0f };
	struct tmu_texture *tex = f16_constant(2, 2, base);
	if (!CHECK(tex != NULL))
		return;
	uint16_t *d = tmu_level_halves(&tex->level[0]);
	d[0] = d[1] = d[2] = tmu_float_to_half(16.0f);
	CHECK(tmu_texture_build_mips(tex) == 0);
	float top[4];
	tmu_texel_fetch(tex, 1, 0, 0, top);
	CHECK(top[0] == 4.375f && top[3] == 1.0f);          /* the mip too is unclamped */
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	const enum tmu_filter fl[2] = { TMU_FILTER_BILINEAR, TMU_FILTER_TRILINEAR };
	for (int i = 0; i < 2; i++) {
		smp.filter = fl[i];
		float out[4];
		sample_one(&smp, tex, 0.5, 0.5, 1.0 / 4096, out);
		CHECK(out[0] == 4.375f && out[1] == 4.375f && out[2] == 4.375f && out[3] == 1.0f);
	}
	/* nearest at texel (0, 0)'s centre returns 16 itself */
	smp.filter = TMU_FILTER_NEAREST;
	float out[4];
	sample_one(&smp, tex, 0.25, 0.25, 1.0 / 4096, out);
	CHECK(out[0] == 16.0f);
	tmu_texture_destroy(tex);
}

TEST(rgba16f_mip_of_2x2_is_the_hand_computed_average)
{
	char err[200];
	struct tmu_texture *tex = tmu_texture_create(TMU_FORMAT_RGBA16F, 2, 2, 0, err, sizeof(err));
	if (!CHECK(tex != NULL))
		return;
	CHECK_EQ(tex->levels, 2);
	CHECK_EQ(tmu_format_bytes(TMU_FORMAT_RGBA16F), 8);
	CHECK_EQ(tmu_format_mem_bytes(TMU_FORMAT_RGBA16F), 8);
	/* r: 1, 2, 0.5, 0.25 -> 0.9375 (0x3b80);
	 * g: 1, 1, 1 + 2^-10 (0x3c01) twice -> 1 + 2^-11, a tie: to even 0x3c00;
	 * b: 0x3c01, 0x3c01, 0x3c02, 0x3c02 -> 1 + 1.5 * 2^-10, a tie: to even 0x3c02;
	 * a: 100, 200, 300, 400 -> 250 (0x5bd0) */
	static const uint16_t texels[4][4] = {
		{ 0x3c00, 0x3c00, 0x3c01, 0x5640 },
		{ 0x4000, 0x3c00, 0x3c01, 0x5a40 },
		{ 0x3800, 0x3c01, 0x3c02, 0x5cb0 },
		{ 0x3400, 0x3c01, 0x3c02, 0x5e40 },
	};
	CHECK(tmu_half_to_float(0x5640) == 100.0f && tmu_half_to_float(0x5a40) == 200.0f);
	CHECK(tmu_half_to_float(0x5cb0) == 300.0f && tmu_half_to_float(0x5e40) == 400.0f);
	memcpy(tmu_level_halves(&tex->level[0]), texels, sizeof(texels));
	CHECK(tmu_texture_build_mips(tex) == 0);
	const uint16_t *m = tmu_level_halves(&tex->level[1]);
	CHECK_EQ(m[0], 0x3b80);
	CHECK_EQ(m[1], 0x3c00);
	CHECK_EQ(m[2], 0x3c02);
	CHECK_EQ(m[3], 0x5bd0);
	CHECK(tmu_half_to_float(0x3b80) == 0.9375f && tmu_half_to_float(0x5bd0) == 250.0f);
	/* no block compression of a float texture */
	CHECK(tmu_texture_compress(tex, TMU_COMPRESSION_BC1, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "got rgba16f");
	tmu_texture_destroy(tex);
	enum tmu_format f;
	CHECK(tmu_format_parse("rgba16f", &f) == 0 && f == TMU_FORMAT_RGBA16F);
	/* the size limit counts its 8 bytes a texel: 16384^2 RGBA8 fits, RGBA16F not */
	CHECK(tmu_texture_size_check(16384, 16384, err, sizeof(err)) == 0);
	CHECK(!tmu_texture_create(TMU_FORMAT_RGBA16F, 16384, 16384, 0, err, sizeof(err)));
	CHECK_CONTAINS(err, "texture 16384x16384 needs");
}

TEST(rgba16f_sources_are_decoded_from_srgb)
{
	/* an image file is sRGB-encoded: rgba16f stores the linear values
	 * rgba8_srgb decodes to (alpha linear), rounded to halves; a grey
	 * file gives r = g = b and alpha 1 */
	char err[200];
	const float *srgb = tmu_srgb8_table();
	uint8_t px[8] = { 128, 10, 255, 200, 0, 64, 1, 0 };
	struct tmu_image img = { 2, 1, 4, px };
	struct tmu_texture *tex = tmu_texture_from_image(&img, TMU_FORMAT_RGBA16F, err, sizeof(err));
	if (CHECK(tex != NULL)) {
		const uint16_t *h = tmu_level_halves(&tex->level[0]);
		CHECK_EQ(h[0], tmu_float_to_half(srgb[128]));
		CHECK_EQ(h[1], tmu_float_to_half(srgb[10]));
		CHECK_EQ(h[2], 0x3c00);
		CHECK_EQ(h[3], tmu_float_to_half((float)(200 / 255.0)));
		CHECK_EQ(h[4], 0);
		CHECK_EQ(h[5], tmu_float_to_half(srgb[64]));
		CHECK(h[0] != tmu_float_to_half((float)(128 / 255.0)));   /* not taken as linear */
	}
	tmu_texture_destroy(tex);
	uint8_t g[1] = { 128 };
	struct tmu_image grey = { 1, 1, 1, g };
	tex = tmu_texture_from_image(&grey, TMU_FORMAT_RGBA16F, err, sizeof(err));
	if (CHECK(tex != NULL)) {
		const uint16_t *h = tmu_level_halves(&tex->level[0]);
		CHECK(h[0] == tmu_float_to_half(srgb[128]) && h[1] == h[0] && h[2] == h[0] && h[3] == 0x3c00);
	}
	tmu_texture_destroy(tex);
	/* a procedural source: its colours decoded the same way */
	struct tmu_texture *a = tmu_procedural_create("checker:4", 16, TMU_FORMAT_RGBA16F, err, sizeof(err));
	struct tmu_texture *b = tmu_procedural_create("checker:4", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	if (CHECK(a && b)) {
		int bad = 0;
		for (uint32_t y = 0; y < 16; y++)
			for (uint32_t x = 0; x < 16; x++) {
				float fa[4], fb[4];
				tmu_texel_fetch(a, 0, x, y, fa);
				tmu_texel_fetch(b, 0, x, y, fb);
				for (int c = 0; c < 4; c++)
					bad |= tmu_float_to_half(fb[c]) != tmu_float_to_half(fa[c]) ||
					       fabsf(fa[c] - fb[c]) > 1e-3f * fb[c];
			}
		CHECK(!bad);
	}
	tmu_texture_destroy(a);
	tmu_texture_destroy(b);
}

TEST(rgba16f_moves_twice_rgba8s_bytes)
{
	/* the same run in rgba8_srgb and rgba16f: the same taps, 8 B a texel
	 * against 4 at every level. A 16x16 texture on this scene has every
	 * texel of its chain read, and the L2 holds it whole, so the DRAM reads
	 * each 64 B line of the chain once: RGBA8 16 + 4 + 1 lines for levels
	 * 0-2 (16x16, 8x8, 4x4), RGBA16F twice that, 32 + 8 + 2; levels 3 and
	 * 4 (2x2, 1x1) take a line each in both (16 and 4 B against 32 and 8) */
	struct fmt_run runs[2] = { { .format = "rgba8_srgb" }, { .format = "rgba16f" } };
	char msg[600];
	for (int i = 0; i < 2; i++) {
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 96;
		cfg.scene.height = 64;
		cfg.texture.size = 16;
		cfg.sampler.filter = TMU_FILTER_TRILINEAR;
		CHECK(sim_config_set(&cfg, "texture.format", runs[i].format, "t", msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		runs[i].ok = CHECK(tex != NULL) && CHECK(sim_run(&cfg, NULL, tex, &runs[i].r, msg, sizeof(msg)) == 0);
		tmu_texture_destroy(tex);
	}
	if (runs[0].ok && runs[1].ok) {
		const struct sim_result *a = &runs[0].r, *b = &runs[1].r;
		fprintf(stderr, "  rgba8_srgb DRAM bytes %llu, L1 misses %llu; rgba16f DRAM bytes %llu, L1 misses %llu\n",
			(unsigned long long)a->mem.dram.bytes, (unsigned long long)a->mem.l1.misses,
			(unsigned long long)b->mem.dram.bytes, (unsigned long long)b->mem.l1.misses);
		CHECK_EQ(b->tmu.taps, a->tmu.taps);
		CHECK_EQ(b->mem.texture_bytes, 2 * a->mem.texture_bytes);
		CHECK_EQ(b->mem.hier.texel_bytes, 8 * b->tmu.taps);
		CHECK_EQ(a->mem.hier.texel_bytes, 4 * a->tmu.taps);
		CHECK_EQ(a->mem.dram.bytes, (16 + 4 + 1 + 2) * 64);
		CHECK_EQ(b->mem.dram.bytes, (32 + 8 + 2 + 2) * 64);
		CHECK_EQ(b->mem.dram.bytes - 2 * 64, 2 * (a->mem.dram.bytes - 2 * 64));
		CHECK(b->mem.l1.misses > a->mem.l1.misses);
		CHECK_EQ(b->mem.l1.accesses, b->mem.l1.hits + b->mem.l1.misses);
		CHECK_EQ(b->mem.l2.bytes_in, b->mem.hier.dram_bytes_requested);
		CHECK_EQ(b->mem.l1.bytes_in, b->mem.hier.l2_bytes_requested);
	}
	for (int i = 0; i < 2; i++)
		sim_result_free(&runs[i].r);
}

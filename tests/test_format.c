/* test_format.c — sRGB and UNORM tables and encoders. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test.h"
#include "tmu_format.h"

TEST(srgb_round_trip_every_value)
{
	const float *t = tmu_srgb8_table();
	for (int i = 0; i < 256; i++)
		if (!CHECK_EQ(tmu_srgb_encode8(t[i]), i))
			break;
	for (int i = 1; i < 256; i++)
		CHECK(t[i] > t[i - 1]);
}

TEST(srgb_decode_known_values)
{
	const float *t = tmu_srgb8_table();
	CHECK(t[0] == 0.0f);
	CHECK(t[255] == 1.0f);
	/* IEC 61966-2-1: linear segment below 0.04045, power 2.4 above. */
	CHECK_NEAR(t[10], (10 / 255.0) / 12.92, 1e-7);
	CHECK_NEAR(t[128], pow((128 / 255.0 + 0.055) / 1.055, 2.4), 1e-7);
	CHECK_NEAR(t[128], 0.2158605, 1e-6);
	CHECK_EQ(tmu_srgb_encode8(0.5f), 188);
	CHECK_EQ(tmu_srgb_encode8(-1.0f), 0);
	CHECK_EQ(tmu_srgb_encode8(2.0f), 255);
	CHECK_EQ(tmu_srgb_encode8(NAN), 0);
}

static float float_bits(uint32_t b)
{
	float f;
	memcpy(&f, &b, sizeof(f));
	return f;
}

TEST(srgb_encoder_table_equals_definition)
{
	/* Every 61st float of [0, 1] and the 7 floats around each step of the
	 * exact encoder; TMUSIM_TEST_EXHAUSTIVE=1 checks all 1,065,353,217
	 * (about 20 s; passed on 2026-12-14 with this machine's libm). */
	const char *all = getenv("TMUSIM_TEST_EXHAUSTIVE");
	uint32_t stride = all && all[0] == '1' ? 1 : 61;
	uint64_t bad = 0, seen = 0;
	for (uint32_t b = 0; b <= 0x3f800000u; b += stride, seen++)
		bad += tmu_srgb_encode8(float_bits(b)) != tmu_srgb_encode8_exact(float_bits(b));
	/* the steps, found independently by a linear scan of the sample */
	unsigned steps = 0;
	uint8_t prev = 0;
	for (uint32_t b = 0; b <= 0x3f800000u; b += 4096) {
		uint8_t e = tmu_srgb_encode8_exact(float_bits(b));
		if (e == prev)
			continue;
		/* walk back to the exact step, then check around it */
		uint32_t lo = b - 4096, hi = b;
		while (hi - lo > 1) {
			uint32_t mid = lo + (hi - lo) / 2;
			if (tmu_srgb_encode8_exact(float_bits(mid)) >= e)
				hi = mid;
			else
				lo = mid;
		}
		for (uint32_t k = hi - 3; k <= hi + 3; k++)
			bad += tmu_srgb_encode8(float_bits(k)) != tmu_srgb_encode8_exact(float_bits(k));
		steps++;
		prev = e;
	}
	if (bad)
		printf("    %llu of %llu floats differ\n", (unsigned long long)bad,
		       (unsigned long long)seen);
	CHECK_EQ(bad, 0);
	CHECK(steps >= 200);   /* coarse sampling merges a few steps near 0 */
	CHECK_EQ(tmu_srgb_encode8(INFINITY), 255);
	CHECK_EQ(tmu_srgb_encode8(-INFINITY), 0);
	CHECK_EQ(tmu_srgb_encode8(1e-45f), tmu_srgb_encode8_exact(1e-45f));
}

TEST(unorm_round_trip_every_value)
{
	const float *t = tmu_unorm8_table();
	for (int i = 0; i < 256; i++)
		if (!CHECK_EQ(tmu_unorm_encode8(t[i]), i))
			break;
	CHECK_EQ(tmu_format_bytes(TMU_FORMAT_R8_UNORM), 1);
	CHECK_EQ(tmu_format_bytes(TMU_FORMAT_RGBA8_SRGB), 4);
	enum tmu_format f;
	CHECK(tmu_format_parse("rgba8_srgb", &f) == 0 && f == TMU_FORMAT_RGBA8_SRGB);
	CHECK(tmu_format_parse("bc9", &f) < 0);
}

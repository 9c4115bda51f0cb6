/* test_format.c — sRGB and UNORM tables and encoders. */
#include <math.h>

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

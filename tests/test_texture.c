/* test_texture.c — mip chains, procedural textures. */
#include <string.h>

#include "test.h"
#include "tmu_procedural.h"
#include "tmu_texture.h"

static struct tmu_texture *constant_tex(enum tmu_format f, uint32_t w, uint32_t h,
					const uint8_t v[8])
{
	char err[200];
	struct tmu_texture *t = tmu_texture_create(f, w, h, 0, err, sizeof(err));
	if (!t)
		return NULL;
	unsigned bpp = tmu_format_bytes(f);
	for (size_t i = 0; i < (size_t)w * h; i++)
		memcpy(t->level[0].data + i * bpp, v, bpp);
	tmu_texture_build_mips(t);
	return t;
}

TEST(mip_sizes_even_and_odd)
{
	char err[200];
	CHECK_EQ(tmu_full_levels(512, 512), 10);
	CHECK_EQ(tmu_full_levels(600, 400), 10);
	CHECK_EQ(tmu_full_levels(1, 1), 1);
	CHECK_EQ(tmu_full_levels(37, 19), 6);
	struct tmu_texture *t = tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 37, 19, 0, err, sizeof(err));
	if (!CHECK(t != NULL))
		return;
	static const uint32_t w[6] = { 37, 18, 9, 4, 2, 1 }, h[6] = { 19, 9, 4, 2, 1, 1 };
	CHECK_EQ(t->levels, 6);
	for (unsigned k = 0; k < 6; k++) {
		CHECK_EQ(t->level[k].width, w[k]);
		CHECK_EQ(t->level[k].height, h[k]);
	}
	tmu_texture_destroy(t);
}

TEST(mip_chain_of_constant_is_constant)
{
	/* RGBA16F reads all 8 bytes as halves 0x64c8, 0x8007, 0x3c00, 0x4000 */
	static const uint8_t v[8] = { 200, 100, 7, 128, 0x00, 0x3c, 0x00, 0x40 };
	static const uint32_t sizes[][2] = { { 64, 64 }, { 37, 19 }, { 1, 9 }, { 5, 3 }, { 600, 400 } };
	for (enum tmu_format f = 0; f < TMU_FORMAT_COUNT; f++) {
		for (size_t s = 0; s < sizeof(sizes) / sizeof(sizes[0]); s++) {
			struct tmu_texture *t = constant_tex(f, sizes[s][0], sizes[s][1], v);
			if (!CHECK(t != NULL))
				return;
			unsigned bpp = tmu_format_bytes(f);
			int bad = 0;
			for (unsigned k = 0; k < t->levels; k++) {
				const struct tmu_level *l = &t->level[k];
				for (size_t i = 0; i < (size_t)l->width * l->height; i++)
					bad |= memcmp(l->data + i * bpp, v, bpp) != 0;
			}
			CHECK(!bad);
			tmu_texture_destroy(t);
		}
	}
}

TEST(mip_odd_sizes_use_area_weights)
{
	char err[200];
	/* 5 texels -> 2: output 0 covers [0, 2.5): weights 0.4, 0.4, 0.2. */
	struct tmu_texture *t = tmu_texture_create(TMU_FORMAT_R8_UNORM, 5, 1, 0, err, sizeof(err));
	if (!CHECK(t != NULL))
		return;
	static const uint8_t row[5] = { 0, 0, 255, 0, 100 };
	memcpy(t->level[0].data, row, 5);
	tmu_texture_build_mips(t);
	CHECK_EQ(t->level[1].width, 2);
	CHECK_EQ(t->level[1].data[0], 51);           /* 0.2 * 255 */
	CHECK_EQ(t->level[1].data[1], 51 + 40);      /* 0.2 * 255 + 0.4 * 100 */
	/* 2 -> 1: plain average of the level above, (51 + 91) / 2 = 71 */
	CHECK_EQ(t->level[2].data[0], 71);
	tmu_texture_destroy(t);

	/* 2x2 box in linear space for sRGB: black and white average to
	 * linear 0.5, which encodes to 188, not 128. */
	t = tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 2, 1, 0, err, sizeof(err));
	if (!CHECK(t != NULL))
		return;
	static const uint8_t px[8] = { 0, 0, 0, 255, 255, 255, 255, 255 };
	memcpy(t->level[0].data, px, 8);
	tmu_texture_build_mips(t);
	CHECK_EQ(t->level[1].data[0], 188);
	CHECK_EQ(t->level[1].data[3], 255);
	tmu_texture_destroy(t);
}

TEST(texture_size_limits)
{
	char err[200];
	CHECK(tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 100000, 100000, 0, err, sizeof(err)) == NULL);
	CHECK_CONTAINS(err, "out of range");
	CHECK(tmu_texture_create(TMU_FORMAT_RGBA8_SRGB, 0, 4, 0, err, sizeof(err)) == NULL);
	CHECK(tmu_texture_size_check(16384, 16384, err, sizeof(err)) == 0);
}

TEST(procedural_textures)
{
	char err[300];
	struct tmu_texture *c = tmu_procedural_create("checker:4", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	if (!CHECK(c != NULL))
		return;
	/* 4 squares of 4 texels: texel (0,0) light, (4,0) dark, (4,4) light. */
	CHECK_EQ(c->level[0].data[0], 235);
	CHECK_EQ(c->level[0].data[4 * 4], 20);
	CHECK_EQ(c->level[0].data[4 * (4 * 16 + 4)], 235);
	tmu_texture_destroy(c);

	struct tmu_texture *m = tmu_procedural_create("mipcolors", 64, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	if (!CHECK(m != NULL))
		return;
	CHECK_EQ(m->levels, 7);
	for (unsigned k = 1; k < m->levels; k++)
		CHECK(memcmp(m->level[k].data, m->level[k - 1].data, 3) != 0);
	tmu_texture_destroy(m);

	struct tmu_texture *a = tmu_procedural_create("noise:5", 32, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	struct tmu_texture *b = tmu_procedural_create("noise:5", 32, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	struct tmu_texture *d = tmu_procedural_create("noise:6", 32, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	if (CHECK(a && b && d)) {
		CHECK(memcmp(a->level[0].data, b->level[0].data, 32 * 32 * 4) == 0);
		CHECK(memcmp(a->level[0].data, d->level[0].data, 32 * 32 * 4) != 0);
	}
	tmu_texture_destroy(a);
	tmu_texture_destroy(b);
	tmu_texture_destroy(d);

	struct tmu_texture *g = tmu_procedural_create("grid", 512, TMU_FORMAT_R8_UNORM, err, sizeof(err));
	if (CHECK(g != NULL)) {
		CHECK(g->level[0].data[0] < 50);              /* on a line */
		CHECK(g->level[0].data[5 * 512 + 5] > 150);   /* inside a cell */
	}
	tmu_texture_destroy(g);

	CHECK(tmu_procedural_create("checker:0", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err)) == NULL);
	CHECK_CONTAINS(err, "bad parameter");
	CHECK(tmu_procedural_create("checker:x", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err)) == NULL);
	CHECK(tmu_procedural_create("plasma", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err)) == NULL);
	CHECK_CONTAINS(err, "unknown procedural texture");
	CHECK(tmu_procedural_create("mipcolors:3", 16, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err)) == NULL);
}

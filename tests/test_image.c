/* test_image.c — netpbm loaders: good files, every bad-input class. */
#include <stdlib.h>
#include <string.h>

#include "test.h"
#include "tmu_image.h"

static int parse(const char *text, size_t len, struct tmu_image *img, char *err, size_t n)
{
	return tmu_image_parse_netpbm((const uint8_t *)text, len, img, err, n);
}

TEST(netpbm_p5_p6_with_comments)
{
	char err[300];
	struct tmu_image img;
	static const char p5[] = "P5\n# a comment\n3 # width\n2\n255\n\x01\x02\x03\x04\x05\x06";
	if (CHECK(parse(p5, sizeof(p5) - 1, &img, err, sizeof(err)) == 0)) {
		CHECK_EQ(img.width, 3);
		CHECK_EQ(img.height, 2);
		CHECK_EQ(img.channels, 1);
		CHECK_EQ(img.pixels[5], 6);
		tmu_image_free(&img);
	}
	static const char p6[] = "P6 2 1 255\n\x0a\x0b\x0c\x0d\x0e\x0f";
	if (CHECK(parse(p6, sizeof(p6) - 1, &img, err, sizeof(err)) == 0)) {
		CHECK_EQ(img.channels, 4);
		CHECK_EQ(img.pixels[0], 10);
		CHECK_EQ(img.pixels[3], 255);
		CHECK_EQ(img.pixels[6], 15);
		tmu_image_free(&img);
	}
}

TEST(netpbm_p7_pam)
{
	char err[300];
	struct tmu_image img;
	static const char pam[] = "P7\nWIDTH 2\nHEIGHT 1\n# c\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n"
				  "\x01\x02\x03\x04\x05\x06\x07\x08";
	if (CHECK(parse(pam, sizeof(pam) - 1, &img, err, sizeof(err)) == 0)) {
		CHECK_EQ(img.channels, 4);
		CHECK_EQ(img.pixels[3], 4);
		CHECK_EQ(img.pixels[7], 8);
		tmu_image_free(&img);
	}
	static const char ga[] = "P7\nWIDTH 1\nHEIGHT 1\nDEPTH 2\nMAXVAL 255\nTUPLTYPE GRAYSCALE_ALPHA\nENDHDR\n\x40\x80";
	if (CHECK(parse(ga, sizeof(ga) - 1, &img, err, sizeof(err)) == 0)) {
		CHECK_EQ(img.pixels[0], 0x40);
		CHECK_EQ(img.pixels[2], 0x40);
		CHECK_EQ(img.pixels[3], 0x80);
		tmu_image_free(&img);
	}
}

TEST(netpbm_bad_inputs)
{
	char err[300];
	struct tmu_image img;
	struct {
		const char *data;
		size_t len;
		const char *msg;
	} bad[] = {
		{ "P3\n1 1\n255\n0 0 0", 0, "expected magic" },
		{ "GIF89a", 0, "expected magic" },
		{ "", 0, "expected magic" },
		{ "P5\n4 4\n255\n\x01\x02", 0, "truncated raster" },
		{ "P5\n4 4\n", 0, "truncated header" },
		{ "P5\n4 4\n65535\n", 0, "max value 65535" },
		{ "P5\n4 4\n15\n", 0, "max value 15" },
		{ "P5\n100000 100000\n255\n", 0, "out of range" },
		{ "P6\n0 4\n255\n", 0, "out of range" },
		{ "P5\n12345678901 2\n255\n", 0, "too many digits" },
		{ "P5\nx 2\n255\n", 0, "expected width" },
		{ "P7\nWIDTH 2\nHEIGHT 2\n", 0, "no ENDHDR" },
		{ "P7\nWIDTH 2\nHEIGHT 2\nDEPTH 5\nMAXVAL 255\nENDHDR\n", 0, "DEPTH 5" },
		{ "P7\nWIDTH 2\nDEPTH 1\nMAXVAL 255\nENDHDR\n", 0, "missing HEIGHT" },
		{ "P7\nWIDTH 1\nHEIGHT 1\nDEPTH 3\nMAXVAL 255\nTUPLTYPE GRAYSCALE\nENDHDR\n123", 0, "does not match" },
		{ "P7\nCOLOUR 1\nENDHDR\n", 0, "unknown PAM header keyword" },
	};
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		size_t len = strlen(bad[i].data);
		err[0] = '\0';
		CHECK(parse(bad[i].data, len, &img, err, sizeof(err)) < 0);
		CHECK_CONTAINS(err, bad[i].msg);
		CHECK(img.pixels == NULL);
	}
}

TEST(netpbm_repository_textures)
{
	char err[300];
	struct tmu_image img;
	static const struct {
		const char *path;
		uint32_t w, h;
		unsigned ch;
	} files[] = {
		{ "textures/brick.pgm", 512, 512, 1 },
		{ "textures/astronaut.ppm", 512, 512, 4 },
		{ "textures/coffee.ppm", 600, 400, 4 },
		{ "textures/grass.pgm", 512, 512, 1 },
		{ "textures/gravel.pgm", 512, 512, 1 },
	};
	for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
		if (!CHECK(tmu_image_load(files[i].path, &img, err, sizeof(err)) == 0)) {
			fprintf(stderr, "  %s\n", err);
			continue;
		}
		CHECK_EQ(img.width, files[i].w);
		CHECK_EQ(img.height, files[i].h);
		CHECK_EQ(img.channels, files[i].ch);
		struct tmu_texture *t = tmu_texture_from_image(&img, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
		CHECK(t != NULL);
		if (t)
			CHECK_EQ(t->levels, 10);
		tmu_texture_destroy(t);
		tmu_image_free(&img);
	}
	CHECK(tmu_image_load("textures/none.pgm", &img, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "none.pgm: cannot open");
}

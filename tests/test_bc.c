/* test_bc.c — block-compressed formats against hand-computed blocks, the
 * encoders' round trips, DDS input and its bad files, and compressed
 * textures through the memory model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "tmu_bc.h"
#include "tmu_dds.h"
#include "tmu_image.h"
#include "tmu_quality.h"
#include "test.h"

static bool texel_is(const uint8_t *out, int i, int r, int g, int b, int a)
{
	const uint8_t *p = out + 4 * i;
	bool ok = p[0] == r && p[1] == g && p[2] == b && p[3] == a;
	if (!ok)
		fprintf(stderr, "  texel %d: (%d, %d, %d, %d), expected (%d, %d, %d, %d)\n", i, p[0], p[1],
			p[2], p[3], r, g, b, a);
	return ok;
}

TEST(bc1_bc3_decode_hand_computed_blocks)
{
	uint8_t out[64];
	/* four colours: red, blue, 2/3 red + 1/3 blue, 1/3 red + 2/3 blue;
	 * every row indexes 0, 1, 2, 3 */
	const uint8_t four[8] = { 0x00, 0xf8, 0x1f, 0x00, 0xe4, 0xe4, 0xe4, 0xe4 };
	tmu_bc1_decode(four, out, false);
	CHECK(texel_is(out, 0, 255, 0, 0, 255));
	CHECK(texel_is(out, 1, 0, 0, 255, 255));
	CHECK(texel_is(out, 2, 170, 0, 85, 255));     /* (2*255 + 0 + 1) / 3, (0 + 255 + 1) / 3 */
	CHECK(texel_is(out, 15, 85, 0, 170, 255));
	/* three colours and transparent black: c0 (blue) <= c1 (red) */
	const uint8_t three[8] = { 0x1f, 0x00, 0x00, 0xf8, 0xe4, 0xe4, 0xe4, 0xe4 };
	tmu_bc1_decode(three, out, false);
	CHECK(texel_is(out, 0, 0, 0, 255, 255));
	CHECK(texel_is(out, 2, 128, 0, 128, 255));    /* (255 + 0 + 1) / 2 */
	CHECK(texel_is(out, 3, 0, 0, 0, 0));
	/* the same block as BC3's colour part is always four colours */
	tmu_bc1_decode(three, out, true);
	CHECK(texel_is(out, 3, 170, 0, 85, 255));
	/* 565 expansion: green 32 -> (32 << 2) | (32 >> 4) = 130 */
	const uint8_t green[8] = { 0x00, 0x04, 0x00, 0x00, 0, 0, 0, 0 };
	tmu_bc1_decode(green, out, false);
	CHECK(texel_is(out, 0, 0, 130, 0, 255));
	/* BC3 alpha, eight values: a0 = 200 > a1 = 100; texels 0..7 take codes 0..7 */
	uint8_t b3[16] = { 200, 100 };
	uint64_t idx = 0;
	for (int i = 0; i < 8; i++)
		idx |= (uint64_t)i << (3 * i);
	for (int k = 0; k < 6; k++)
		b3[2 + k] = (uint8_t)(idx >> (8 * k));
	memcpy(b3 + 8, four, 8);
	tmu_bc3_decode(b3, out);
	static const int a8[8] = { 200, 100, 186, 171, 157, 143, 129, 114 };   /* ((7-i)200 + i100 + 3) / 7 */
	for (int i = 0; i < 8; i++)
		CHECK_EQ(out[4 * i + 3], a8[i]);
	CHECK_EQ(out[4 * 9 + 3], 200);
	CHECK(out[0] == 255 && out[1] == 0);          /* the colour block */
	/* six values plus 0 and 255: a0 = 50 <= a1 = 150 */
	b3[0] = 50;
	b3[1] = 150;
	tmu_bc3_decode(b3, out);
	static const int a6[8] = { 50, 150, 70, 90, 110, 130, 0, 255 };      /* ((5-i)50 + i150 + 2) / 5 */
	for (int i = 0; i < 8; i++)
		CHECK_EQ(out[4 * i + 3], a6[i]);
}

/* A little-endian bit writer for hand-built BC7 blocks. */
struct bw {
	uint8_t b[16];
	unsigned pos;
};

static void put(struct bw *w, unsigned v, unsigned n)
{
	for (unsigned i = 0; i < n; i++, w->pos++)
		w->b[w->pos >> 3] |= (uint8_t)(((v >> i) & 1u) << (w->pos & 7));
}

TEST(bc7_decode_hand_computed_blocks)
{
	uint8_t out[64];
	/* mode 6: one subset, RGBA 7 bits + a p-bit per endpoint, 4-bit indices */
	struct bw w = { { 0 }, 0 };
	put(&w, 1u << 6, 7);
	static const unsigned q[4][2] = { { 0, 127 }, { 64, 64 }, { 10, 10 }, { 127, 127 } };
	for (int c = 0; c < 4; c++) {
		put(&w, q[c][0], 7);
		put(&w, q[c][1], 7);
	}
	put(&w, 0, 1);   /* p0 */
	put(&w, 1, 1);   /* p1 */
	static const unsigned idx6[16] = { 0, 15, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
	for (int i = 0; i < 16; i++)
		put(&w, idx6[i], i == 0 ? 3 : 4);
	CHECK_EQ(w.pos, 128);
	tmu_bc7_decode(w.b, out);
	/* endpoints (0, 128, 20, 254) and (255, 129, 21, 255); weight 34 of 64 for index 8 */
	CHECK(texel_is(out, 0, 0, 128, 20, 254));
	CHECK(texel_is(out, 1, 255, 129, 21, 255));
	CHECK(texel_is(out, 2, 135, 129, 21, 255));   /* (30*0 + 34*255 + 32) >> 6 = 135 */
	/* mode 1: two subsets (partition 0: columns 2 and 3 in subset 1),
	 * 6-bit RGB endpoints, a shared p-bit per subset, 3-bit indices with
	 * the anchors (texels 0 and 15) one bit shorter */
	memset(&w, 0, sizeof(w));
	put(&w, 1u << 1, 2);
	put(&w, 0, 6);
	static const unsigned e1[4] = { 0, 63, 32, 32 };
	for (int c = 0; c < 3; c++)
		for (int k = 0; k < 4; k++)
			put(&w, e1[k], 6);
	put(&w, 0, 1);   /* subset 0's p-bit */
	put(&w, 1, 1);   /* subset 1's */
	unsigned idx1[16] = { 0 };
	idx1[1] = 7;
	idx1[4] = 3;
	idx1[15] = 2;
	for (int i = 0; i < 16; i++)
		put(&w, idx1[i], (i == 0 || i == 15) ? 2 : 3);
	CHECK_EQ(w.pos, 128);
	tmu_bc7_decode(w.b, out);
	/* subset 0: 0 and (63 << 1 | 0) = 126 -> 7-bit expand 253; subset 1: 65 -> 131 */
	CHECK(texel_is(out, 0, 0, 0, 0, 255));
	CHECK(texel_is(out, 1, 253, 253, 253, 255));
	CHECK(texel_is(out, 4, 107, 107, 107, 255));  /* weight 27: (27*253 + 32) >> 6 */
	CHECK(texel_is(out, 2, 131, 131, 131, 255));
	CHECK(texel_is(out, 15, 131, 131, 131, 255));
	/* mode 4 with rotation 1 (swap red and alpha) and index selection 1
	 * (colour from the 3-bit indices, alpha from the 2-bit ones) */
	memset(&w, 0, sizeof(w));
	put(&w, 1u << 4, 5);
	put(&w, 1, 2);   /* rotation */
	put(&w, 1, 1);   /* index selection */
	static const unsigned c4[3][2] = { { 0, 31 }, { 0, 0 }, { 0, 0 } };
	for (int c = 0; c < 3; c++) {
		put(&w, c4[c][0], 5);
		put(&w, c4[c][1], 5);
	}
	put(&w, 0, 6);   /* alpha endpoints 0 and 63 */
	put(&w, 63, 6);
	unsigned i2a[16] = { 0 }, i3a[16] = { 0 };
	i2a[1] = 3;      /* 2-bit: alpha weight 64 */
	i3a[1] = 4;      /* 3-bit: colour weight 37 */
	for (int i = 0; i < 16; i++)
		put(&w, i2a[i], i == 0 ? 1 : 2);
	for (int i = 0; i < 16; i++)
		put(&w, i3a[i], i == 0 ? 2 : 3);
	CHECK_EQ(w.pos, 128);
	tmu_bc7_decode(w.b, out);
	/* before rotation texel 1: red (37*255 + 32) >> 6 = 147, alpha 255; then red <-> alpha */
	CHECK(texel_is(out, 1, 255, 0, 0, 147));
	CHECK(texel_is(out, 0, 0, 0, 0, 0));
	/* the reserved mode (no mode bit) is transparent black */
	uint8_t zero[16] = { 0 };
	memset(out, 7, sizeof(out));
	tmu_bc7_decode(zero, out);
	CHECK(texel_is(out, 5, 0, 0, 0, 0));
}

TEST(bc_encoders_round_trip_within_stated_psnr)
{
	/* every shared texture through each encoder: PSNR of the decoded
	 * texels against the originals (RGB) */
	static const char *const files[] = { "textures/astronaut.ppm",
					     "textures/coffee.ppm",
					     "textures/brick.pgm" };
	static const enum tmu_compression cs[3] = { TMU_COMPRESSION_BC1, TMU_COMPRESSION_BC3,
						    TMU_COMPRESSION_BC7 };
	static const double floor_db[3] = { 30.0, 30.0, 33.0 };   /* stated in docs/memory.md */
	char msg[300];
	for (int f = 0; f < 3; f++) {
		struct tmu_image img;
		if (!CHECK(tmu_image_load(files[f], &img, msg, sizeof(msg)) == 0))
			continue;
		uint32_t w = img.width & ~3u, h = img.height & ~3u;
		uint8_t *a = malloc((size_t)w * h * 3), *b = malloc((size_t)w * h * 3);
		uint8_t *mask = malloc((size_t)w * h);
		memset(mask, 1, (size_t)w * h);
		for (int c = 0; c < 3; c++) {
			for (uint32_t by = 0; by < h; by += 4) {
				for (uint32_t bx = 0; bx < w; bx += 4) {
					uint8_t in[64], blk[16], dec[64];
					for (int i = 0; i < 16; i++) {
						size_t s = (size_t)(by + i / 4) * img.width + bx + i % 4;
						for (int k = 0; k < 3; k++)
							in[4 * i + k] = img.pixels[img.channels * s + (img.channels == 1 ? 0 : k)];
						in[4 * i + 3] = 255;
					}
					tmu_bc_encode(cs[c], in, blk);
					tmu_bc_decode(cs[c], blk, dec);
					for (int i = 0; i < 16; i++) {
						size_t d = (size_t)(by + i / 4) * w + bx + i % 4;
						memcpy(a + 3 * d, in + 4 * i, 3);
						memcpy(b + 3 * d, dec + 4 * i, 3);
						CHECK_EQ(dec[4 * i + 3], 255);
					}
				}
			}
			double psnr = tmu_quality_psnr(tmu_quality_mse(a, b, mask, w, h));
			fprintf(stderr, "  %s %s: %.2f dB\n", tmu_compression_names[cs[c]], files[f], psnr);
			CHECK(psnr > floor_db[c]);
		}
		free(a);
		free(b);
		free(mask);
		tmu_image_free(&img);
	}
	/* transparent texels go to BC1's transparent black */
	uint8_t in[64], blk[8], dec[64];
	for (int i = 0; i < 16; i++) {
		in[4 * i] = (uint8_t)(i * 16);
		in[4 * i + 1] = 40;
		in[4 * i + 2] = 200;
		in[4 * i + 3] = i < 4 ? 0 : 255;
	}
	tmu_bc1_encode(in, blk);
	tmu_bc1_decode(blk, dec, false);
	CHECK(dec[3] == 0 && dec[4 * 5 + 3] == 255);
}

/* A DDS file in memory: a legacy DXT1 header, or DX10 when dxgi != 0. */
static size_t make_dds(uint8_t *b, uint32_t w, uint32_t h, uint32_t mips, const char *cc,
		       uint32_t dxgi, const uint8_t *data, size_t n)
{
	memset(b, 0, 148);
	memcpy(b, "DDS ", 4);
	uint32_t v[32] = { 0 };
	v[0] = 124;
	v[1] = 0x1007 | (mips > 1 ? 0x20000 : 0);
	v[2] = h;
	v[3] = w;
	v[6] = mips;
	v[18] = 32;          /* pixel format size */
	v[19] = 0x4;         /* FOURCC */
	memcpy(&v[20], cc, 4);
	for (int i = 0; i < 31; i++)
		for (int k = 0; k < 4; k++)
			b[4 + 4 * i + k] = (uint8_t)(v[i] >> (8 * k));
	memcpy(b + 4 + 80, cc, 4);
	size_t off = 128;
	if (dxgi) {
		uint32_t x[5] = { dxgi, 3, 0, 1, 0 };
		for (int i = 0; i < 5; i++)
			for (int k = 0; k < 4; k++)
				b[128 + 4 * i + k] = (uint8_t)(x[i] >> (8 * k));
		off = 148;
	}
	memcpy(b + off, data, n);
	return off + n;
}

TEST(dds_input_and_bad_files)
{
	char msg[400];
	uint8_t data[256], file[512];
	/* 8x8 DXT1 with 4 levels: 4 + 1 + 1 + 1 blocks of 8 bytes */
	const uint8_t four[8] = { 0x00, 0xf8, 0x1f, 0x00, 0xe4, 0xe4, 0xe4, 0xe4 };
	for (int i = 0; i < 7; i++)
		memcpy(data + 8 * i, four, 8);
	size_t n = make_dds(file, 8, 8, 4, "DXT1", 0, data, 56);
	struct tmu_texture *t = tmu_dds_parse(file, n, msg, sizeof(msg));
	if (CHECK(t)) {
		CHECK(t->levels == 4 && t->compression == TMU_COMPRESSION_BC1);
		CHECK(t->level[0].data[4 * 2] == 170);          /* texel (2, 0): the 2/3 colour */
		CHECK(t->level[3].width == 1 && t->level[3].data[0] == 255);
	}
	tmu_texture_destroy(t);
	/* DX10 BC7 (sRGB), one level */
	memset(data, 0, 16);
	data[0] = 0x40;
	n = make_dds(file, 4, 4, 1, "DX10", 99, data, 16);
	t = tmu_dds_parse(file, n, msg, sizeof(msg));
	CHECK(t && t->compression == TMU_COMPRESSION_BC7 && t->format == TMU_FORMAT_RGBA8_SRGB);
	tmu_texture_destroy(t);
	/* legacy RGBA8 (pixel-format masks), 2x2 with 2 levels, and DX10 RGBA8 UNORM */
	for (int i = 0; i < 20; i++)
		data[i] = (uint8_t)(10 * i);
	n = make_dds(file, 2, 2, 2, "\0\0\0\0", 0, data, 20);
	static const uint32_t rgb[6] = { 0x41, 0, 32, 0xff, 0xff00, 0xff0000 };
	for (int i = 0; i < 6; i++)
		for (int k = 0; k < 4; k++)
			file[4 + 76 + 4 * i + k] = (uint8_t)(rgb[i] >> (8 * k));
	for (int k = 0; k < 4; k++)
		file[4 + 100 + k] = (uint8_t)(0xff000000u >> (8 * k));
	t = tmu_dds_parse(file, n, msg, sizeof(msg));
	if (CHECK(t)) {
		CHECK(t->levels == 2 && t->compression == TMU_COMPRESSION_NONE);
		CHECK(t->level[0].data[5] == 50 && t->level[1].data[3] == 190);
	}
	tmu_texture_destroy(t);
	n = make_dds(file, 2, 1, 1, "DX10", 28, data, 8);
	t = tmu_dds_parse(file, n, msg, sizeof(msg));
	CHECK(t && t->format == TMU_FORMAT_RGBA8_UNORM && t->level[0].data[7] == 70);
	tmu_texture_destroy(t);
	/* BC4 and BC5, legacy FourCC and DX10, hand-computed blocks:
	 * red 200, 100 (eight values), texel 0 index 2: (6 * 200 + 100) / 7 =
	 * 185.7 -> 186, the others index 0 -> 200; green 10, 50 (six values),
	 * texel 0 index 1 -> 50, the others 10 */
	static const uint8_t red[8] = { 200, 100, 0x02, 0, 0, 0, 0, 0 };
	static const uint8_t green[8] = { 10, 50, 0x01, 0, 0, 0, 0, 0 };
	static const char *const bc4cc[3] = { "ATI1", "BC4U", "DX10" };
	for (int v = 0; v < 3; v++) {
		for (int i = 0; i < 7; i++)
			memcpy(data + 8 * i, red, 8);
		n = make_dds(file, 8, 8, 4, bc4cc[v], v == 2 ? 80 : 0, data, 56);
		t = tmu_dds_parse(file, n, msg, sizeof(msg));
		if (CHECK(t)) {
			CHECK(t->compression == TMU_COMPRESSION_BC4 && t->format == TMU_FORMAT_RGBA8_UNORM);
			CHECK(t->levels == 4);
			const uint8_t *p = t->level[0].data;
			CHECK(p[0] == 186 && p[1] == 0 && p[2] == 0 && p[3] == 255);
			CHECK(p[4] == 200 && p[4 * 63] == 200);
			CHECK(t->level[3].data[0] == 186);
		}
		tmu_texture_destroy(t);
	}
	static const char *const bc5cc[3] = { "ATI2", "BC5U", "DX10" };
	for (int v = 0; v < 3; v++) {
		memcpy(data, red, 8);
		memcpy(data + 8, green, 8);
		n = make_dds(file, 4, 4, 1, bc5cc[v], v == 2 ? 83 : 0, data, 16);
		t = tmu_dds_parse(file, n, msg, sizeof(msg));
		if (CHECK(t)) {
			CHECK(t->compression == TMU_COMPRESSION_BC5 && t->format == TMU_FORMAT_RGBA8_UNORM);
			const uint8_t *p = t->level[0].data;
			CHECK(p[0] == 186 && p[1] == 50 && p[2] == 0 && p[3] == 255);
			CHECK(p[4] == 200 && p[5] == 10 && p[4 * 15 + 1] == 10);
		}
		tmu_texture_destroy(t);
	}
	/* malformed */
	n = make_dds(file, 8, 8, 4, "DXT1", 0, data, 56);
	CHECK(!tmu_dds_parse(file, 100, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "shorter than its 128-byte header");
	CHECK(!tmu_dds_parse(file, n - 1, msg, sizeof(msg)));        /* truncated data */
	CHECK_CONTAINS(msg, "DDS data is 55 bytes");
	file[0] = 'X';
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "bad magic");
	n = make_dds(file, 8, 8, 5, "DXT1", 0, data, 56);               /* 8x8 has 4 levels */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "mip count 5");
	n = make_dds(file, 100000, 8, 1, "DXT1", 0, data, 8);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS size 100000x8");
	n = make_dds(file, 4, 4, 1, "ATI3", 0, data, 16);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "FourCC");
	n = make_dds(file, 4, 4, 1, "ATI2", 0, data, 8);                /* BC5 needs 16 bytes */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 8 bytes from byte offset 128");
	n = make_dds(file, 4, 4, 1, "ATI1", 0, data, 16);               /* BC4 needs 8 */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 16 bytes from byte offset 128");
	n = make_dds(file, 4, 4, 1, "DX10", 83, data, 15);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 15 bytes from byte offset 148");
	n = make_dds(file, 8, 8, 4, "DX10", 80, data, 55);              /* 7 blocks of 8 */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 55 bytes from byte offset 148");
	n = make_dds(file, 4, 4, 1, "DX10", 95, data, 16);              /* BC6H */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DXGI format 95 not supported");
	n = make_dds(file, 4, 4, 1, "DXT1", 0, data, 8);
	file[4] = 100;                                                  /* header size */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS header size 100");
	n = make_dds(file, 4, 4, 1, "DXT1", 0, data, 8);
	file[4 + 108] = 0x00;
	file[4 + 109] = 0x02;                                           /* cube map */
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "cube maps");
	/* through the command line: a one-line error naming the file */
	const char *tmp = test_tmpdir("dds");
	char path[1100], d[1200], out[4096], err[4096];
	snprintf(path, sizeof(path), "%s/bad.dds", tmp);
	snprintf(d, sizeof(d), "%s/out", tmp);
	CHECK(test_write_file(path, file, 50));
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--texture", path, "--out", d, NULL), 2);
	CHECK_CONTAINS(err, "bad.dds: not a DDS file");
	CHECK(strchr(err, '\n') == err + strlen(err) - 1);
	CHECK(!test_file_exists(d));
}

TEST(compressed_textures_through_the_memory_model)
{
	char msg[600];
	for (int mode = 0; mode < 3; mode++) {
		struct sim_config cfg;
		sim_config_default(&cfg);
		cfg.scene.width = 96;
		cfg.scene.height = 64;
		cfg.sampler.filter = TMU_FILTER_TRILINEAR;
		CHECK(sim_config_set(&cfg, "texture.format", mode == 1 ? "bc3" : "bc1", "t", msg, sizeof(msg)) == 0);
		if (mode == 2)
			CHECK(sim_config_set(&cfg, "memory.l1_holds", "decoded", "t", msg, sizeof(msg)) == 0);
		struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		struct sim_result *r = calloc(2, sizeof(*r));
		if (!CHECK(tex && r) || !CHECK(sim_run(&cfg, NULL, tex, r, msg, sizeof(msg)) == 0)) {
			tmu_texture_destroy(tex);
			free(r);
			return;
		}
		cfg.texture.format = SIM_TEXFORMAT_AUTO;
		struct tmu_texture *plain = sim_texture_load(&cfg.texture, msg, sizeof(msg));
		CHECK(sim_run(&cfg, NULL, plain, &r[1], msg, sizeof(msg)) == 0);
		const struct sim_mem_result *m = &r->mem, *u = &r[1].mem;
		unsigned bb = mode == 1 ? 16 : 8;
		/* layouts address blocks: a 4x4 block of 8 (16) bytes per 64 texel bytes */
		CHECK_EQ(m->hier.texel_reads, r->tmu.taps);
		CHECK_EQ(m->l1.accesses, m->l1.hits + m->l1.misses);
		CHECK_EQ(m->l2.bytes_in, m->hier.dram_bytes_requested);
		if (mode < 2) {
			CHECK_EQ(m->hier.texel_bytes, r->tmu.taps * bb);
			CHECK_EQ(m->l1.bytes_in, m->hier.l2_bytes_requested);
			CHECK(m->l1.misses < u->l1.misses);           /* more texels per line */
			CHECK(m->dram.bytes * 3 < u->dram.bytes);     /* 4x-8x less traffic */
		} else {
			/* decoded in the L1: the L1 behaves as for RGBA8, the levels below move blocks */
			CHECK_EQ(m->l1.misses, u->l1.misses);
			CHECK_EQ(m->l1.bytes_in, u->l1.bytes_in);
			CHECK_EQ(m->hier.l2_bytes_requested * 8, m->l1.bytes_in);   /* one 8 B block per 64 B line */
			CHECK(m->dram.bytes * 3 < u->dram.bytes);
		}
		for (int i = 0; i < 2; i++)
			sim_result_free(&r[i]);
		free(r);
		tmu_texture_destroy(tex);
		tmu_texture_destroy(plain);
	}
	/* timed with decode on fill: the same L1 counters and block traffic as
	 * the functional run, every pixel retired */
	struct sim_config cfg;
	sim_config_default(&cfg);
	cfg.scene.width = 96;
	cfg.scene.height = 64;
	CHECK(sim_config_set(&cfg, "texture.format", "bc1", "t", msg, sizeof(msg)) == 0);
	cfg.memory.l1_holds = SIM_L1_DECODED;
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	struct sim_result *r = calloc(2, sizeof(*r));
	if (CHECK(tex && r) && CHECK(sim_run(&cfg, NULL, tex, &r[0], msg, sizeof(msg)) == 0)) {
		cfg.timing.mode = SIM_MODE_TIMED;
		CHECK(sim_config_check(&cfg, msg, sizeof(msg)) == 0);
		if (CHECK(sim_run(&cfg, NULL, tex, &r[1], msg, sizeof(msg)) == 0)) {
			CHECK_EQ(r[1].mem.l1.misses, r[0].mem.l1.misses);
			CHECK_EQ(r[1].mem.l1.bytes_in, r[0].mem.l1.bytes_in);
			CHECK_EQ(r[1].mem.hier.l2_bytes_requested, r[0].mem.hier.l2_bytes_requested);
			CHECK_EQ(r[1].mem.l2.misses, r[0].mem.l2.misses);
			CHECK_EQ(r[1].timing.r.pipe.pixels, r[1].covered_pixels);
		}
	}
	if (r) {
		sim_result_free(&r[0]);
		sim_result_free(&r[1]);
	}
	free(r);
	tmu_texture_destroy(tex);
}

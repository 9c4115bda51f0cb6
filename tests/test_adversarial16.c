/* test_adversarial16.c — bad input and corner cases of issue 16 (texture
 * bindings, texture types, request kinds, trace format v2) found by an
 * adversarial review, each with the clear error or result it should give. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_memory.h"
#include "sim_config.h"
#include "test.h"

static char out[1 << 16], err[1 << 14];

static void write_text(const char *path, const char *text)
{
	CHECK(test_write_file(path, text, strlen(text)));
}

/* A v2 header announcing more layers (or 3D slices) than a run can bind is
 * refused naming the header's texture and texture.layers, not reported as
 * a mismatch with a run that "binds 1". */
TEST(adv16_trace_header_layers_beyond_the_limit_are_named)
{
	const char *dir = test_tmpdir("adv16_layers");
	char tr[1100], o[1100];
	snprintf(tr, sizeof(tr), "%s/deep.trace", dir);
	snprintf(o, sizeof(o), "%s/o", dir);
	write_text(tr, "TMUSIM-TRACE 2\nscreen 8 6\n"
		   "texture 0 format=rgba8_unorm size=16x16x4096 type=3d source=checker:4\n"
		   "records\n0 0 0 0 0 implicit 0.5 0.5 0.01 0 0 0.01 0.5 0 0\n");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", o,
			  "--filter", "trilinear", NULL), 2);
	CHECK_CONTAINS(err, "header texture 0: texture.layers: bad value (got \"4096\"");
	write_text(tr, "TMUSIM-TRACE 2\nscreen 8 6\n"
		   "texture 0 format=rgba8_unorm size=16x16x65536 type=array source=checker:4\n"
		   "records\n0 0 0 0 0 implicit 0.5 0.5 0.01 0 0 0.01 65535\n");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", o, NULL), 2);
	CHECK_CONTAINS(err, "header texture 0: texture.layers: bad value (got \"65536\"");
	CHECK(!test_file_exists(o));
}

/* A gap in the bindings names where the bound texture was set (the INI
 * file and line), not whatever option came last (it said "--out: ..."). */
TEST(adv16_binding_gap_names_the_file_that_bound_the_texture)
{
	const char *dir = test_tmpdir("adv16_gap");
	char ini[1100], o[1100];
	snprintf(ini, sizeof(ini), "%s/t3.ini", dir);
	snprintf(o, sizeof(o), "%s/o", dir);
	write_text(ini, "[texture3]\nsource = grid:8\n");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "run", "--config", ini, "--width", "16",
			  "--height", "12", "--quiet", "--out", o, NULL), 2);
	CHECK_CONTAINS(err, "t3.ini:2: texture3.source: bound, but texture1.source is empty");
	CHECK(!strstr(err, "--out"));
}

/* The --max-memory estimate counts every binding's texture, every slice of
 * an array, a cube or a 3D texture, and rgba16f's 8 bytes a texel: four
 * 8192^2 rgba16f bindings peaked at 4.8 GB under --max-memory 1G, the
 * estimate having counted texture 0 at 4 bytes a texel. */
TEST(adv16_memory_estimate_counts_bindings_slices_and_texel_size)
{
	struct sim_config cfg;
	char msg[300];
	struct cli_mem_estimate e;
	const uint64_t chain = 2048ull * 2048 * 4;   /* level 0 of one 2048^2 RGBA8 slice */
	sim_config_default(&cfg);
	CHECK(sim_config_set(&cfg, "texture.size", "2048", "test", msg, sizeof(msg)) == 0);
	cli_mem_estimate_run(&e, &cfg, 1, 0);
	uint64_t one = e.total;
	CHECK(one >= chain);
	CHECK(sim_config_set(&cfg, "texture.type", "array", "test", msg, sizeof(msg)) == 0);
	CHECK(sim_config_set(&cfg, "texture.layers", "64", "test", msg, sizeof(msg)) == 0);
	cli_mem_estimate_run(&e, &cfg, 1, 0);
	CHECK(e.total >= 64 * chain);
	CHECK(sim_config_set(&cfg, "texture.type", "cube", "test", msg, sizeof(msg)) == 0);
	cli_mem_estimate_run(&e, &cfg, 1, 0);
	CHECK(e.total >= 6 * chain);
	CHECK(sim_config_set(&cfg, "texture.type", "2d", "test", msg, sizeof(msg)) == 0);
	CHECK(sim_config_set(&cfg, "texture.format", "rgba16f", "test", msg, sizeof(msg)) == 0);
	cli_mem_estimate_run(&e, &cfg, 1, 0);
	CHECK(e.total >= 2 * chain);
	CHECK(sim_config_set(&cfg, "texture.format", "rgba8_srgb", "test", msg, sizeof(msg)) == 0);
	for (int b = 1; b <= 3; b++) {
		char key[40];
		snprintf(key, sizeof(key), "texture%d.source", b);
		CHECK(sim_config_set(&cfg, key, "checker:8", "test", msg, sizeof(msg)) == 0);
		snprintf(key, sizeof(key), "texture%d.size", b);
		CHECK(sim_config_set(&cfg, key, "2048", "test", msg, sizeof(msg)) == 0);
	}
	cli_mem_estimate_run(&e, &cfg, 1, 0);
	CHECK(e.total >= 4 * chain);
	CHECK(e.total >= one + 3 * chain);
}

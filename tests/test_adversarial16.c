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

/* Timed mode counted a DRAM burst for the region of the burst's address:
 * the last level of a 3D r8 texture placed last ends 16 bytes into its L2
 * line, the line's second burst fell outside every region and the
 * conservation check stopped the run ("dram_bursts: 1 counted outside
 * every region"). Bursts count for the request's region, as in the
 * functional path, so both modes give the binding the same bursts. */
TEST(adv16_timed_bursts_past_a_texture_end_count_for_its_region)
{
	const char *dir = test_tmpdir("adv16_bursts");
	char tr[1100], of[1100], ot[1100], rf[1200], rt[1200];
	snprintf(tr, sizeof(tr), "%s/two.trace", dir);
	snprintf(of, sizeof(of), "%s/f", dir);
	snprintf(ot, sizeof(ot), "%s/t", dir);
	write_text(tr, "TMUSIM-TRACE 2\nscreen 1 1\n"
		   "texture 0 format=r8_unorm size=16x16x1 type=2d source=grid:4\n"
		   "texture 1 format=r8_unorm size=16x16x8 type=3d source=grid:4\n"
		   "set sampler.filter=nearest\n"
		   "records\n0 0 0 1 0 lod 0.44 0.32 4 0.94\n");
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", of, NULL), 0);
	CHECK_EQ(test_cli(out, sizeof(out), err, sizeof(err), "replay", tr, "--quiet", "--out", ot,
			  "--mode", "timed", NULL), 0);
	CHECK(!strstr(err, "outside every region"));
	snprintf(rf, sizeof(rf), "%s/report.txt", of);
	snprintf(rt, sizeof(rt), "%s/report.txt", ot);
	size_t lf, lt;
	char *a = test_read_file(rf, &lf), *b = test_read_file(rt, &lt);
	CHECK(a && b);
	if (a && b) {
		const char *sa = strstr(a, "[result.binding1]"), *sb = strstr(b, "[result.binding1]");
		CHECK(sa && sb);
		if (sa && sb) {
			const char *da = strstr(sa, "\ndram_bursts = "), *db = strstr(sb, "\ndram_bursts = ");
			CHECK(da && db);
			if (da && db)
				CHECK_EQ(strtoull(da + 15, NULL, 10), strtoull(db + 15, NULL, 10));
		}
	}
	free(a);
	free(b);
}

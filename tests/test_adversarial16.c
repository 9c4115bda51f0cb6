/* test_adversarial16.c — bad input and corner cases of issue 16 (texture
 * bindings, texture types, request kinds, trace format v2) found by an
 * adversarial review, each with the clear error or result it should give. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* test_textypes.c — the texture types of docs/math.md 11: cube-map faces,
 * projection and seams, array layers, 3D filtering and mips, the border
 * colour, min/max LOD, the requests each type refuses, and DDS input of
 * arrays, cube maps and volumes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test.h"
#include "tmu_cube.h"
#include "tmu_dds.h"
#include "tmu_filters.h"
#include "tmu_unit.h"

/* One request through a fresh unit: tmu_unit_sample's result, -100 if the
 * unit could not be made; the plan copied into *plan if asked (taps
 * malloc'ed: the caller frees plan->taps). */
static int sample1(const struct tmu_sampler_config *smp, const struct tmu_texture *tex,
		   const struct tmu_request *r, float out[4], struct tmu_plan *plan)
{
	char err[300];
	struct tmu_unit *u = tmu_unit_create(smp, tex, err, sizeof(err));
	if (!u)
		return -100;
	int rc = tmu_unit_sample(u, r, out);
	if (plan) {
		*plan = *tmu_unit_last_plan(u);
		plan->taps = malloc(sizeof(*plan->taps) * (plan->n_taps + 1));
		if (plan->taps)
			memcpy(plan->taps, tmu_unit_last_plan(u)->taps, sizeof(*plan->taps) * plan->n_taps);
		plan->ops = NULL;
	}
	tmu_unit_destroy(u);
	return rc;
}

static void smp_default(struct tmu_sampler_config *smp, enum tmu_filter f)
{
	tmu_sampler_config_default(smp);
	smp->filter = f;
}

/* Sets texel (x, y, z) of a level, RGBA8. */
static void put(struct tmu_texture *tex, unsigned level, uint32_t x, uint32_t y, uint32_t z,
		const uint8_t v[4])
{
	const struct tmu_level *l = &tex->level[level];
	memcpy(l->data + 4 * (((size_t)z * l->height + y) * l->width + x), v, 4);
}

TEST(cube_face_selection_and_coordinates_follow_table_8_19)
{
	/* one direction per major axis and sign; sc, tc, ma by hand from
	 * table 8.19, s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2 */
	static const struct {
		double dir[3];
		unsigned face;
		double s, t;
	} cases[] = {
		{ { 2, 0.5, -1 }, 0, 0.75, 0.375 },    /* +X: sc = -rz = 1, tc = -ry = -0.5 */
		{ { -2, 0.5, -1 }, 1, 0.25, 0.375 },   /* -X: sc = rz = -1, tc = -ry = -0.5 */
		{ { 0.5, 2, -1 }, 2, 0.625, 0.25 },    /* +Y: sc = rx = 0.5, tc = rz = -1 */
		{ { 0.5, -2, -1 }, 3, 0.625, 0.75 },   /* -Y: sc = rx = 0.5, tc = -rz = 1 */
		{ { 0.5, -1, 2 }, 4, 0.625, 0.75 },    /* +Z: sc = rx = 0.5, tc = -ry = 1 */
		{ { 0.5, -1, -2 }, 5, 0.375, 0.75 },   /* -Z: sc = -rx = -0.5, tc = -ry = 1 */
		{ { 1, 1, 1 }, 0, 0.0, 0.0 },          /* ties: X before Y before Z */
		{ { 0, -1, 1 }, 3, 0.5, 0.0 },
		{ { -1, 0, 1 }, 1, 1.0, 0.5 },
	};
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct tmu_cube_coord c;
		tmu_cube_project(cases[i].dir, NULL, NULL, &c);
		CHECK_EQ(c.face, cases[i].face);
		CHECK_EQ(tmu_cube_face(cases[i].dir), cases[i].face);
		CHECK_NEAR(c.s, cases[i].s, 1e-15);
		CHECK_NEAR(c.t, cases[i].t, 1e-15);
		CHECK(!c.bad);
	}
	/* tmu_cube_dir inverts the projection (interior points of every face) */
	int bad = 0;
	for (unsigned f = 0; f < 6; f++) {
		for (double s = 0.05; s < 1; s += 0.1) {
			for (double t = 0.05; t < 1; t += 0.15) {
				double d[3];
				struct tmu_cube_coord c;
				tmu_cube_dir(f, s, t, d);
				tmu_cube_project(d, NULL, NULL, &c);
				bad |= c.face != f || fabs(c.s - s) > 1e-12 || fabs(c.t - t) > 1e-12;
			}
		}
	}
	CHECK(!bad);
	/* a zero or non-finite direction is bad */
	struct tmu_cube_coord c;
	tmu_cube_project((const double[3]){ 0, 0, 0 }, NULL, NULL, &c);
	CHECK(c.bad && c.face == 0 && c.s == 0.5);
	tmu_cube_project((const double[3]){ NAN, 1, 0 }, NULL, NULL, &c);
	CHECK(c.bad);
}

TEST(cube_derivatives_projected_match_central_differences)
{
	static const double dirs[][3] = {
		{ 1.3, 0.4, -0.7 }, { -2, 0.9, 0.3 }, { 0.2, 1.1, -0.6 },
		{ 0.5, -0.8, 0.1 }, { -0.3, 0.6, 1.7 }, { 0.7, 0.2, -0.9 },
	};
	const double dx[3] = { 0.013, -0.021, 0.017 }, dy[3] = { -0.009, 0.011, 0.025 };
	int bad = 0;
	for (size_t i = 0; i < 6; i++) {
		struct tmu_cube_coord c, p, m;
		tmu_cube_project(dirs[i], dx, dy, &c);
		const double *dd[2] = { dx, dy };
		double got[2][2] = { { c.dsdx, c.dtdx }, { c.dsdy, c.dtdy } };
		for (int k = 0; k < 2; k++) {
			const double h = 1e-4;
			double a[3], b[3];
			for (int j = 0; j < 3; j++) {
				a[j] = dirs[i][j] + h * dd[k][j];
				b[j] = dirs[i][j] - h * dd[k][j];
			}
			tmu_cube_project(a, NULL, NULL, &p);
			tmu_cube_project(b, NULL, NULL, &m);
			bad |= p.face != c.face || m.face != c.face;
			bad |= fabs((p.s - m.s) / (2 * h) - got[k][0]) > 1e-8;
			bad |= fabs((p.t - m.t) / (2 * h) - got[k][1]) > 1e-8;
			bad |= got[k][0] == 0 && got[k][1] == 0;   /* not trivially zero */
		}
	}
	CHECK(!bad);
}

/* A texel's centre on the cube |p|_inf = 1. */
static void texel_centre(unsigned f, uint32_t n, uint32_t x, uint32_t y, double p[3])
{
	tmu_cube_dir(f, (x + 0.5) / n, (y + 0.5) / n, p);
}

/* Every one of the 24 edges, every texel along it, depths 0 and 1: the
 * texel across the edge is the 3D neighbour. With n = 4 texel centres are
 * multiples of 1/4, so the comparisons are exact. */
TEST(cube_edge_adjacency_is_3d_neighbourhood)
{
	const uint32_t n = 4;
	int bad = 0, checked = 0;
	for (unsigned f = 0; f < 6; f++) {
		double centre[3];
		tmu_cube_dir(f, 0.5, 0.5, centre);
		int fmaj = fabs(centre[0]) == 1 ? 0 : fabs(centre[1]) == 1 ? 1 : 2;
		for (unsigned e = 0; e < 4; e++) {
			for (uint32_t c = 0; c < n; c++) {
				for (int d = 0; d < 2; d++) {
					/* the inside texel at the edge, and the one d + 1 beyond */
					int64_t ix, iy, ox, oy;
					switch (e) {
					case TMU_CUBE_EDGE_U0: ix = 0; iy = c; ox = -1 - d; oy = c; break;
					case TMU_CUBE_EDGE_U1: ix = n - 1; iy = c; ox = n + d; oy = c; break;
					case TMU_CUBE_EDGE_V0: ix = c; iy = 0; ox = c; oy = -1 - d; break;
					default: ix = c; iy = n - 1; ox = c; oy = n + d; break;
					}
					uint16_t g;
					uint32_t x, y;
					bool corner = tmu_cube_texel(f, n, ox, oy, &g, &x, &y);
					double p[3], q[3], gc[3];
					texel_centre(f, n, (uint32_t)ix, (uint32_t)iy, p);
					texel_centre(g, n, x, y, q);
					tmu_cube_dir(g, 0.5, 0.5, gc);
					int gmaj = fabs(gc[0]) == 1 ? 0 : fabs(gc[1]) == 1 ? 1 : 2;
					bad |= corner || g == f || gmaj == fmaj;
					bad |= g != tmu_cube_adjacency[f][e].face;
					/* q lies on face g; towards f's axis it is (2d + 1)/n
					 * below the edge, p is 1/n below it on g's axis */
					bad |= q[gmaj] != gc[gmaj];
					bad |= fabs(q[fmaj]) != 1.0 - (2.0 * d + 1) / n || q[fmaj] * centre[fmaj] < 0;
					bad |= fabs(p[gmaj]) != 1.0 - 1.0 / n || p[gmaj] * gc[gmaj] < 0;
					/* and along the edge the same */
					int other = 3 - fmaj - gmaj;
					bad |= p[other] != q[other];
					checked++;
				}
			}
		}
	}
	CHECK(!bad);
	CHECK_EQ(checked, 6 * 4 * 4 * 2);
	/* a corner region gives the face's own corner texel */
	uint16_t g;
	uint32_t x, y;
	CHECK(tmu_cube_texel(2, n, -1, n, &g, &x, &y));
	CHECK(g == 2 && x == 0 && y == n - 1);
	/* far beyond an edge: clamped to the adjacent face's far side */
	CHECK(!tmu_cube_texel(0, n, n + 9, 1, &g, &x, &y));
	CHECK(g == 5 && x == n - 1 && y == 1);
}

/* A 2x2-faced RGBA8_UNORM cube whose texel (f, x, y) has red
 * 10 + 40 f + 10 (2 y + x). */
static struct tmu_texture *numbered_cube(void)
{
	char err[200];
	struct tmu_texture *tex = tmu_texture_create_typed(TMU_FORMAT_RGBA8_UNORM, TMU_TEX_CUBE, 2, 2,
							   6, 1, err, sizeof(err));
	if (!tex)
		return NULL;
	for (uint32_t f = 0; f < 6; f++)
		for (uint32_t y = 0; y < 2; y++)
			for (uint32_t x = 0; x < 2; x++)
				put(tex, 0, x, y, f,
				    (uint8_t[4]){ (uint8_t)(10 + 40 * f + 10 * (2 * y + x)), 0, 0, 255 });
	return tex;
}

static double T(unsigned f, unsigned x, unsigned y)
{
	return (10 + 40 * f + 10 * (2 * y + x)) / 255.0;
}

TEST(cube_seamless_bilinear_at_an_edge_and_a_corner)
{
	struct tmu_texture *tex = numbered_cube();
	if (!CHECK(tex != NULL))
		return;
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_BILINEAR);
	float out[4];
	/* +X at face (s, t) = (0.9, 0.5): sc = -rz = 0.8, tc = -ry = 0, so the
	 * direction (1, 0, -0.8). u = 1.3, v = 0.5: i0 = 1, i1 = 2 (beyond the
	 * right edge), a = 0.3, j0 = 0, b = 0.5. The +X face's right edge
	 * (rz = -1) is the -Z face's left column (-Z: sc = -rx = -1), same rows. */
	struct tmu_request r = { .s = 1, .t = 0, .r = -0.8, .kind = TMU_REQ_LOD, .lod = 0 };
	double want = 0.35 * T(0, 1, 0) + 0.15 * T(5, 0, 0) + 0.35 * T(0, 1, 1) + 0.15 * T(5, 0, 1);
	CHECK_EQ(sample1(&smp, tex, &r, out, NULL), TMU_SAMPLE_OK);
	CHECK_NEAR(out[0], want, 1e-6);
	/* non-seamless: clamp-to-edge on the face, whatever the wrap modes */
	smp.cube_seamless = false;
	CHECK_EQ(sample1(&smp, tex, &r, out, NULL), TMU_SAMPLE_OK);
	CHECK_NEAR(out[0], 0.5 * T(0, 1, 0) + 0.5 * T(0, 1, 1), 1e-6);
	smp.cube_seamless = true;
	/* the corner: (s, t) = (0.9, 0.9), direction (1, -0.8, -0.8); taps
	 * (1,1) w 0.49 on +X, (2,1) w 0.21 -> -Z (0, 1), (1,2) w 0.21 -> the
	 * -Y face (+X's bottom edge ry = -1; on -Y sc = rx = 1: column 1,
	 * tc = -rz = 0.5 at this column: row 1), and (2,2) w 0.09 in the
	 * corner region: shared out, 0.03 to each of the three */
	r.t = -0.8;
	struct tmu_plan plan;
	CHECK_EQ(sample1(&smp, tex, &r, out, &plan), TMU_SAMPLE_OK);
	want = 0.52 * T(0, 1, 1) + 0.24 * T(5, 0, 1) + 0.24 * T(3, 1, 1);
	CHECK_NEAR(out[0], want, 1e-6);
	if (CHECK(plan.taps && plan.n_taps == 4)) {
		CHECK(plan.taps[1].z == 5 && plan.taps[1].x == 0 && plan.taps[1].y == 1);
		CHECK(plan.taps[2].z == 3 && plan.taps[2].x == 1 && plan.taps[2].y == 1);
		CHECK(plan.taps[3].weight == 0.0f && plan.taps[3].z == 0 && plan.taps[3].x == 1 &&
		      plan.taps[3].y == 1);   /* the missing texel: weight 0, the face's corner */
		CHECK_NEAR(plan.taps[0].weight + plan.taps[1].weight + plan.taps[2].weight, 1.0, 1e-6);
	}
	free(plan.taps);
	/* a gather there: the three texels, the corner's stand-in the face's corner texel */
	r.kind = TMU_REQ_GATHER;
	r.level = 0;
	CHECK_EQ(sample1(&smp, tex, &r, out, NULL), TMU_SAMPLE_OK);
	CHECK_NEAR(out[0], T(3, 1, 1), 1e-7);     /* i0j1 */
	CHECK_NEAR(out[1], T(0, 1, 1), 1e-7);     /* i1j1: the corner's stand-in */
	CHECK_NEAR(out[2], T(5, 0, 1), 1e-7);     /* i1j0 */
	CHECK_NEAR(out[3], T(0, 1, 1), 1e-7);     /* i0j0 */
	tmu_texture_destroy(tex);
}

/* Constant textures of every type and every kind that applies: the
 * constant. An array's layers are distinct constants and never bleed: every
 * filter, wrap, mip mode and kind returns the layer's constant, every tap
 * has z = layer. */
TEST(array_layers_never_bleed_and_every_kind_returns_the_layer)
{
	char err[200];
	const uint32_t layers = 4;
	struct tmu_texture *tex = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_2D_ARRAY, 24,
							   16, layers, 0, err, sizeof(err));
	if (!CHECK(tex != NULL))
		return;
	for (uint32_t z = 0; z < layers; z++)
		for (uint32_t y = 0; y < 16; y++)
			for (uint32_t x = 0; x < 24; x++)
				put(tex, 0, x, y, z, (uint8_t[4]){ (uint8_t)(30 + 60 * z), (uint8_t)(200 - 40 * z), 77, 255 });
	if (!CHECK(tmu_texture_build_mips(tex) == 0)) {
		tmu_texture_destroy(tex);
		return;
	}
	int bad = 0, runs = 0;
	for (int f = 0; f < TMU_FILTER_COUNT; f++)
	for (int w = 0; w < TMU_WRAP_COUNT; w++)
	for (int m = 0; m < TMU_MIP_COUNT; m++)
	for (uint32_t z = 0; z < layers; z++) {
		float want[4];
		tmu_texel_fetch_z(tex, 0, 0, 0, z, want);
		struct tmu_sampler_config smp;
		smp_default(&smp, (enum tmu_filter)f);
		smp.wrap_s = smp.wrap_t = (enum tmu_wrap)w;
		smp.mip = (enum tmu_mip)m;
		memcpy(smp.border, want, sizeof(want));   /* border: the layer's constant too */
		struct tmu_unit *u = tmu_unit_create(&smp, tex, err, sizeof(err));
		if (!CHECK(u != NULL))
			continue;
		for (int i = 0; i < 6; i++) {
			double s = -0.9 + 0.41 * i, t = 0.13 - 0.29 * i, d = exp2(i * 1.3 - 4) / 24;
			struct tmu_request rq[5] = {
				{ .s = s, .t = t, .dsdx = d, .dtdx = 0.3 * d, .dsdy = -0.1 * d, .dtdy = d,
				  .layer = (int32_t)z },
				{ .s = s, .t = t, .dsdx = 2 * d, .dtdy = d, .kind = TMU_REQ_GRAD,
				  .layer = (int32_t)z },
				{ .s = s, .t = t, .kind = TMU_REQ_LOD, .lod = i - 1.5, .layer = (int32_t)z },
				{ .x = i, .y = i % 3, .level = i % 2, .kind = TMU_REQ_FETCH, .layer = (int32_t)z },
				{ .s = s, .t = t, .kind = TMU_REQ_GATHER, .level = i % 3, .comp = 1,
				  .layer = (int32_t)z },
			};
			for (int k = 0; k < 5; k++) {
				float out[4];
				bad |= tmu_unit_sample(u, &rq[k], out) != TMU_SAMPLE_OK;
				const struct tmu_plan *p = tmu_unit_last_plan(u);
				for (uint32_t j = 0; j < p->n_taps; j++)
					bad |= p->taps[j].z != z;
				bad |= p->n_taps == 0;
				for (int c = 0; c < 4; c++)
					bad |= fabsf(out[c] - (k == 4 ? want[1] : want[c])) > 1e-6f;
				runs++;
			}
		}
		tmu_unit_destroy(u);
	}
	CHECK(!bad);
	CHECK_EQ(runs, TMU_FILTER_COUNT * TMU_WRAP_COUNT * TMU_MIP_COUNT * layers * 6 * 5);
	tmu_texture_destroy(tex);
}

TEST(constant_cube_and_3d_return_the_constant_for_every_kind)
{
	char err[300];
	struct tmu_texture *cube = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_CUBE, 16, 16,
							    6, 0, err, sizeof(err));
	struct tmu_texture *vol = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_3D, 16, 8, 8,
							   0, err, sizeof(err));
	if (!CHECK(cube && vol)) {
		tmu_texture_destroy(cube);
		tmu_texture_destroy(vol);
		return;
	}
	const uint8_t v[4] = { 90, 180, 30, 200 };
	for (uint32_t z = 0; z < 8; z++)
		for (uint32_t y = 0; y < 16; y++)
			for (uint32_t x = 0; x < 16; x++) {
				if (z < 6)
					put(cube, 0, x, y, z, v);
				if (y < 8)
					put(vol, 0, x, y, z, v);
			}
	CHECK(tmu_texture_build_mips(cube) == 0 && tmu_texture_build_mips(vol) == 0);
	CHECK_EQ(vol->level[1].depth, 4);
	float want[4];
	tmu_texel_fetch(cube, 0, 0, 0, want);
	int bad = 0, runs = 0;
	for (int f = 0; f < TMU_FILTER_COUNT; f++)
	for (int w = 0; w < TMU_WRAP_COUNT; w++)
	for (int m = 0; m < TMU_MIP_COUNT; m++)
	for (int seamless = 0; seamless < 2; seamless++) {
		struct tmu_sampler_config smp;
		smp_default(&smp, (enum tmu_filter)f);
		smp.wrap_s = smp.wrap_t = smp.wrap_r = (enum tmu_wrap)w;
		smp.mip = (enum tmu_mip)m;
		smp.cube_seamless = seamless;
		memcpy(smp.border, want, sizeof(want));
		for (int i = 0; i < 12; i++) {
			double a = 0.7 * i, d = exp2(i * 0.6 - 5);
			double dir[3] = { cos(a) * (1 + i % 3), sin(a), 0.8 - 0.2 * i };
			struct tmu_request rq[5] = {
				{ .s = dir[0], .t = dir[1], .r = dir[2], .dsdx = d, .dtdx = -0.5 * d,
				  .drdx = 0.2 * d, .dsdy = 0.1 * d, .dtdy = d, .drdy = -d },
				{ .s = dir[0], .t = dir[1], .r = dir[2], .dsdx = d, .drdy = 3 * d,
				  .kind = TMU_REQ_GRAD },
				{ .s = dir[0], .t = dir[1], .r = dir[2], .kind = TMU_REQ_LOD, .lod = i * 0.5 - 1 },
				{ .s = dir[0], .t = dir[1], .r = dir[2], .kind = TMU_REQ_GATHER, .comp = 2,
				  .level = i % 4 },
				{ .x = i % 5, .y = i % 4, .layer = i % 3, .level = i % 2, .kind = TMU_REQ_FETCH },
			};
			for (int k = 0; k < 5; k++) {
				float out[4];
				if (k < 4) {   /* the cube: every kind but fetch */
					int rc = sample1(&smp, cube, &rq[k], out, NULL);
					bad |= rc != TMU_SAMPLE_OK;
					for (int c = 0; c < 4; c++)
						bad |= fabsf(out[c] - (k == 3 ? want[2] : want[c])) > 1e-6f;
					runs++;
				}
				if (k == 3 || f > TMU_FILTER_TRILINEAR)
					continue;   /* no gather of a 3D texture; its three filters */
				int rc = sample1(&smp, vol, &rq[k], out, NULL);
				bad |= rc != TMU_SAMPLE_OK;
				for (int c = 0; c < 4; c++)
					bad |= fabsf(out[c] - want[c]) > 1e-6f;
				runs++;
			}
		}
	}
	CHECK(!bad);
	CHECK(runs > 3000);
	tmu_texture_destroy(cube);
	tmu_texture_destroy(vol);
}

/* RGBA16F volume holding f(x, y, z) = x + 2 y + 4 z at level 0 (halves:
 * exact), mips built. */
static struct tmu_texture *ramp_volume(uint32_t w, uint32_t h, uint32_t d)
{
	char err[200];
	struct tmu_texture *tex = tmu_texture_create_typed(TMU_FORMAT_RGBA16F, TMU_TEX_3D, w, h, d, 0,
							   err, sizeof(err));
	if (!tex)
		return NULL;
	uint16_t *q = tmu_level_halves(&tex->level[0]);
	for (uint32_t z = 0; z < d; z++)
		for (uint32_t y = 0; y < h; y++)
			for (uint32_t x = 0; x < w; x++, q += 4) {
				q[0] = tmu_float_to_half((float)(x + 2 * y + 4 * z));
				q[1] = q[2] = 0;
				q[3] = tmu_float_to_half(1.0f);
			}
	if (tmu_texture_build_mips(tex) < 0) {
		tmu_texture_destroy(tex);
		return NULL;
	}
	return tex;
}

TEST(mips_of_a_3d_ramp_reduce_all_three_axes)
{
	struct tmu_texture *tex = ramp_volume(8, 8, 8);
	if (!CHECK(tex != NULL))
		return;
	CHECK_EQ(tex->levels, 4);
	int bad = 0;
	/* level k texel (i, j, l) averages the 2^k cube below it: the ramp at
	 * its centre, (2^k i + (2^k - 1)/2) + 2 (...) + 4 (...) */
	for (unsigned k = 0; k < tex->levels; k++) {
		const struct tmu_level *l = &tex->level[k];
		bad |= l->width != 8u >> k || l->height != 8u >> k || l->depth != 8u >> k;
		double sc = (double)(1u << k), off = (sc - 1) / 2;
		for (uint32_t z = 0; z < l->depth; z++)
			for (uint32_t y = 0; y < l->height; y++)
				for (uint32_t x = 0; x < l->width; x++) {
					float v[4];
					tmu_texel_fetch_z(tex, k, x, y, z, v);
					bad |= v[0] != (float)((sc * x + off) + 2 * (sc * y + off) + 4 * (sc * z + off));
				}
	}
	CHECK(!bad);
	tmu_texture_destroy(tex);
	/* a non-cube volume: the depth halves to 1 and stays there */
	char err[200];
	tex = tmu_texture_create_typed(TMU_FORMAT_RGBA8_UNORM, TMU_TEX_3D, 8, 4, 16, 0, err, sizeof(err));
	if (CHECK(tex != NULL)) {
		CHECK_EQ(tex->levels, 5);
		CHECK(tex->level[1].width == 4 && tex->level[1].height == 2 && tex->level[1].depth == 8);
		CHECK(tex->level[4].width == 1 && tex->level[4].height == 1 && tex->level[4].depth == 1);
	}
	tmu_texture_destroy(tex);
}

TEST(trilinear_and_bilinear_3d_of_a_linear_ramp_are_exact)
{
	struct tmu_texture *tex = ramp_volume(8, 8, 8);
	if (!CHECK(tex != NULL))
		return;
	int bad = 0;
	for (int f = TMU_FILTER_BILINEAR; f <= TMU_FILTER_TRILINEAR; f++) {
		struct tmu_sampler_config smp;
		smp_default(&smp, (enum tmu_filter)f);
		smp.mip = TMU_MIP_NONE;
		for (int i = 0; i < 20; i++) {
			/* interior positions (a quad of every level stays inside) */
			double s = 0.3 + 0.021 * i, t = 0.62 - 0.013 * i, r = 0.35 + 0.017 * i;
			double want = (8 * s - 0.5) + 2 * (8 * t - 0.5) + 4 * (8 * r - 0.5);
			struct tmu_request q = { .s = s, .t = t, .r = r, .kind = TMU_REQ_LOD,
						 .lod = f == TMU_FILTER_TRILINEAR ? 0.05 + 0.09 * (i % 10) : 0 };
			float out[4];
			struct tmu_plan plan;
			bad |= sample1(&smp, tex, &q, out, &plan) != TMU_SAMPLE_OK;
			bad |= fabs(out[0] - want) > 2e-5 * want;
			/* 2 bilinear ops a level; two levels where lambda has a fraction */
			bad |= plan.n_bilinear != (f == TMU_FILTER_TRILINEAR ? 4u : 2u);
			free(plan.taps);
		}
	}
	CHECK(!bad);
	/* the 3D rho (GL eq. 8.7 with the w terms): dr/dx alone of 4 texels
	 * gives lambda 2, a level-2-only plan */
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	struct tmu_request q = { .s = 0.5, .t = 0.5, .r = 0.5, .drdx = 4.0 / 8, .dtdy = 1.0 / 8 };
	float out[4];
	struct tmu_plan plan;
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	CHECK_EQ(plan.n_ops, 2);
	for (uint32_t j = 0; j < plan.n_taps; j++)
		CHECK_EQ(plan.taps[j].level, 2);
	free(plan.taps);
	/* nearest reads the texel containing (s, t, r); wrap_r repeats on z */
	smp_default(&smp, TMU_FILTER_NEAREST);
	q = (struct tmu_request){ .s = 3.5 / 8, .t = 1.5 / 8, .r = 1 + 6.5 / 8, .kind = TMU_REQ_LOD };
	CHECK_EQ(sample1(&smp, tex, &q, out, NULL), TMU_SAMPLE_OK);
	CHECK(out[0] == 3 + 2 * 1 + 4 * 6);
	smp.wrap_r = TMU_WRAP_CLAMP;
	CHECK_EQ(sample1(&smp, tex, &q, out, NULL), TMU_SAMPLE_OK);
	CHECK(out[0] == 3 + 2 * 1 + 4 * 7);
	tmu_texture_destroy(tex);
}

TEST(fetch_of_a_3d_texture_returns_the_stored_texel)
{
	struct tmu_texture *tex = ramp_volume(8, 4, 6);
	if (!CHECK(tex != NULL))
		return;
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	int bad = 0;
	for (unsigned k = 0; k < tex->levels; k++) {
		const struct tmu_level *l = &tex->level[k];
		for (uint32_t z = 0; z <= l->depth; z++)
			for (uint32_t y = 0; y < l->height; y++)
				for (uint32_t x = 0; x < l->width; x++) {
					struct tmu_request q = { .kind = TMU_REQ_FETCH, .x = (int32_t)x,
								 .y = (int32_t)y, .layer = (int32_t)z,
								 .level = (int32_t)k };
					float out[4], want[4] = { 0, 0, 0, 0 };
					int rc = sample1(&smp, tex, &q, out, NULL);
					if (z == l->depth) {   /* one slice past the level */
						bad |= rc != TMU_SAMPLE_OUT_OF_RANGE;
					} else {
						tmu_texel_fetch_z(tex, k, x, y, z, want);
						bad |= rc != TMU_SAMPLE_OK;
					}
					bad |= memcmp(out, want, sizeof(out)) != 0;
				}
	}
	CHECK(!bad);
	tmu_texture_destroy(tex);
}

TEST(border_colour_mixes_by_the_bilinear_weights)
{
	char err[200];
	struct tmu_texture *tex = tmu_texture_create(TMU_FORMAT_RGBA8_UNORM, 4, 4, 1, err, sizeof(err));
	if (!CHECK(tex != NULL))
		return;
	for (uint32_t i = 0; i < 16; i++)
		memcpy(tex->level[0].data + 4 * i, (uint8_t[4]){ 51, 102, 153, 255 }, 4);
	const float c[4] = { 0.2f, 0.4f, 0.6f, 1.0f }, b[4] = { 1.0f, 0.5f, 0.25f, 0.0f };
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_BILINEAR);
	smp.wrap_s = smp.wrap_t = TMU_WRAP_BORDER;
	memcpy(smp.border, b, sizeof(b));
	/* s = 0.05: u = -0.3, i0 = -1 (outside) with weight 1 - a = 0.3; t in
	 * the middle: only s leaves the texture */
	struct tmu_request q = { .s = 0.05, .t = 0.5, .kind = TMU_REQ_LOD };
	float out[4];
	struct tmu_plan plan;
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	for (int k = 0; k < 4; k++)
		CHECK_NEAR(out[k], 0.7 * c[k] + 0.3 * b[k], 1e-6);
	double sum = plan.border_weight;
	for (uint32_t j = 0; j < plan.n_taps; j++)
		sum += plan.taps[j].weight;
	CHECK_NEAR(sum, 1.0, 1e-6);
	CHECK_NEAR(plan.border_weight, 0.3, 1e-6);
	CHECK(plan.taps[0].x == 0 && plan.taps[0].weight == 0.0f);   /* clamped address, weight 0 */
	free(plan.taps);
	/* both axes: inside 0.7 * 0.7 */
	q.t = 0.05;
	CHECK_EQ(sample1(&smp, tex, &q, out, NULL), TMU_SAMPLE_OK);
	for (int k = 0; k < 4; k++)
		CHECK_NEAR(out[k], 0.49 * c[k] + 0.51 * b[k], 1e-6);
	/* border in s only: t repeats */
	smp.wrap_t = TMU_WRAP_REPEAT;
	CHECK_EQ(sample1(&smp, tex, &q, out, NULL), TMU_SAMPLE_OK);
	for (int k = 0; k < 4; k++)
		CHECK_NEAR(out[k], 0.7 * c[k] + 0.3 * b[k], 1e-6);
	/* a gather: the border colour's component for the outside taps
	 * (i0 = -1: GL's i0j1 and i0j0) */
	q.kind = TMU_REQ_GATHER;
	q.comp = 0;
	CHECK_EQ(sample1(&smp, tex, &q, out, NULL), TMU_SAMPLE_OK);
	CHECK(out[0] == b[0] && out[3] == b[0] && out[1] == c[0] && out[2] == c[0]);
	/* EWA normalises its border weight with its taps */
	smp.filter = TMU_FILTER_EWA;
	q = (struct tmu_request){ .s = 0.0, .t = 0.5, .dsdx = 0.5, .dtdy = 0.5 };
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	sum = plan.border_weight;
	for (uint32_t j = 0; j < plan.n_taps; j++)
		sum += plan.taps[j].weight;
	CHECK_NEAR(sum, 1.0, 1e-5);
	CHECK(plan.border_weight > 0.1);
	free(plan.taps);
	tmu_texture_destroy(tex);
}

TEST(min_and_max_lod_clamp_lambda)
{
	char err[200];
	struct tmu_texture *tex = tmu_texture_create(TMU_FORMAT_RGBA8_UNORM, 64, 64, 0, err, sizeof(err));
	if (!CHECK(tex != NULL))
		return;
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	smp.max_lod = 1.5;
	/* lambda 3 clamped to 1.5: levels 1 and 2, half each */
	struct tmu_request q = { .s = 0.5, .t = 0.5, .dsdx = 8.0 / 64, .dtdy = 8.0 / 64 };
	float out[4];
	struct tmu_plan plan;
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	CHECK(plan.n_taps == 8 && plan.taps[0].level == 1 && plan.taps[4].level == 2);
	CHECK_NEAR(plan.taps[0].weight + plan.taps[1].weight + plan.taps[2].weight + plan.taps[3].weight,
		   0.5, 1e-6);
	free(plan.taps);
	/* magnification raised to min_lod = 2: level 2 only */
	smp.min_lod = 2;
	smp.max_lod = 1000;
	q.dsdx = q.dtdy = 0.1 / 64;
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	CHECK(plan.n_taps == 4 && plan.taps[0].level == 2);
	free(plan.taps);
	/* explicit LOD 0 + bias 0.25, clamped to min_lod 2.25: levels 2 and 3 */
	smp.min_lod = 2.25;
	smp.lod_bias = 0.25;
	q = (struct tmu_request){ .s = 0.5, .t = 0.5, .kind = TMU_REQ_LOD, .lod = 0 };
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	CHECK(plan.n_taps == 8 && plan.taps[0].level == 2 && plan.taps[4].level == 3);
	CHECK_NEAR(plan.taps[4].weight + plan.taps[5].weight + plan.taps[6].weight + plan.taps[7].weight,
		   0.25, 1e-6);
	free(plan.taps);
	/* the anisotropic probe clamps too: aniso16 at max_lod 0 stays at level 0 */
	smp_default(&smp, TMU_FILTER_ANISO);
	smp.max_lod = 0;
	q = (struct tmu_request){ .s = 0.5, .t = 0.5, .dsdx = 64.0 / 64, .dtdy = 4.0 / 64 };
	CHECK_EQ(sample1(&smp, tex, &q, out, &plan), TMU_SAMPLE_OK);
	int bad = 0;
	for (uint32_t j = 0; j < plan.n_taps; j++)
		bad |= plan.taps[j].level != 0;
	CHECK(!bad && plan.n_taps > 4);
	free(plan.taps);
	/* the checks */
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	smp.min_lod = 3;
	smp.max_lod = 2;
	CHECK(tmu_sampler_config_check(&smp, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "sampler.max_lod: out of range (got 2, expected min_lod 3..1000)");
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	smp.border[2] = NAN;
	CHECK(tmu_sampler_config_check(&smp, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "sampler.border[2]: not finite");
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	smp.wrap_r = TMU_WRAP_COUNT;
	CHECK(tmu_sampler_config_check(&smp, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "sampler.wrap_r: unknown wrap mode");
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	CHECK(smp.min_lod == -1000 && smp.max_lod == 1000 && smp.cube_seamless &&
	      smp.border[0] == 0 && smp.border[3] == 0 && smp.wrap_r == TMU_WRAP_REPEAT);
	CHECK_EQ(strcmp(tmu_wrap_names[TMU_WRAP_BORDER], "border"), 0);
	tmu_texture_destroy(tex);
}

TEST(requests_a_type_cannot_serve_are_invalid)
{
	char err[300];
	struct tmu_texture *arr = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_2D_ARRAY, 8, 8,
							   3, 0, err, sizeof(err));
	struct tmu_texture *cube = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_CUBE, 8, 8, 6,
							    0, err, sizeof(err));
	struct tmu_texture *vol = tmu_texture_create_typed(TMU_FORMAT_RGBA8_SRGB, TMU_TEX_3D, 8, 8, 8, 0,
							   err, sizeof(err));
	if (!CHECK(arr && cube && vol))
		goto out;
	struct tmu_request q = { .s = 0.5, .t = 0.5, .layer = 3 };
	CHECK(tmu_request_check_tex(&q, arr, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "request layer: out of range (got 3, expected 0..2 for an array of 3 layers)");
	q.layer = -1;
	CHECK(tmu_request_check_tex(&q, arr, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "got -1");
	struct tmu_sampler_config smp;
	smp_default(&smp, TMU_FILTER_TRILINEAR);
	struct tmu_unit *u = tmu_unit_create(&smp, arr, err, sizeof(err));
	if (CHECK(u != NULL)) {
		float out[4] = { 1, 1, 1, 1 };
		CHECK_EQ(tmu_unit_sample(u, &q, out), TMU_SAMPLE_INVALID);
		CHECK(out[0] == 0);
		CHECK_EQ(tmu_unit_stats(u)->requests, 0);
		q.layer = 2;
		CHECK_EQ(tmu_unit_sample(u, &q, out), TMU_SAMPLE_OK);
		CHECK_EQ(tmu_unit_stats(u)->requests, 1);
	}
	tmu_unit_destroy(u);
	q = (struct tmu_request){ .kind = TMU_REQ_FETCH };
	CHECK(tmu_request_check_tex(&q, cube, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "request kind: fetch on a cube map");
	float out[4];
	CHECK_EQ(sample1(&smp, cube, &q, out, NULL), TMU_SAMPLE_INVALID);
	q = (struct tmu_request){ .s = 0.5, .t = 0.5, .r = 0.5, .kind = TMU_REQ_GATHER };
	CHECK(tmu_request_check_tex(&q, vol, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "request kind: gather on a 3D texture");
	CHECK_EQ(sample1(&smp, vol, &q, out, NULL), TMU_SAMPLE_INVALID);
	q.kind = TMU_REQ_KIND_COUNT;   /* the type-free checks come first */
	CHECK(tmu_request_check_tex(&q, vol, err, sizeof(err)) < 0);
	CHECK_CONTAINS(err, "request kind: bad value");
	/* the filters that need a 2D footprint refuse a 3D texture by name */
	for (int f = TMU_FILTER_ANISO; f < TMU_FILTER_COUNT; f++) {
		smp_default(&smp, (enum tmu_filter)f);
		CHECK(tmu_unit_create(&smp, vol, err, sizeof(err)) == NULL);
		CHECK_CONTAINS(err, tmu_filter_names[f]);
		CHECK_CONTAINS(err, "does not sample 3D textures");
		CHECK_CONTAINS(err, "nearest, bilinear, trilinear");
	}
out:
	tmu_texture_destroy(arr);
	tmu_texture_destroy(cube);
	tmu_texture_destroy(vol);
}

/* A DDS file: legacy header (RGBA8 masks, or a FourCC) and optionally DX10. */
struct dds_spec {
	uint32_t w, h, depth, mips, flags, caps2;
	const char *cc;             /* NULL: RGBA8 masks */
	uint32_t dxgi, dim, misc, array;   /* dxgi 0: no DX10 header */
};

static size_t write_dds(uint8_t *b, const struct dds_spec *d, const uint8_t *data, size_t n)
{
	memset(b, 0, 148);
	memcpy(b, "DDS ", 4);
	uint32_t v[31] = { 0 };
	v[0] = 124;
	v[1] = 0x1007 | (d->mips > 1 ? 0x20000 : 0) | d->flags;
	v[2] = d->h;
	v[3] = d->w;
	v[5] = d->depth;
	v[6] = d->mips;
	v[18] = 32;
	if (d->cc || d->dxgi) {
		v[19] = 0x4;
		memcpy(&v[20], d->dxgi ? "DX10" : d->cc, 4);
	} else {
		v[19] = 0x41;   /* RGB, alpha */
		v[21] = 32;
		v[22] = 0xff;
		v[23] = 0xff00;
		v[24] = 0xff0000;
		v[25] = 0xff000000u;
	}
	v[27] = d->caps2;
	for (int i = 0; i < 31; i++)
		for (int k = 0; k < 4; k++)
			b[4 + 4 * i + k] = (uint8_t)(v[i] >> (8 * k));
	if (d->cc || d->dxgi)
		memcpy(b + 4 + 80, d->dxgi ? "DX10" : d->cc, 4);
	size_t off = 128;
	if (d->dxgi) {
		uint32_t x[5] = { d->dxgi, d->dim, d->misc, d->array, 0 };
		for (int i = 0; i < 5; i++)
			for (int k = 0; k < 4; k++)
				b[128 + 4 * i + k] = (uint8_t)(x[i] >> (8 * k));
		off = 148;
	}
	memcpy(b + off, data, n);
	return off + n;
}

/* Texel bytes numbered in file order: byte i of the data is (i * 7 + 3) mod 251. */
static void number(uint8_t *data, size_t n)
{
	for (size_t i = 0; i < n; i++)
		data[i] = (uint8_t)((i * 7 + 3) % 251);
}

/* Whether texel (x, y, z) of level k holds the four bytes at data + off. */
static bool texel_is(const struct tmu_texture *t, unsigned k, uint32_t x, uint32_t y, uint32_t z,
		     const uint8_t *p)
{
	const struct tmu_level *l = &t->level[k];
	return memcmp(l->data + 4 * (((size_t)z * l->height + y) * l->width + x), p, 4) == 0;
}

TEST(dds_arrays_cubes_and_volumes_round_trip)
{
	static uint8_t file[8192], data[8000];
	char msg[400];
	number(data, sizeof(data));
	/* a DX10 array: 3 layers of 4x2 with 2 levels (4x2, 2x1), each layer's
	 * chain together: layer z from byte z * (8 + 2) * 4 */
	struct dds_spec a = { 4, 2, 0, 2, 0, 0, NULL, 28, 3, 0, 3 };
	size_t n = write_dds(file, &a, data, 3 * (8 + 2) * 4);
	struct tmu_texture *t = tmu_dds_parse(file, n, msg, sizeof(msg));
	if (CHECK(t != NULL)) {
		CHECK(t->type == TMU_TEX_2D_ARRAY && t->depth == 3 && t->levels == 2);
		int bad = 0;
		for (uint32_t z = 0; z < 3; z++) {
			const uint8_t *p = data + z * (8 + 2) * 4;
			for (uint32_t i = 0; i < 8; i++)
				bad |= !texel_is(t, 0, i % 4, i / 4, z, p + 4 * i);
			for (uint32_t i = 0; i < 2; i++)
				bad |= !texel_is(t, 1, i, 0, z, p + 32 + 4 * i);
		}
		CHECK(!bad);
	}
	tmu_texture_destroy(t);
	/* a legacy cube map (all faces), 2x2 with 2 levels; and the same as DX10 */
	for (int v = 0; v < 2; v++) {
		struct dds_spec c = { 2, 2, 0, 2, 0, 0x200 | 0xfc00, NULL, 0, 0, 0, 0 };
		if (v)
			c = (struct dds_spec){ 2, 2, 0, 2, 0, 0, NULL, 28, 3, 0x4, 1 };
		n = write_dds(file, &c, data, 6 * (4 + 1) * 4);
		t = tmu_dds_parse(file, n, msg, sizeof(msg));
		if (CHECK(t != NULL)) {
			CHECK(t->type == TMU_TEX_CUBE && t->depth == 6 && t->levels == 2);
			int bad = 0;
			for (uint32_t z = 0; z < 6; z++) {
				const uint8_t *p = data + z * 5 * 4;
				for (uint32_t i = 0; i < 4; i++)
					bad |= !texel_is(t, 0, i % 2, i / 2, z, p + 4 * i);
				bad |= !texel_is(t, 1, 0, 0, z, p + 16);
			}
			CHECK(!bad);
		}
		tmu_texture_destroy(t);
	}
	/* a volume 4x2x4 with 3 levels (4x2x4, 2x1x2, 1x1x1), each level's
	 * slices together: legacy (DDSD_DEPTH, VOLUME) and DX10 dimension 4 */
	for (int v = 0; v < 2; v++) {
		struct dds_spec c = { 4, 2, 4, 3, 0x800000, 0x200000, NULL, 0, 0, 0, 0 };
		if (v)
			c = (struct dds_spec){ 4, 2, 4, 3, 0x800000, 0, NULL, 28, 4, 0, 1 };
		n = write_dds(file, &c, data, (32 + 4 + 1) * 4);
		t = tmu_dds_parse(file, n, msg, sizeof(msg));
		if (CHECK(t != NULL)) {
			CHECK(t->type == TMU_TEX_3D && t->depth == 4 && t->levels == 3);
			CHECK(t->level[1].depth == 2 && t->level[2].depth == 1);
			int bad = 0;
			for (uint32_t i = 0; i < 32; i++)
				bad |= !texel_is(t, 0, i % 4, (i / 4) % 2, i / 8, data + 4 * i);
			for (uint32_t i = 0; i < 4; i++)
				bad |= !texel_is(t, 1, i % 2, 0, i / 2, data + 128 + 4 * i);
			bad |= !texel_is(t, 2, 0, 0, 0, data + 144);
			CHECK(!bad);
		}
		tmu_texture_destroy(t);
	}
	/* BC1 blocks per slice: a 4x4x2 volume of two blocks, slice 1 all
	 * colour 1 of its block */
	{
		uint8_t blocks[16] = { 0, 0, 0, 0, 0, 0, 0, 0,    /* black */
				       0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0 };   /* white */
		struct dds_spec c = { 4, 4, 2, 1, 0x800000, 0x200000, "DXT1", 0, 0, 0, 0 };
		n = write_dds(file, &c, blocks, 16);
		t = tmu_dds_parse(file, n, msg, sizeof(msg));
		if (CHECK(t != NULL)) {
			CHECK(t->type == TMU_TEX_3D && t->compression == TMU_COMPRESSION_BC1);
			CHECK(t->level[0].data[0] == 0 && t->level[0].data[4 * 16] == 255 &&
			      t->level[0].data[4 * 31] == 255);
		}
		tmu_texture_destroy(t);
	}
	/* sizes that disagree with the header name the data's byte offset */
	n = write_dds(file, &a, data, 3 * 10 * 4 - 1);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 119 bytes from byte offset 148");
	CHECK_CONTAINS(msg, "array3 slices of 2 levels, 120 bytes");
	struct dds_spec vol = { 4, 2, 4, 3, 0x800000, 0x200000, NULL, 0, 0, 0, 0 };
	n = write_dds(file, &vol, data, 37 * 4 + 4);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "DDS data is 152 bytes from byte offset 128");
	/* refused clearly: cube arrays, cubes missing faces, 1D */
	struct dds_spec bad = { 2, 2, 0, 1, 0, 0, NULL, 28, 3, 0x4, 2 };
	n = write_dds(file, &bad, data, 2 * 6 * 16);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "cube-map arrays are not supported (got arraySize 2 cubes, expected 1)");
	bad = (struct dds_spec){ 2, 2, 0, 1, 0, 0x200 | 0x3c00, NULL, 0, 0, 0, 0 };
	n = write_dds(file, &bad, data, 6 * 16);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "cube maps need all six faces");
	bad = (struct dds_spec){ 4, 1, 0, 1, 0, 0, NULL, 28, 2, 0, 1 };
	n = write_dds(file, &bad, data, 16);
	CHECK(!tmu_dds_parse(file, n, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "resource dimension 2");
}

/*
 * tmu_cube.c — cube-map face selection, projection and edge adjacency
 * (docs/math.md 11; OpenGL 4.6 8.13, table 8.19, and 8.13.1).
 */
#include "tmu_cube.h"

#include <math.h>

/* Table 8.19 per face: the major axis and its sign, and sc, tc as a signed
 * component of the direction. */
static const struct {
	uint8_t major;
	int8_t major_sign;
	uint8_t sc_axis;
	int8_t sc_sign;
	uint8_t tc_axis;
	int8_t tc_sign;
} faces[TMU_CUBE_FACES] = {
	{ 0, +1, 2, -1, 1, -1 },   /* +X: sc = -rz, tc = -ry, ma = rx */
	{ 0, -1, 2, +1, 1, -1 },   /* -X: sc = +rz, tc = -ry, ma = rx */
	{ 1, +1, 0, +1, 2, +1 },   /* +Y: sc = +rx, tc = +rz, ma = ry */
	{ 1, -1, 0, +1, 2, -1 },   /* -Y: sc = +rx, tc = -rz, ma = ry */
	{ 2, +1, 0, +1, 1, -1 },   /* +Z: sc = +rx, tc = -ry, ma = rz */
	{ 2, -1, 0, -1, 1, -1 },   /* -Z: sc = -rx, tc = -ry, ma = rz */
};

/* Derived from the table by unfolding the cube, and checked texel by
 * texel in 3D by the test cube_edge_adjacency_is_3d_neighbourhood. */
const struct tmu_cube_adj tmu_cube_adjacency[TMU_CUBE_FACES][4] = {
	{ { 4, 1, 0 }, { 5, 0, 0 }, { 2, 1, 1 }, { 3, 1, 0 } },
	{ { 5, 1, 0 }, { 4, 0, 0 }, { 2, 0, 0 }, { 3, 0, 1 } },
	{ { 1, 2, 0 }, { 0, 2, 1 }, { 5, 2, 1 }, { 4, 2, 0 } },
	{ { 1, 3, 1 }, { 0, 3, 0 }, { 4, 3, 0 }, { 5, 3, 1 } },
	{ { 1, 1, 0 }, { 0, 0, 0 }, { 2, 3, 0 }, { 3, 2, 0 } },
	{ { 0, 1, 0 }, { 1, 0, 0 }, { 2, 2, 1 }, { 3, 3, 1 } },
};

unsigned tmu_cube_face(const double dir[3])
{
	double ax = fabs(dir[0]), ay = fabs(dir[1]), az = fabs(dir[2]);
	if (ax >= ay && ax >= az)
		return dir[0] < 0;             /* +X 0, -X 1 (-0.0 counts as +) */
	if (ay >= az)
		return 2 + (dir[1] < 0);
	return 4 + (dir[2] < 0);
}

void tmu_cube_project(const double dir[3], const double ddx[3], const double ddy[3],
		      struct tmu_cube_coord *c)
{
	static const double zero[3] = { 0, 0, 0 };
	ddx = ddx ? ddx : zero;
	ddy = ddy ? ddy : zero;
	unsigned f = tmu_cube_face(dir);
	double ma = dir[faces[f].major];
	c->face = f;
	c->bad = false;
	if (!(fabs(ma) > 0) || !isfinite(dir[0]) || !isfinite(dir[1]) || !isfinite(dir[2])) {
		c->face = 0;
		c->s = c->t = 0.5;
		c->dsdx = c->dtdx = c->dsdy = c->dtdy = 0;
		c->bad = true;
		return;
	}
	double am = fabs(ma), sg = ma < 0 ? -1.0 : 1.0;
	double sc = faces[f].sc_sign * dir[faces[f].sc_axis];
	double tc = faces[f].tc_sign * dir[faces[f].tc_axis];
	c->s = (sc / am + 1) * 0.5;
	c->t = (tc / am + 1) * 0.5;
	/* the quotient rule: d(sc/|ma|) = (dsc |ma| - sc d|ma|) / ma^2 */
	const double *d[2] = { ddx, ddy };
	double out[2][2];
	for (int k = 0; k < 2; k++) {
		double dsc = faces[f].sc_sign * d[k][faces[f].sc_axis];
		double dtc = faces[f].tc_sign * d[k][faces[f].tc_axis];
		double dam = sg * d[k][faces[f].major];
		out[k][0] = 0.5 * (dsc * am - sc * dam) / (am * am);
		out[k][1] = 0.5 * (dtc * am - tc * dam) / (am * am);
	}
	c->dsdx = out[0][0];
	c->dtdx = out[0][1];
	c->dsdy = out[1][0];
	c->dtdy = out[1][1];
}

void tmu_cube_dir(unsigned face, double s, double t, double dir[3])
{
	face %= TMU_CUBE_FACES;
	dir[faces[face].major] = faces[face].major_sign;
	dir[faces[face].sc_axis] = faces[face].sc_sign * (2 * s - 1);
	dir[faces[face].tc_axis] = faces[face].tc_sign * (2 * t - 1);
}

bool tmu_cube_texel(unsigned face, uint32_t n, int64_t i, int64_t j, uint16_t *face_out,
		    uint32_t *x, uint32_t *y)
{
	int64_t last = (int64_t)n - 1;
	bool out_i = i < 0 || i > last, out_j = j < 0 || j > last;
	if (out_i && out_j) {   /* a corner region: the current face's corner texel */
		*face_out = (uint16_t)face;
		*x = i < 0 ? 0 : (uint32_t)last;
		*y = j < 0 ? 0 : (uint32_t)last;
		return true;
	}
	if (!out_i && !out_j) {
		*face_out = (uint16_t)face;
		*x = (uint32_t)i;
		*y = (uint32_t)j;
		return false;
	}
	unsigned e;
	int64_t depth, along;
	if (out_i) {
		e = i < 0 ? TMU_CUBE_EDGE_U0 : TMU_CUBE_EDGE_U1;
		depth = i < 0 ? -1 - i : i - n;
		along = j;
	} else {
		e = j < 0 ? TMU_CUBE_EDGE_V0 : TMU_CUBE_EDGE_V1;
		depth = j < 0 ? -1 - j : j - n;
		along = i;
	}
	if (depth > last)
		depth = last;
	const struct tmu_cube_adj *a = &tmu_cube_adjacency[face][e];
	uint32_t c = (uint32_t)(a->flip ? last - along : along);
	uint32_t d = (uint32_t)depth;
	*face_out = a->face;
	switch (a->edge) {
	case TMU_CUBE_EDGE_U0: *x = d; *y = c; break;
	case TMU_CUBE_EDGE_U1: *x = n - 1 - d; *y = c; break;
	case TMU_CUBE_EDGE_V0: *x = c; *y = d; break;
	default: *x = c; *y = n - 1 - d; break;
	}
	return false;
}

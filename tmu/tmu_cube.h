/*
 * tmu_cube.h — cube-map math as pure functions (docs/math.md 11): face
 * selection and face coordinates (OpenGL 4.6, section 8.13, table 8.19),
 * derivatives projected onto the face (the quotient rule), and the exact
 * integer adjacency of the faces' edges for seamless filtering (8.13.1).
 *
 * Faces are the cube map's layers 0..5 = +X, -X, +Y, -Y, +Z, -Z. A face of
 * n x n texels has texel (i, j) at face coordinates ((i + 0.5)/n, (j + 0.5)/n).
 * Ties between equally large direction components pick X before Y before Z
 * (GL leaves the choice to the implementation).
 * Leaves out: cube-map arrays.
 */
#ifndef TMU_CUBE_H
#define TMU_CUBE_H

#include <stdbool.h>
#include <stdint.h>

enum { TMU_CUBE_FACES = 6 };

/* Edges of a face, in texel terms: beyond column 0, beyond column n - 1,
 * beyond row 0, beyond row n - 1. */
enum tmu_cube_edge { TMU_CUBE_EDGE_U0, TMU_CUBE_EDGE_U1, TMU_CUBE_EDGE_V0, TMU_CUBE_EDGE_V1 };

/* The neighbour across one edge: its face, the edge of that face the two
 * share, and whether the coordinate along the edge runs the other way. */
struct tmu_cube_adj {
	uint8_t face, edge, flip;
};

extern const struct tmu_cube_adj tmu_cube_adjacency[TMU_CUBE_FACES][4];

/* A direction's face and face coordinates, with the derivatives. */
struct tmu_cube_coord {
	unsigned face;                  /* 0..5 */
	double s, t;                    /* in [0, 1] */
	double dsdx, dtdx, dsdy, dtdy;  /* per screen pixel */
	bool bad;                       /* the direction was zero or not finite:
					   face 0, s = t = 0.5, derivatives 0 */
};

/* The face of a direction (major axis, ties X before Y before Z). */
unsigned tmu_cube_face(const double dir[3]);

/*
 * Face and face coordinates of direction dir (not normalised), table 8.19:
 * s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2; with the derivatives of dir
 * along screen x and y (ddx, ddy; NULL: zero) projected onto the face:
 * d(sc/|ma|) = (dsc |ma| - sc d|ma|) / ma^2, halved.
 */
void tmu_cube_project(const double dir[3], const double ddx[3], const double ddy[3],
		      struct tmu_cube_coord *c);

/* The direction through face coordinates (s, t) of a face, on the cube
 * |dir|_inf = 1 (the inverse of tmu_cube_project). */
void tmu_cube_dir(unsigned face, double s, double t, double dir[3]);

/*
 * Seamless texel addressing: texel (i, j) of face `face` of an n x n level,
 * possibly outside the face. Inside: itself. Outside in one of i, j: the
 * texel of the adjacent face at the same distance from the shared edge
 * (clamped to that face: at most n - 1 texels in) and the same place along
 * it. Outside in both (a corner region): the current face's nearest corner
 * texel, and the result is true (the caller decides what a corner tap
 * means: docs/math.md 11). Writes the face and texel.
 */
bool tmu_cube_texel(unsigned face, uint32_t n, int64_t i, int64_t j, uint16_t *face_out,
		    uint32_t *x, uint32_t *y);

#endif

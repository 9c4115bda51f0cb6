/*
 * tmu_footprint.h — the pixel footprint in texel space (docs/math.md section 1).
 *
 * Models: the level-0 texel-space Jacobian of a pixel, Heckbert's conic
 * (A, B, C, F) of the image of the unit circle, its radii (the singular values
 * of J) and major-axis angle, and the EXT_texture_filter_anisotropic
 * quantities Px, Py. Pure functions, no state.
 * Degenerate input: zero and rank-1 Jacobians give finite results (radii 0,
 * theta 0 when isotropic). Non-finite derivatives are not filtered: the
 * footprint is flagged `bad` and filled with a finite, maximally-minified
 * stand-in (docs/decisions.md); front ends reject such records first.
 * Components are clamped to +-TMU_FOOTPRINT_MAX texels so that squares stay
 * finite in double.
 * References: Heckbert 1989 (section 3.5.8); Greene & Heckbert 1986;
 * EXT_texture_filter_anisotropic.
 */
#ifndef TMU_FOOTPRINT_H
#define TMU_FOOTPRINT_H

#include <stdbool.h>

#define TMU_FOOTPRINT_MAX 1e12   /* texels; larger derivative components are clamped */

struct tmu_footprint {
	double ux, vx, uy, vy;    /* Jacobian, level-0 texels per screen pixel */
	double A, B, C, F;        /* conic: A du^2 + B du dv + C dv^2 <= F */
	double r_major, r_minor;  /* radii, texels; r_major >= r_minor >= 0 */
	double theta;             /* major-axis angle, radians, in [0, pi] */
	double px, py;            /* EXT: lengths of the x and y derivative vectors */
	double pmax, pmin;        /* max and min of px, py */
	bool bad;                 /* input was NaN or infinite */
};

/* From normalised derivatives (per screen pixel) and the level-0 size. */
void tmu_footprint_from_derivs(double dsdx, double dtdx, double dsdy, double dtdy,
			       double width, double height, struct tmu_footprint *fp);
/* From the texel-space Jacobian directly. */
void tmu_footprint_from_jacobian(double ux, double vx, double uy, double vy,
				 struct tmu_footprint *fp);

/* Unit vector of the major axis (cos theta, sin theta). */
void tmu_footprint_major_dir(const struct tmu_footprint *fp, double *dx, double *dy);

#endif

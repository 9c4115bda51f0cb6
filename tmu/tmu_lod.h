/*
 * tmu_lod.h — level of detail as implementations compute it (docs/math.md 2a).
 *
 * Models: the specification's rho (the longer derivative vector, exact), its
 * lower bound (the largest single derivative component, OpenGL 4.6 8.14
 * eq. 8.8: max(m_u, m_v) <= f(x, y) <= m_u + m_v), Mesa 22.3 softpipe's
 * computation (that component maximum in float, then util_fast_log2: the
 * float's exponent plus a 257-entry table of log2(1 + i/256) indexed by the
 * mantissa rounded to 8 bits) and a hardware-style unit (squared lengths
 * without a square root, Mitchell's piecewise-linear log2 of the float,
 * halved, the LOD truncated to 8 fractional bits). The same choice measures
 * the anisotropic probe's Pmax/Pmin and EWA's level (docs/math.md 2a says
 * which formula each filter uses where). Pure functions, no state.
 * References: OpenGL 4.6 core, 8.14; Mesa 22.3 src/util/u_math.[ch]
 * (util_fast_log2, log2_table) and src/gallium/drivers/softpipe/
 * sp_tex_sample.c (compute_lambda_2d_explicit_gradients,
 * mip_filter_linear_aniso); J. N. Mitchell, "Computer multiplication and
 * division using binary logarithms", IRE Trans. Electronic Computers, 1962.
 */
#ifndef TMU_LOD_H
#define TMU_LOD_H

/* Which LOD computation the sampler models (sampler.lod_formula). */
enum tmu_lod_formula {
	TMU_LOD_EXACT,          /* log2 of the longer derivative vector (the spec's rho) */
	TMU_LOD_MAXCOMP,        /* log2 of the largest |component| (the spec's lower bound) */
	TMU_LOD_MESA,           /* softpipe: float component max, util_fast_log2 */
	TMU_LOD_HW,             /* squared lengths, Mitchell log2, halved, 8 fraction bits */
	TMU_LOD_FORMULA_COUNT
};

extern const char *const tmu_lod_formula_names[TMU_LOD_FORMULA_COUNT];

/* Mesa's util_fast_log2 of a float, bit for bit: (exponent - 127) +
 * table[(mantissa + 2^14) >> 15], table[i] = (float)log2(1 + i/256),
 * the sum in float. 0 gives -127, as Mesa's does. */
float tmu_log2_mesa(float x);

/* Mitchell's log2: x = 2^e (1 + m), 0 <= m < 1, gives e + m (exact at powers
 * of two, at most 0.0861 low in between). x <= 0 gives -1024. */
double tmu_log2_mitchell(double x);

/* The hardware-style LOD's quantisation: lambda truncated (towards -inf) to
 * a multiple of 1/256. */
double tmu_lod_quantise_hw(double lambda);

/* log2(rho) of a footprint's level-0 Jacobian (ux, vx) = d/dx, (uy, vy) =
 * d/dy, without bias or clamp, as the formula computes it; a zero rho gives
 * -1024 (-127 under mesa). */
double tmu_lod_rho_log2(enum tmu_lod_formula f, double ux, double vx, double uy, double vy);
/* The same for a 3D texture: (ux, vx, wx) = d/dx, (uy, vy, wy) = d/dy (GL
 * eq. 8.7 with the w terms; softpipe's compute_lambda_3d under mesa). With
 * wx = wy = 0 it equals tmu_lod_rho_log2 bit for bit. */
double tmu_lod_rho_log2_3d(enum tmu_lod_formula f, double ux, double vx, double wx,
			   double uy, double vy, double wy);

/* Mesa softpipe's EWA level (mip_filter_linear_aniso), bit for bit on float
 * input: Px2, Py2 the float squared lengths, Pmin2 raised to Pmax2 /
 * max_aniso^2 where the ratio exceeds max_aniso^2, lambda = 0.5f *
 * util_fast_log2(Pmin2); without bias or clamp. */
double tmu_lod_ewa_mesa(double ux, double vx, double uy, double vy, double max_aniso);

/* The probe quantities under a formula: the lengths (px, py) of the two
 * derivative vectors as the formula measures them (exact and hw: the
 * Euclidean length; maxcomp: the larger |component| of each vector; mesa:
 * the Euclidean length from float squares, as softpipe's anisotropic path);
 * and log2 of a length (Pmax/N, Pmin) as the formula takes it: exact and
 * maxcomp log2, mesa 0.5f * util_fast_log2(len^2), hw the quantised half
 * Mitchell log2 of len^2. */
void tmu_lod_lengths(enum tmu_lod_formula f, double ux, double vx, double uy, double vy,
		     double *px, double *py);
double tmu_lod_log2_len(enum tmu_lod_formula f, double len);

#endif

/*
 * tmu_filter_ideal_bl.c — the band-limited ideal reference (docs/math.md
 * 4, "Band-limited reference"; quality.reference_filter = bandlimited).
 *
 * The ideal EWA reference (ewa_ideal) convolves the footprint's Gaussian
 * with Heckbert's unit-radius reconstruction (A += 1, C += 1): near and
 * below one texel per pixel that reconstruction is wider than the bilinear
 * one every hardware filter uses, so there every filter "errs" by its
 * reconstruction, not by its filtering, and whole-image figures rank
 * filters by it. This reference reconstructs bilinearly instead, where that
 * matters: for a footprint of Pmax <= 8 level-0 texels it is the pixel's
 * Gaussian (exp(-2 r^2), sigma 0.5 pixel, truncated at r = 1) integrated
 * over an n x n grid of stratum centres mapped through the linearised
 * footprint to level-0 bilinear lookups, n = clamp(ceil(4 Pmax), 4, 32) (at
 * least two lookups per texel along each axis; tmu_supersample's
 * definition with a smaller floor); above 8 texels, where the unit
 * reconstruction is a small part of the footprint and the two references
 * agree (ideal_reference_agrees_with_supersampled: 54 dB), it is
 * ewa_ideal's plan. A reference, not a hardware filter: it has no keys.
 */
#include <math.h>

#include "tmu_filters.h"

#define BL_PMAX 8.0      /* level-0 texels: above, the ideal EWA */
#define BL_N_MIN 4u
#define BL_N_MAX 32u

static void ideal_bl_plan(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			  double s, double t, struct tmu_plan *plan)
{
	if (!(fp->pmax <= BL_PMAX) || fp->bad) {
		tmu_filter_row(TMU_FILTER_EWA_IDEAL)->plan(ctx, fp, s, t, plan);
		return;
	}
	const struct tmu_texture *tex = ctx->tex;
	double nn = ceil(4.0 * fp->pmax);
	unsigned n = nn < BL_N_MIN ? BL_N_MIN : nn > BL_N_MAX ? BL_N_MAX : (unsigned)nn;
	/* normalised derivatives from the level-0 Jacobian */
	double dsdx = fp->ux / tex->width, dtdx = fp->vx / tex->height;
	double dsdy = fp->uy / tex->width, dtdy = fp->vy / tex->height;
	double w[BL_N_MAX * BL_N_MAX], sum = 0;
	unsigned m = 0;
	for (unsigned j = 0; j < n; j++) {
		double dy = -1.0 + (2.0 * j + 1.0) / n;
		for (unsigned i = 0; i < n; i++) {
			double dx = -1.0 + (2.0 * i + 1.0) / n, r2 = dx * dx + dy * dy;
			w[m] = r2 > 1.0 ? 0.0 : exp(-2.0 * r2);
			sum += w[m++];
		}
	}
	plan->n_probes = 1;
	m = 0;
	for (unsigned j = 0; j < n; j++) {
		double dy = -1.0 + (2.0 * j + 1.0) / n;
		for (unsigned i = 0; i < n; i++, m++) {
			if (w[m] == 0.0)
				continue;
			double dx = -1.0 + (2.0 * i + 1.0) / n;
			tmu_plan_bilinear(plan, tex, ctx->smp, 0, s + dsdx * dx + dsdy * dy,
					  t + dtdx * dx + dtdy * dy, (float)(w[m] / sum), 0);
			plan->n_samples++;
		}
	}
}

const struct tmu_filter_row tmu_filter_row_ideal_bl = { .plan = ideal_bl_plan };

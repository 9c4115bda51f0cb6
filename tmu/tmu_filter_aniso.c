/*
 * tmu_filter_aniso.c — the EXT_texture_filter_anisotropic probe
 * (docs/math.md 3): N trilinear lookups along the longer derivative (or the
 * ellipse's major axis with the eigen LOD), N = min(ceil(Pmax/Pmin), max_aniso),
 * lambda = log2(Pmax/N), each weighted 1/N.
 */
#include <math.h>

#include "tmu_filters.h"

/* Tap count from a ratio, clamped before any integer conversion. */
static unsigned tap_count(double ratio, const struct tmu_sampler_config *smp)
{
	unsigned n;
	if (!(ratio < (double)smp->max_aniso))
		n = smp->max_aniso;
	else
		n = (unsigned)ceil(ratio);
	if (n < 1)
		n = 1;
	if (smp->aniso_pow2) {
		unsigned p = 1;
		while (p < n)
			p <<= 1;
		n = p < smp->max_aniso ? p : smp->max_aniso;
	}
	return n;
}

void tmu_plan_aniso_grad(const struct tmu_plan_ctx *ctx, double s, double t,
			 double gxu, double gxv, double gyu, double gyv,
			 double weight, struct tmu_plan *plan)
{
	const struct tmu_sampler_config *smp = ctx->smp;
	const struct tmu_texture *tex = ctx->tex;
	double du, dv, lambda;
	unsigned n;
	if (smp->aniso_lod == TMU_ANISO_LOD_EIGEN) {
		struct tmu_footprint fp;
		tmu_footprint_from_jacobian(gxu, gxv, gyu, gyv, &fp);
		n = fp.r_minor > 0 ? tap_count(fp.r_major / fp.r_minor, smp) : smp->max_aniso;
		double rl = fp.r_major / smp->max_aniso;
		double r = fp.r_minor > rl ? fp.r_minor : rl;
		lambda = r > 0 ? log2(r) + smp->lod_bias : -1024.0;
		du = fp.r_major * cos(fp.theta);
		dv = fp.r_major * sin(fp.theta);
	} else {
		/* The same expressions as tmu_footprint, so an isotropic probe is
		 * bit-identical to the trilinear filter. */
		double px = sqrt(gxu * gxu + gxv * gxv), py = sqrt(gyu * gyu + gyv * gyv);
		double pmax = px > py ? px : py, pmin = px > py ? py : px;
		du = px >= py ? gxu : gyu;
		dv = px >= py ? gxv : gyv;
		if (!(pmax > 0.0)) {
			n = 1;
			lambda = -1024.0;
		} else {
			n = pmin > 0 ? tap_count(pmax / pmin, smp) : smp->max_aniso;
			lambda = log2(pmax / n) + smp->lod_bias;
		}
	}
	uint16_t probe = (uint16_t)plan->n_probes++;
	double ds = du / tex->width, dt = dv / tex->height;
	tmu_plan_trilinear_line(plan, tex, smp, lambda, s, t, ds, dt, n, (float)(weight / n), probe);
}

void tmu_plan_aniso_filter(const struct tmu_plan_ctx *ctx, const struct tmu_footprint *fp,
			   double s, double t, struct tmu_plan *plan)
{
	tmu_plan_aniso_grad(ctx, s, t, fp->ux, fp->vx, fp->uy, fp->vy, 1.0, plan);
}

/*
 * lod.c — docs/filters.md, "Level of detail as implementations compute it":
 * over the default scene's requests (plane, 1024x768, checker:16 at 512,
 * rgba8_srgb), the LOD of each sampler.lod_formula against exact (trilinear's
 * lambda; the probe's lambda of aniso16), and the image difference of
 * trilinear and aniso16 under each formula against the same filter under
 * exact (PSNR over the 8-bit sRGB R, G, B of the covered pixels). Also the
 * angle error of the unhalved major-axis angle (the authors' shader) over
 * the same footprints. Built and run by docs/experiments/lod.sh.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tmu_filters.h"
#include "tmu_format.h"
#include "tmu_lod.h"
#include "tmu_procedural.h"
#include "tmu_unit.h"
#include "trace_scene.h"

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double quantile(double *v, size_t n, double q)
{
	return n ? v[(size_t)(q * (n - 1))] : 0;
}

int main(void)
{
	char err[300];
	struct tmu_texture *tex = tmu_procedural_create("checker:16", 512, TMU_FORMAT_RGBA8_SRGB,
							 err, sizeof(err));
	if (!tex) {
		fprintf(stderr, "%s\n", err);
		return 1;
	}
	struct trace_scene_config sc;
	trace_scene_config_default(&sc);
	struct trace_order_config oc;
	trace_order_config_default(&oc);
	enum { NF = TMU_LOD_FORMULA_COUNT, NFILT = 2 };
	static const char *const filt[NFILT] = { "trilinear", "aniso16" };
	struct tmu_unit *u[NFILT][NF];
	for (int k = 0; k < NFILT; k++)
		for (int f = 0; f < NF; f++) {
			struct tmu_sampler_config smp;
			tmu_sampler_config_default(&smp);
			if (tmu_sampler_apply_spec(&smp, filt[k], err, sizeof(err)) < 0)
				return 1;
			smp.lod_formula = (enum tmu_lod_formula)f;
			u[k][f] = tmu_unit_create(&smp, tex, err, sizeof(err));
			if (!u[k][f])
				return 1;
		}
	size_t cap = (size_t)sc.width * sc.height, n = 0;
	double *dl[NFILT][NF], *dang = malloc(cap * sizeof(double));
	double sq[NFILT][NF] = { { 0 } };
	for (int k = 0; k < NFILT; k++)
		for (int f = 0; f < NF; f++)
			dl[k][f] = malloc(cap * sizeof(double));
	size_t nang = 0;
	struct trace_scene_stream st;
	struct trace_record rec;
	trace_scene_stream_start(&st, &sc, &oc, tex->width, tex->height);
	while (trace_scene_stream_next(&st, &rec) && n < cap) {
		struct tmu_request q = { .s = rec.s, .t = rec.t, .dsdx = rec.dsdx, .dtdx = rec.dtdx,
					 .dsdy = rec.dsdy, .dtdy = rec.dtdy };
		struct tmu_footprint fp;
		tmu_footprint_from_derivs(q.dsdx, q.dtdx, q.dsdy, q.dtdy, tex->width, tex->height, &fp);
		/* trilinear's lambda and the probe's (Pmax/N as the formula has it) */
		double ex = tmu_lod_rho_log2(TMU_LOD_EXACT, fp.ux, fp.vx, fp.uy, fp.vy);
		double pe_x, pe_y;
		tmu_lod_lengths(TMU_LOD_EXACT, fp.ux, fp.vx, fp.uy, fp.vy, &pe_x, &pe_y);
		for (int f = 0; f < NF; f++) {
			dl[0][f][n] = tmu_lod_rho_log2((enum tmu_lod_formula)f, fp.ux, fp.vx, fp.uy, fp.vy) - ex;
			double px, py;
			tmu_lod_lengths((enum tmu_lod_formula)f, fp.ux, fp.vx, fp.uy, fp.vy, &px, &py);
			double mx = fmax(px, py), mn = fmin(px, py), me = fmax(pe_x, pe_y);
			double ne = fmin(ceil(me / fmin(pe_x, pe_y)), 16), nf = fmin(ceil(mx / mn), 16);
			dl[1][f][n] = tmu_lod_log2_len((enum tmu_lod_formula)f, mx / nf) - log2(me / ne);
		}
		if (fp.r_major > 1.05 * fp.r_minor) {
			double half = fp.theta, full = atan2(fp.B, fp.A - fp.C) + M_PI / 2;
			double d = fmod(fabs(full - half), M_PI);
			dang[nang++] = (d > M_PI / 2 ? M_PI - d : d) * 180 / M_PI;
		}
		for (int k = 0; k < NFILT; k++) {
			float want[4], got[4];
			tmu_unit_sample(u[k][0], &q, want);
			for (int f = 1; f < NF; f++) {
				tmu_unit_sample(u[k][f], &q, got);
				for (int c = 0; c < 3; c++) {
					double d = (double)tmu_srgb_encode8(got[c]) - tmu_srgb_encode8(want[c]);
					sq[k][f] += d * d;
				}
			}
		}
		n++;
	}
	printf("%zu requests (plane, 1024x768, checker:16)\n\n", n);
	printf("| filter | formula | LOD - exact: p1 | median | p99 | max |abs| | PSNR vs exact, dB |\n");
	printf("|---|---|---|---|---|---|---|\n");
	for (int k = 0; k < NFILT; k++)
		for (int f = 1; f < NF; f++) {
			double *v = dl[k][f], amax = 0;
			for (size_t i = 0; i < n; i++)
				amax = fmax(amax, fabs(v[i]));
			qsort(v, n, sizeof(double), cmp);
			double mse = sq[k][f] / (3.0 * n);
			printf("| %s | %s | %+.3f | %+.3f | %+.3f | %.3f | %.2f |\n", filt[k],
			       tmu_lod_formula_names[f], quantile(v, n, 0.01), quantile(v, n, 0.5),
			       quantile(v, n, 0.99), amax, mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY);
		}
	qsort(dang, nang, sizeof(double), cmp);
	printf("\nunhalved major-axis angle (atan2(B, A-C) + pi/2) against the halved one,\n"
	       "%zu footprints with R_major > 1.05 R_minor: median %.1f, p90 %.1f, max %.1f degrees\n",
	       nang, quantile(dang, nang, 0.5), quantile(dang, nang, 0.9), quantile(dang, nang, 1.0));
	return 0;
}

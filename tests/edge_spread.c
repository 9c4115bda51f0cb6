/* edge_spread.c — edge_spread.h. */
#include <stddef.h>
#include <stdlib.h>

#include "edge_spread.h"
#include "tmu_unit.h"

#define ES_W 2048
#define ES_H 16

struct edge_spread {
	struct tmu_texture *tex;
	struct tmu_unit *unit;
};

struct edge_spread *edge_spread_create(const char *spec, char *err, size_t errlen)
{
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	if (tmu_sampler_apply_spec(&smp, spec, err, errlen) < 0)
		return NULL;
	smp.wrap_s = TMU_WRAP_CLAMP;
	struct edge_spread *es = calloc(1, sizeof(*es));
	if (!es)
		return NULL;
	es->tex = tmu_texture_create(TMU_FORMAT_R8_UNORM, ES_W, ES_H, 0, err, errlen);
	if (!es->tex)
		goto out_free;
	for (uint32_t y = 0; y < ES_H; y++)
		for (uint32_t x = 0; x < ES_W; x++)
			es->tex->level[0].data[(size_t)y * ES_W + x] = x < ES_W / 2 ? 0 : 255;
	tmu_texture_build_mips(es->tex);
	es->unit = tmu_unit_create(&smp, es->tex, err, errlen);
	if (!es->unit)
		goto out_free_tex;
	return es;
out_free_tex:
	tmu_texture_destroy(es->tex);
out_free:
	free(es);
	return NULL;
}

void edge_spread_destroy(struct edge_spread *es)
{
	if (!es)
		return;
	tmu_unit_destroy(es->unit);
	tmu_texture_destroy(es->tex);
	free(es);
}

/* The response at u (level-0 texels from the left edge of the texture). */
static double response(struct edge_spread *es, double u, double e, double r, int *bad)
{
	struct tmu_request q = { .s = u / ES_W, .t = 0.5, .dsdx = e * r / ES_W,
				 .dtdy = r / ES_H };
	float out[4];
	if (tmu_unit_sample(es->unit, &q, out) < 0)
		*bad = 1;
	return out[0];
}

/* The u where the response crosses level, between lo (below) and hi. */
static double crossing(struct edge_spread *es, double lo, double hi, double level, double e,
		       double r, int *bad)
{
	while (hi - lo > 1e-3) {
		double m = 0.5 * (lo + hi);
		if (response(es, m, e, r, bad) < level)
			lo = m;
		else
			hi = m;
	}
	return 0.5 * (lo + hi);
}

double edge_spread_width(struct edge_spread *es, double e, double r_minor)
{
	int bad = 0;
	double reach = 2.0 * e * r_minor + 16.0;
	double lo = ES_W / 2 - reach, hi = ES_W / 2 + reach;
	double a = crossing(es, lo, hi, 0.1, e, r_minor, &bad);
	double b = crossing(es, lo, hi, 0.9, e, r_minor, &bad);
	return bad ? -1.0 : b - a;
}

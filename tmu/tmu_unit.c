/*
 * tmu_unit.c — dispatch (chosen once at create: the filter's row's planner,
 * as Mesa's softpipe chooses its sampler functions) and counting.
 */
#include "tmu_unit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tmu_filters.h"
#include "tmusim_alloc.h"

struct tmu_unit {
	struct tmu_sampler_config cfg;
	const struct tmu_texture *tex;
	tmu_planner_fn planner;
	struct tmu_plan plan;
	struct tmu_stats stats;
	/* distinct-texel counting: open addressing over (stamp << 32 | key),
	 * an entry valid when its stamp is the current request's */
	uint64_t *set;
	uint32_t set_cap, set_bits, stamp;
	uint32_t last_distinct;
};

struct tmu_unit *tmu_unit_create(const struct tmu_sampler_config *cfg,
				 const struct tmu_texture *tex,
				 char *err, size_t errlen)
{
	if (tmu_sampler_config_check(cfg, err, errlen) < 0)
		return NULL;
	struct tmu_unit *u = tmusim_calloc(1, sizeof(*u));
	if (!u) {
		snprintf(err, errlen, "out of memory for a texture unit");
		return NULL;
	}
	u->cfg = *cfg;
	u->tex = tex;
	u->planner = tmu_filter_row(cfg->filter)->plan;
	tmu_plan_init(&u->plan);
	return u;
}

void tmu_unit_destroy(struct tmu_unit *u)
{
	if (!u)
		return;
	tmusim_free(u->set);
	tmu_plan_free(&u->plan);
	tmusim_free(u);
}

/* Distinct (level, x, y) among the plan's taps; -1 on allocation failure.
 * A texel packs into 32 bits (level < 16, x and y < 2^14 = TMU_MAX_DIM). */
static int64_t count_distinct(struct tmu_unit *u, const struct tmu_plan *p)
{
	uint32_t need = 16, bits = 4;
	while (need < 2 * p->n_taps) {
		need <<= 1;
		bits++;
	}
	if (need > u->set_cap) {
		uint64_t *t = tmusim_calloc(need, sizeof(*t));
		if (!t)
			return -1;
		tmusim_free(u->set);
		u->set = t;
		u->set_cap = need;
		u->set_bits = bits;
		u->stamp = 0;
	}
	if (++u->stamp == 0) {      /* wrapped: clear once every 2^32 requests */
		memset(u->set, 0, sizeof(*u->set) * u->set_cap);
		u->stamp = 1;
	}
	uint32_t mask = u->set_cap - 1, n = 0, shift = 32 - u->set_bits;
	uint64_t st = (uint64_t)u->stamp << 32;
	for (uint32_t i = 0; i < p->n_taps; i++) {
		const struct tmu_tap *t = &p->taps[i];
		uint32_t key = t->level << 28 | t->y << 14 | t->x;
		uint64_t e = st | key;
		uint32_t h = (key * 0x9e3779b1u) >> shift;
		for (;;) {
			uint64_t v = u->set[h];
			if (v == e)
				break;
			if ((v >> 32) != u->stamp) {
				u->set[h] = e;
				n++;
				break;
			}
			h = (h + 1) & mask;
		}
	}
	return n;
}

int tmu_unit_sample(struct tmu_unit *u, const struct tmu_request *req, float rgba[4])
{
	struct tmu_footprint fp;
	struct tmu_plan *p = &u->plan;
	struct tmu_plan_ctx ctx = { &u->cfg, u->tex, req->frame };
	double s = req->s, t = req->t;
	tmu_footprint_from_derivs(req->dsdx, req->dtdx, req->dsdy, req->dtdy,
				  u->tex->width, u->tex->height, &fp);
	if (!isfinite(s) || !isfinite(t)) {
		fp.bad = true;
		s = t = 0.0;
	}
	tmu_plan_reset(p);
	u->planner(&ctx, &fp, s, t, p);
	if (p->oom)
		return -1;
	tmu_plan_execute(p, u->tex, rgba);
	int64_t distinct = count_distinct(u, p);
	if (distinct < 0)
		return -1;
	u->last_distinct = (uint32_t)distinct;

	struct tmu_stats *st = &u->stats;
	st->requests++;
	st->bad_requests += fp.bad;
	st->probes += p->n_probes;
	st->samples += p->n_samples;
	st->ops += p->n_ops;
	st->bilinear_ops += p->n_bilinear;
	st->point_ops += p->n_point;
	st->taps += p->n_taps;
	st->ewa_cap_hits += p->ewa_cap_hits;
	st->distinct_texels += (uint64_t)distinct;
	tmu_hist_add(&st->hist_bilinear, p->n_bilinear);
	tmu_hist_add(&st->hist_taps, p->n_taps);
	tmu_hist_add(&st->hist_cost, tmu_cost_ops(p->n_bilinear, p->n_point));
	return 0;
}

const struct tmu_plan *tmu_unit_last_plan(const struct tmu_unit *u)
{
	return &u->plan;
}

uint32_t tmu_unit_last_distinct(const struct tmu_unit *u)
{
	return u->last_distinct;
}

const struct tmu_stats *tmu_unit_stats(const struct tmu_unit *u)
{
	return &u->stats;
}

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

_Static_assert(TMU_REQ_KIND_COUNT == TMU_STATS_KINDS, "tmu_stats counts every request kind");

const char *const tmu_request_kind_names[TMU_REQ_KIND_COUNT] = {
	"implicit", "grad", "lod", "fetch", "gather",
};

struct tmu_unit {
	struct tmu_sampler_config cfg;
	const struct tmu_texture *tex;
	tmu_planner_fn planner;
	tmu_lod_planner_fn plan_lod;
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
	const struct tmu_filter_row *row = tmu_filter_row(cfg->filter);
	u->planner = row->plan;
	u->plan_lod = row->plan_lod ? row->plan_lod : tmu_plan_lod_trilinear;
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

/* Counts the request whose plan is u->plan (already executed): 0, or -1
 * if the distinct-texel set could not grow. */
static inline int count_request(struct tmu_unit *u, bool bad, unsigned kind)
{
	const struct tmu_plan *p = &u->plan;
	int64_t distinct = count_distinct(u, p);
	if (distinct < 0)
		return -1;
	u->last_distinct = (uint32_t)distinct;

	struct tmu_stats *st = &u->stats;
	st->requests++;
	st->requests_by_kind[kind]++;
	st->bad_requests += bad;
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

int tmu_request_check(const struct tmu_request *req, char *err, size_t errlen)
{
	if ((unsigned)req->kind >= TMU_REQ_KIND_COUNT) {
		snprintf(err, errlen, "request kind: bad value (got %d, expected 0..%d)",
			 (int)req->kind, TMU_REQ_KIND_COUNT - 1);
		return -1;
	}
	if (req->kind == TMU_REQ_GATHER && req->comp > 3) {
		snprintf(err, errlen, "request comp: bad value (got %u, expected 0..3 for a gather)",
			 req->comp);
		return -1;
	}
	return 0;
}

/* The kinds other than implicit and gradients (docs/math.md 10): each plans
 * into u->plan and returns TMU_SAMPLE_OK or TMU_SAMPLE_OUT_OF_RANGE, setting
 * *bad for non-finite input (then filtered with the stand-ins of
 * docs/decisions.md: coordinate (0, 0), the coarsest level). */
typedef int (*kind_plan_fn)(struct tmu_unit *u, const struct tmu_request *req, bool *bad);

/* lambda for a non-finite explicit LOD: above every chain, so the coarsest level */
#define LOD_STAND_IN 1024.0

static void request_coords(const struct tmu_request *req, double *s, double *t, bool *bad)
{
	*s = req->s;
	*t = req->t;
	if (!isfinite(*s) || !isfinite(*t)) {
		*bad = true;
		*s = *t = 0.0;
	}
}

/* textureLod: the filter row's explicit-LOD planner at lod + lod_bias. */
static int plan_lod(struct tmu_unit *u, const struct tmu_request *req, bool *bad)
{
	struct tmu_plan_ctx ctx = { &u->cfg, u->tex, req->frame };
	double s, t, lambda = req->lod + u->cfg.lod_bias;
	request_coords(req, &s, &t, bad);
	if (!isfinite(req->lod)) {
		*bad = true;
		lambda = LOD_STAND_IN;
	}
	u->plan_lod(&ctx, lambda, s, t, &u->plan);
	return TMU_SAMPLE_OK;
}

/* texelFetch: one point op of weight 1 at (x, y) of the level, unwrapped;
 * outside the level or the chain, an empty plan (result 0). */
static int plan_fetch(struct tmu_unit *u, const struct tmu_request *req, bool *bad)
{
	(void)bad;
	const struct tmu_texture *tex = u->tex;
	if (req->level < 0 || (uint32_t)req->level >= tex->levels)
		return TMU_SAMPLE_OUT_OF_RANGE;
	const struct tmu_level *l = &tex->level[req->level];
	if (req->x < 0 || req->y < 0 || (uint32_t)req->x >= l->width || (uint32_t)req->y >= l->height)
		return TMU_SAMPLE_OUT_OF_RANGE;
	u->plan.n_probes = 1;
	u->plan.n_samples = 1;
	/* in range, every wrap mode leaves (x, y) as it is */
	tmu_plan_texel(&u->plan, &u->cfg, l, (unsigned)req->level, req->x, req->y, 1.0f, 0);
	return TMU_SAMPLE_OK;
}

/* textureGather: one bilinear op at (s, t) of the level (clamped to the
 * chain), executed as a gather. */
static int plan_gather(struct tmu_unit *u, const struct tmu_request *req, bool *bad)
{
	const struct tmu_texture *tex = u->tex;
	double s, t;
	request_coords(req, &s, &t, bad);
	unsigned level = req->level < 0 ? 0
		: (uint32_t)req->level >= tex->levels ? tex->levels - 1 : (unsigned)req->level;
	u->plan.n_probes = 1;
	u->plan.n_samples = 1;
	tmu_plan_bilinear(&u->plan, tex, &u->cfg, level, s, t, 1.0f, 0);
	return TMU_SAMPLE_OK;
}

static const struct {
	kind_plan_fn plan;
	bool gather;            /* executed by tmu_plan_execute_gather */
} kind_rows[TMU_REQ_KIND_COUNT] = {
	[TMU_REQ_LOD] = { plan_lod, false },
	[TMU_REQ_FETCH] = { plan_fetch, false },
	[TMU_REQ_GATHER] = { plan_gather, true },
};

static int sample_kind(struct tmu_unit *u, const struct tmu_request *req, float rgba[4])
{
	if (tmu_request_check(req, NULL, 0) < 0) {
		rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0f;
		return TMU_SAMPLE_INVALID;
	}
	struct tmu_plan *p = &u->plan;
	bool bad = false;
	tmu_plan_reset(p);
	int rc = kind_rows[req->kind].plan(u, req, &bad);
	if (p->oom)
		return TMU_SAMPLE_NOMEM;
	if (kind_rows[req->kind].gather)
		tmu_plan_execute_gather(p, u->tex, req->comp, rgba);
	else
		tmu_plan_execute(p, u->tex, rgba);   /* an empty plan gives 0 */
	if (count_request(u, bad, req->kind) < 0)
		return TMU_SAMPLE_NOMEM;
	u->stats.gather_ops += kind_rows[req->kind].gather ? p->n_bilinear : 0;
	u->stats.fetch_out_of_range += rc == TMU_SAMPLE_OUT_OF_RANGE;
	return rc;
}

int tmu_unit_sample(struct tmu_unit *u, const struct tmu_request *req, float rgba[4])
{
	/* implicit derivatives and explicit gradients are one path: the
	 * derivatives given are the footprint's either way */
	if ((unsigned)req->kind > TMU_REQ_GRAD)
		return sample_kind(u, req, rgba);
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
		return TMU_SAMPLE_NOMEM;
	tmu_plan_execute(p, u->tex, rgba);
	if (count_request(u, fp.bad, req->kind) < 0)
		return TMU_SAMPLE_NOMEM;
	return TMU_SAMPLE_OK;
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

/* test_one_pass.c — the one-pass road (tmu_plan.h, struct tmu_pass) gives
 * what the general road gives, to the bit: the colour, every counter, the
 * distinct texels and each op's addresses, for the filters that take it,
 * on the texel formats, wrap modes, coordinate arithmetics and layouts it
 * takes; and it steps aside (the taps written) where it does not apply. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_layout.h"
#include "tmu_mem.h"
#include "tmu_procedural.h"
#include "tmu_unit.h"
#include "test.h"

/* A deterministic stream of requests: coordinates anywhere (outside [0, 1]
 * too), derivatives from magnification to 1:64 anisotropy at every angle,
 * and every 97th with a non-finite coordinate. */
static void request_of(uint32_t i, struct tmu_request *r)
{
	uint64_t x = 0x9e3779b97f4a7c15ull * (i + 1);
	x ^= x >> 29;
	x *= 0xbf58476d1ce4e5b9ull;
	x ^= x >> 32;
	double u0 = (double)(x & 0xffff) / 65536.0, u1 = (double)(x >> 16 & 0xffff) / 65536.0;
	double u2 = (double)(x >> 32 & 0xffff) / 65536.0, u3 = (double)(x >> 48) / 65536.0;
	memset(r, 0, sizeof(*r));
	r->kind = i % 3 ? TMU_REQ_IMPLICIT : TMU_REQ_GRAD;
	r->s = 3.0 * u0 - 1.0;
	r->t = 3.0 * u1 - 1.0;
	double len = pow(2.0, -12.0 + 12.0 * u2), ecc = pow(2.0, 6.0 * u3), a = 6.283185307 * u0 * u1;
	r->dsdx = len * ecc * cos(a);
	r->dtdx = len * ecc * sin(a);
	r->dsdy = -len * sin(a);
	r->dtdy = len * cos(a);
	if (i % 97 == 0)
		r->s = NAN;
}

/* Runs n requests on two units of one configuration, one on the road, and
 * compares them; returns how many took the road. */
static uint32_t compare_roads(const char *spec, const struct tmu_sampler_config *base,
			      struct tmu_texture *tex, const struct mem_layout_sep *sep, bool stats,
			      uint32_t n)
{
	char err[300];
	struct tmu_sampler_config cfg = *base;
	if (!CHECK(tmu_sampler_apply_spec(&cfg, spec, err, sizeof(err)) == 0)) {
		fprintf(stderr, "  %s: %s\n", spec, err);
		return 0;
	}
	struct tmu_unit *a = tmu_unit_create(&cfg, tex, err, sizeof(err));
	struct tmu_unit *b = tmu_unit_create(&cfg, tex, err, sizeof(err));
	struct tmu_pipe_op *ops = calloc(4096, sizeof(*ops)), *gen = NULL;
	uint64_t(*adr)[4] = calloc(4096, sizeof(*adr));
	uint32_t gcap = 0, passed = 0;
	if (!CHECK(a && b && ops && adr))
		goto out;
	tmu_unit_set_texel_stats(a, stats);
	tmu_unit_set_texel_stats(b, stats);
	bool ok = tmu_unit_set_pass(a, sep ? sep->col : NULL, sep ? sep->row : NULL);
	for (uint32_t i = 0; i < n; i++) {
		struct tmu_request r;
		request_of(i, &r);
		float ca[4], cb[4];
		/* a small room now and then: the road steps aside for a long request */
		tmu_unit_pass_to(a, sep ? ops : NULL, sep ? adr : NULL, i % 5 == 4 ? 3 : 4096);
		int ra = tmu_unit_sample(a, &r, ca), rb = tmu_unit_sample(b, &r, cb);
		const struct tmu_plan *pa = tmu_unit_last_plan(a), *pb = tmu_unit_last_plan(b);
		bool same = ra == rb && memcmp(ca, cb, sizeof(ca)) == 0 &&
			    tmu_unit_last_distinct(a) == tmu_unit_last_distinct(b) &&
			    pa->n_ops == pb->n_ops && pa->n_taps == pb->n_taps &&
			    pa->n_bilinear == pb->n_bilinear && pa->n_point == pb->n_point &&
			    pa->n_samples == pb->n_samples && pa->n_probes == pb->n_probes;
		if (!pa->passed && sep) {
			/* stepped aside: the taps are the general road's */
			int64_t k = tmu_mem_plan_ops(pa, sep, NULL, &gen, &gcap);
			same &= k == pb->n_ops;
		}
		if (pa->passed && sep) {
			passed++;
			int64_t k = tmu_mem_plan_ops(pb, sep, NULL, &gen, &gcap);
			same &= k == pa->n_ops;
			for (int64_t j = 0; same && j < k; j++)
				same &= memcmp(gen[j].addr, ops[j].addr, sizeof(gen[j].addr)) == 0 &&
					memcmp(gen[j].addr, adr[j], sizeof(adr[j])) == 0 &&
					ops[j].count == 4 && ops[j].elem_bytes == 0 && ops[j].fill_bytes == 0;
		} else if (pa->passed) {
			passed++;
		}
		if (!CHECK(same)) {
			fprintf(stderr, "  %s: request %u differs (%s road)\n", spec, i,
				pa->passed ? "one-pass" : "general");
			break;
		}
	}
	/* every counter the same */
	CHECK(memcmp(tmu_unit_stats(a), tmu_unit_stats(b), sizeof(struct tmu_stats)) == 0);
	(void)ok;
out:
	tmu_unit_destroy(a);
	tmu_unit_destroy(b);
	free(ops);
	free(adr);
	free(gen);
	return passed;
}

TEST(one_pass_road_equals_the_general_road)
{
	char err[300];
	static const struct {
		const char *tex;
		uint32_t size;
		enum tmu_format fmt;
	} texs[] = {
		{ "checker:8", 256, TMU_FORMAT_RGBA8_UNORM },
		{ "noise", 100, TMU_FORMAT_RGBA8_SRGB },     /* not a power of two */
		{ "checker:4", 64, TMU_FORMAT_R8_UNORM },
		{ "grid", 128, TMU_FORMAT_RG8_UNORM },
	};
	static const char *const specs[] = { "bilinear", "trilinear", "aniso16", "aniso4", "me5",
					     "me3", "feline" };
	static const enum tmu_wrap wraps[] = { TMU_WRAP_REPEAT, TMU_WRAP_CLAMP, TMU_WRAP_MIRROR };
	for (size_t x = 0; x < sizeof(texs) / sizeof(texs[0]); x++) {
		struct tmu_texture *tex = tmu_procedural_create(texs[x].tex, texs[x].size, texs[x].fmt,
								err, sizeof(err));
		if (!CHECK(tex)) {
			fprintf(stderr, "  %s\n", err);
			continue;
		}
		/* the default layout (tiled), linear for R8 and Morton for RG8:
		 * all separable */
		struct mem_layout layout;
		struct mem_layout_sep sep;
		struct mem_layout_config lc = mem_layout_config_default();
		if (texs[x].fmt == TMU_FORMAT_R8_UNORM)
			lc.kind = MEM_LAYOUT_LINEAR;
		if (texs[x].fmt == TMU_FORMAT_RG8_UNORM)
			lc.kind = MEM_LAYOUT_MORTON;
		if (!CHECK(tmu_mem_layout(&layout, &lc, tex, false, err, sizeof(err)) == 0 &&
			   mem_layout_sep_init(&sep, &layout, err, sizeof(err)) == 0)) {
			tmu_texture_destroy(tex);
			continue;
		}
		for (size_t f = 0; f < sizeof(specs) / sizeof(specs[0]); f++)
			for (size_t w = 0; w < sizeof(wraps) / sizeof(wraps[0]); w++) {
				struct tmu_sampler_config base;
				tmu_sampler_config_default(&base);
				base.wrap_s = wraps[w];
				base.wrap_t = wraps[(w + 1) % 3];
				base.coord_math = (f + w) % 2 ? TMU_COORD_FP32 : TMU_COORD_EXACT;
				bool stats = (f + x) % 3 != 2;
				uint32_t got = compare_roads(specs[f], &base, tex, &sep, stats, 600);
				/* every filter here takes the road for most requests */
				CHECK(got > 300);
				/* and without addresses (no memory model) */
				CHECK(compare_roads(specs[f], &base, tex, NULL, stats, 200) > 100);
			}
		mem_layout_sep_free(&sep);
		tmu_texture_destroy(tex);
	}
}

TEST(one_pass_road_steps_aside_where_it_does_not_apply)
{
	char err[300];
	struct tmu_texture *tex = tmu_procedural_create("checker:8", 64, TMU_FORMAT_RGBA8_UNORM, err,
							sizeof(err));
	struct tmu_texture *half = tmu_procedural_create("checker:8", 64, TMU_FORMAT_RGBA16F, err,
							 sizeof(err));
	if (!CHECK(tex && half))
		goto out;
	struct tmu_sampler_config cfg;
	tmu_sampler_config_default(&cfg);
	static const char *const general[] = { "nearest", "ewa", "ewa_ideal" };
	for (size_t f = 0; f < 3; f++) {
		struct tmu_sampler_config c = cfg;
		CHECK(tmu_sampler_apply_spec(&c, general[f], err, sizeof(err)) == 0);
		struct tmu_unit *u = tmu_unit_create(&c, tex, err, sizeof(err));
		if (CHECK(u))
			CHECK(!tmu_unit_set_pass(u, NULL, NULL));
		tmu_unit_destroy(u);
	}
	/* clamp-to-border (the edge path), a half-float texture */
	struct tmu_sampler_config c = cfg;
	CHECK(tmu_sampler_apply_spec(&c, "me5", err, sizeof(err)) == 0);
	c.wrap_s = TMU_WRAP_BORDER;
	struct tmu_unit *u = tmu_unit_create(&c, tex, err, sizeof(err));
	if (CHECK(u))
		CHECK(!tmu_unit_set_pass(u, NULL, NULL));
	tmu_unit_destroy(u);
	c.wrap_s = TMU_WRAP_REPEAT;
	u = tmu_unit_create(&c, half, err, sizeof(err));
	if (CHECK(u))
		CHECK(!tmu_unit_set_pass(u, NULL, NULL));
	tmu_unit_destroy(u);
	/* the road is armed for one request, of an implicit or gradient kind */
	u = tmu_unit_create(&c, tex, err, sizeof(err));
	if (CHECK(u) && CHECK(tmu_unit_set_pass(u, NULL, NULL))) {
		struct tmu_request r;
		float rgba[4];
		request_of(1, &r);
		tmu_unit_pass_to(u, NULL, NULL, 0);
		CHECK(tmu_unit_sample(u, &r, rgba) == TMU_SAMPLE_OK && tmu_unit_last_plan(u)->passed);
		CHECK(tmu_unit_sample(u, &r, rgba) == TMU_SAMPLE_OK && !tmu_unit_last_plan(u)->passed);
		r.kind = TMU_REQ_LOD;
		tmu_unit_pass_to(u, NULL, NULL, 0);
		CHECK(tmu_unit_sample(u, &r, rgba) == TMU_SAMPLE_OK && !tmu_unit_last_plan(u)->passed);
		tmu_unit_set_pass_off(u);
		r.kind = TMU_REQ_IMPLICIT;
		tmu_unit_pass_to(u, NULL, NULL, 0);
		CHECK(tmu_unit_sample(u, &r, rgba) == TMU_SAMPLE_OK && !tmu_unit_last_plan(u)->passed);
	}
	tmu_unit_destroy(u);
out:
	tmu_texture_destroy(tex);
	tmu_texture_destroy(half);
}

static int cmp_u64(const void *a, const void *b)
{
	uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
	return x < y ? -1 : x > y;
}

/* The distinct texels of a plan's taps by sorting their keys. */
static uint32_t distinct_by_sort(const struct tmu_plan *p)
{
	uint64_t *k = malloc(sizeof(*k) * (p->n_taps ? p->n_taps : 1));
	if (!k)
		return UINT32_MAX;
	for (uint32_t i = 0; i < p->n_taps; i++) {
		const struct tmu_tap *t = &p->taps[i];
		k[i] = (uint64_t)t->z << 48 | (uint64_t)t->level << 40 | (uint64_t)t->y << 20 | t->x;
	}
	qsort(k, p->n_taps, sizeof(*k), cmp_u64);
	uint32_t n = 0;
	for (uint32_t i = 0; i < p->n_taps; i++)
		n += i == 0 || k[i] != k[i - 1];
	free(k);
	return n;
}

TEST(ewa_rows_distinct_shortcut_counts_what_a_sort_counts)
{
	/* EWA's rows skip the distinct-texel set when no wrap can fold two
	 * texels onto one: small textures (footprints wider than the level),
	 * every wrap mode, one and two levels, Mesa's edge or not */
	char err[300];
	static const uint32_t sizes[] = { 4, 16, 100 };
	static const enum tmu_wrap wraps[] = { TMU_WRAP_REPEAT, TMU_WRAP_CLAMP, TMU_WRAP_MIRROR,
					       TMU_WRAP_BORDER };
	uint32_t shortcut = 0, counted = 0;
	for (size_t z = 0; z < 3; z++) {
		struct tmu_texture *tex = tmu_procedural_create("noise", sizes[z], TMU_FORMAT_RGBA8_UNORM,
								err, sizeof(err));
		if (!CHECK(tex))
			continue;
		for (size_t w = 0; w < 4; w++)
			for (unsigned variant = 0; variant < 4; variant++) {
				struct tmu_sampler_config cfg;
				tmu_sampler_config_default(&cfg);
				CHECK(tmu_sampler_apply_spec(&cfg, "ewa", err, sizeof(err)) == 0);
				cfg.wrap_s = wraps[w];
				cfg.wrap_t = wraps[(w + variant) % 4];
				cfg.ewa.levels = variant & 1 ? 2 : 1;
				cfg.ewa.edge = variant & 2 ? TMU_EWA_EDGE_MESA : cfg.ewa.edge;
				cfg.ewa.max_texels = variant == 3 ? 16 : 0;
				struct tmu_unit *u = tmu_unit_create(&cfg, tex, err, sizeof(err));
				if (!CHECK(u))
					continue;
				for (uint32_t i = 0; i < 400; i++) {
					struct tmu_request r;
					request_of(i, &r);
					/* footprints up to many times the level */
					r.dsdx *= 8.0;
					r.dtdy *= 8.0;
					float rgba[4];
					if (tmu_unit_sample(u, &r, rgba) != TMU_SAMPLE_OK)
						continue;
					const struct tmu_plan *p = tmu_unit_last_plan(u);
					shortcut += p->distinct && p->n_taps > 0;
					counted += !p->distinct;
					if (!CHECK_EQ(tmu_unit_last_distinct(u), distinct_by_sort(p))) {
						fprintf(stderr, "  size %u, wrap %zu, variant %u, request %u\n",
							sizes[z], w, variant, i);
						break;
					}
				}
				tmu_unit_destroy(u);
			}
		tmu_texture_destroy(tex);
	}
	/* both roads were taken */
	CHECK(shortcut > 1000);
	CHECK(counted > 1000);
}

/* test_cost_model.c — the hardware and shader cost models (workload.*,
 * docs/filters.md "Cost models"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_config.h"
#include "sim_run.h"
#include "test.h"

TEST(cost_models_closed_forms)
{
	struct tmu_cost_model hw = { false, 1.0 }, sh1 = { true, 1.0 }, sh05 = { true, 0.5 },
			      sh0 = { true, 0.0 }, sh025 = { true, 0.25 };
	CHECK_EQ(tmu_cost_model_ops(&hw, 3, 5), 5);      /* 3 + ceil(5 / 4) */
	CHECK_EQ(tmu_cost_model_ops(NULL, 3, 5), 5);
	CHECK_EQ(tmu_cost_model_ops(&sh1, 3, 5), 13);    /* 3 + 5 fetches + 5 ALU */
	CHECK_EQ(tmu_cost_model_ops(&sh05, 3, 5), 11);   /* 2.5 ALU slots round up to 3 */
	CHECK_EQ(tmu_cost_model_ops(&sh0, 3, 5), 8);
	CHECK_EQ(tmu_cost_model_ops(&sh1, 7, 0), 7);     /* bilinear ops cost 1 in both */
	CHECK_EQ(tmu_cost_model_point_quarters(&hw), 1);
	CHECK_EQ(tmu_cost_model_point_quarters(&sh1), 8);
	CHECK_EQ(tmu_cost_model_point_quarters(&sh025), 5);
	CHECK_EQ(tmu_cost_model_point_quarters(&sh0), 4);
}

static struct sim_result *run(const char *const *sets, size_t n)
{
	struct sim_config cfg;
	char msg[600];
	sim_config_default(&cfg);
	cfg.scene.width = 96;
	cfg.scene.height = 64;
	cfg.quality.reference = false;
	for (size_t i = 0; i < n && sets[i]; i++)
		CHECK(sim_config_set_assignment(&cfg, sets[i], "test", msg, sizeof(msg)) == 0);
	struct tmu_texture *tex = sim_texture_load(&cfg.texture, msg, sizeof(msg));
	struct sim_result *res = calloc(1, sizeof(*res));
	if (!CHECK(tex && res) || !CHECK(sim_run(&cfg, NULL, tex, res, msg, sizeof(msg)) == 0)) {
		fprintf(stderr, "  %s\n", msg);
		free(res);
		res = NULL;
	}
	tmu_texture_destroy(tex);
	return res;
}

TEST(shader_cost_model_in_the_workload_and_the_timed_pipeline)
{
	static const char *const hw[] = { "sampler.filter=ewa", NULL };
	static const char *const sh[] = { "sampler.filter=ewa", "workload.cost_model=shader",
					  "workload.alu_per_texel=1", NULL };
	static const char *const hwt[] = { "sampler.filter=ewa", "timing.mode=timed", NULL };
	static const char *const sht[] = { "sampler.filter=ewa", "timing.mode=timed",
					   "workload.cost_model=shader", "workload.alu_per_texel=1", NULL };
	static const char *const me[] = { "sampler.filter=me5", "workload.cost_model=shader", NULL };
	static const char *const me_hw[] = { "sampler.filter=me5", NULL };
	struct sim_result *a = run(hw, 1), *b = run(sh, 3), *c = run(hwt, 2), *d = run(sht, 4);
	struct sim_result *e = run(me, 2), *f = run(me_hw, 1);
	if (a && b) {
		/* the same taps; each point read one fetch plus one ALU slot */
		CHECK_EQ(a->tmu.point_ops, b->tmu.point_ops);
		CHECK_EQ(b->tmu.hist_cost.sum, b->tmu.bilinear_ops + 2 * b->tmu.point_ops);
		CHECK(b->tmu.hist_cost.sum > 4 * a->tmu.hist_cost.sum);
		/* the work map is the same cost, pixel by pixel */
		uint64_t w = 0;
		for (size_t i = 0; i < (size_t)b->width * b->height; i++)
			w += b->work[i];
		CHECK_EQ(w, b->tmu.hist_cost.sum);
		/* images and memory do not depend on how the work is costed */
		CHECK(memcmp(a->image, b->image, (size_t)a->width * a->height * 3) == 0);
		CHECK_EQ(a->mem.l1.misses, b->mem.l1.misses);
	}
	if (c && d) {
		/* shader costing: the data stage takes 8 quarter units a point op,
		 * 4 x bilinear_ops_per_clock (16) units a cycle: at least that bound */
		uint64_t bound = (d->tmu.point_ops * 8 + d->tmu.bilinear_ops * 4) / 16;
		CHECK(d->timing.r.cycles >= bound);
		CHECK(d->timing.r.cycles > c->timing.r.cycles);
		CHECK(memcmp(c->image, d->image, (size_t)c->width * c->height * 3) == 0);
	}
	if (e && f)   /* a filter of bilinear ops costs the same in both models */
		CHECK_EQ(e->tmu.hist_cost.sum, f->tmu.hist_cost.sum);
	struct sim_result *all[] = { a, b, c, d, e, f };
	for (int i = 0; i < 6; i++) {
		if (all[i])
			sim_result_free(all[i]);
		free(all[i]);
	}
	/* a negative ALU cost is a clear error */
	struct sim_config cfg;
	char msg[300];
	sim_config_default(&cfg);
	CHECK(sim_config_set(&cfg, "workload.alu_per_texel", "-1", "test", msg, sizeof(msg)) < 0);
	CHECK_CONTAINS(msg, "workload.alu_per_texel: bad value");
}

/*
 * tmu_pipe.c — the timed pipeline's driver: configuration, FIFOs, the
 * units stepped in lockstep (last stage first), memory responses routed
 * back, idle cycles skipped to the next event.
 */
#include "tmu_pipe_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const tmu_miss_path_names[TMU_MISS_PATH_COUNT] = { "prefetch", "blocking" };

const char *const tmu_stall_names[TMU_STALL_COUNT] = {
	"setup_quad_fifo_full", "setup_warps_in_flight", "seq_op_fifo_full",
	"addr_tag_fifo_full", "tag_ports", "tag_fragment_fifo_full",
	"tag_request_fifo_full", "tag_reorder_buffer_full", "tag_blocking_miss",
	"miss_l2_busy", "data_wait", "data_bank_conflict", "data_filter_fifo_full",
	"retire_warp_incomplete",
};

int ring_init(struct ring *r, uint32_t esize, uint32_t cap)
{
	r->buf = calloc(cap, esize);
	r->esize = esize;
	r->cap = cap;
	r->head = r->n = 0;
	return r->buf ? 0 : -1;
}

void ring_free(struct ring *r)
{
	free(r->buf);
	r->buf = NULL;
}

struct tmu_pipe_config tmu_pipe_config_default(void)
{
	/* docs/memory.md's grounded defaults: 1 quad and 4 bilinear ops per clock, 4 tags
	 * per clock, hit latency 4, prefetching with a 128-entry fragment FIFO,
	 * 8-entry request FIFO, 128-entry reorder buffer; L2 hit 120 cycles. */
	struct tmu_pipe_config c = {
		.n_tmus = 1, .quads_per_clock = 1, .bilinear_ops_per_clock = 4,
		.tags_per_clock = 4, .l1_hit_latency = 4, .filter_latency = 4,
		.miss_path = TMU_MISS_PREFETCH, .quad_fifo = 4, .op_fifo = 16,
		.fragment_fifo = 128, .request_fifo = 8, .reorder_buffer = 128,
		.misses_per_clock = 1, .filter_fifo = 16, .warp_pixels = 32,
		.warps_in_flight = 16, .l2_latency = 120, .l2_banks = 8, .core_ghz = 1.0,
		.perfect_memory = false, .max_cycles = 0,
	};
	return c;
}

int tmu_pipe_config_check(const struct tmu_pipe_config *c, char *err, size_t errlen)
{
	struct { const char *name; uint32_t v, lo, hi; } r[] = {
		{ "memory.n_tmus", c->n_tmus, 1, MEM_HIER_MAX_TMUS },
		{ "timing.quads_per_clock", c->quads_per_clock, 1, 16 },
		{ "timing.tags_per_clock", c->tags_per_clock, 1, 64 },
		{ "timing.l1_hit_latency", c->l1_hit_latency, 1, 1000 },
		{ "timing.filter_latency", c->filter_latency, 0, 1000 },
		{ "timing.quad_fifo", c->quad_fifo, 1, 4096 },
		{ "timing.op_fifo", c->op_fifo, 4, 65536 },
		{ "timing.fragment_fifo", c->fragment_fifo, 1, 65536 },
		{ "timing.request_fifo", c->request_fifo, 4, 65536 },
		{ "timing.reorder_buffer", c->reorder_buffer, 4, 65536 },
		{ "timing.misses_per_clock", c->misses_per_clock, 1, 64 },
		{ "timing.filter_fifo", c->filter_fifo, 1, 65536 },
		{ "timing.warps_in_flight", c->warps_in_flight, 1, 4096 },
		{ "timing.l2_hit_latency", c->l2_latency, 0, 100000 },
	};
	for (size_t i = 0; i < sizeof(r) / sizeof(r[0]); i++) {
		if (r[i].v < r[i].lo || r[i].v > r[i].hi) {
			snprintf(err, errlen, "%s: out of range (got %u, expected %u..%u)", r[i].name,
				 r[i].v, r[i].lo, r[i].hi);
			return -1;
		}
	}
	uint32_t b = c->bilinear_ops_per_clock;
	if (b != 4 && b != 8 && b != 16) {
		snprintf(err, errlen, "timing.bilinear_ops_per_clock: not 4, 8 or 16 (got %u; four lanes issue bilinear_ops_per_clock / 4 ops each)", b);
		return -1;
	}
	if (c->warp_pixels < 4 || c->warp_pixels > 4096 || c->warp_pixels % 4) {
		snprintf(err, errlen, "timing.warp_pixels: not a multiple of 4 in 4..4096 (got %u)",
			 c->warp_pixels);
		return -1;
	}
	if ((unsigned)c->miss_path >= TMU_MISS_PATH_COUNT) {
		snprintf(err, errlen, "timing.miss_path: unknown");
		return -1;
	}
	if ((uint64_t)c->warps_in_flight * c->warp_pixels > (1u << 20)) {
		snprintf(err, errlen, "timing.warps_in_flight: x warp_pixels over 2^20 pixels in flight (got %u x %u)",
			 c->warps_in_flight, c->warp_pixels);
		return -1;
	}
	return 0;
}

static void unit_free(struct tmu_pipe *p)
{
	if (p->bufs)
		for (uint32_t i = 0; i < p->n_bufs; i++)
			free(p->bufs[i]);
	free(p->bufs);
	free(p->buf_cap);
	free(p->px);
	free(p->rob);
	free(p->fl_key);
	free(p->fl_slot);
	free(p->pool);
	free(p->free_ops);
	ring_free(&p->quads);
	ring_free(&p->seq_out);
	ring_free(&p->tag_in);
	ring_free(&p->frag);
	ring_free(&p->reqs);
	ring_free(&p->filt);
}

static int unit_init(struct tmu_pipe *p, const struct tmu_pipe_config *c, unsigned id,
		     struct mem_hier *h, struct mem_timed *mt, uint32_t eb,
		     tmu_pipe_source_fn src, tmu_pipe_retire_fn on_retire, void *ctx)
{
	memset(p, 0, sizeof(*p));
	p->cfg = c;
	p->id = id;
	p->h = h;
	p->mt = mt;
	p->elem_bytes = eb;
	p->l1_line = mem_hier_cfg(h)->l1.line_bytes;
	p->l1_sector = mem_hier_l1_sector_bytes(h);
	p->src = src;
	p->on_retire = on_retire;
	p->ctx = ctx;
	p->px_cap = c->warps_in_flight * c->warp_pixels;
	p->px = calloc(p->px_cap, sizeof(*p->px));
	p->px_mask = (p->px_cap & (p->px_cap - 1)) ? 0 : p->px_cap - 1;
	for (p->n_bufs = 1; p->n_bufs < 4 * (c->quad_fifo + 2); p->n_bufs <<= 1)
		;
	p->bufs = calloc(p->n_bufs, sizeof(*p->bufs));
	p->buf_cap = calloc(p->n_bufs, sizeof(*p->buf_cap));
	p->rob = calloc(c->reorder_buffer, sizeof(*p->rob));
	uint32_t fl = 16;
	while (fl < 2 * c->reorder_buffer)
		fl <<= 1;
	p->fl_mask = fl - 1;
	p->fl_key = calloc(fl, sizeof(*p->fl_key));
	p->fl_slot = calloc(fl, sizeof(*p->fl_slot));
	if (!p->px || !p->bufs || !p->buf_cap || !p->rob || !p->fl_key || !p->fl_slot ||
	    ring_init(&p->quads, sizeof(struct quad), c->quad_fifo) < 0 ||
	    ring_init(&p->seq_out, sizeof(uint32_t), c->op_fifo) < 0 ||
	    ring_init(&p->tag_in, sizeof(uint32_t), c->op_fifo) < 0 ||
	    ring_init(&p->frag, sizeof(uint32_t), c->fragment_fifo) < 0 ||
	    ring_init(&p->reqs, sizeof(struct miss_req), c->request_fifo) < 0 ||
	    ring_init(&p->filt, sizeof(uint32_t), c->filter_fifo) < 0)
		return -1;
	/* at most every op FIFO full at once */
	uint32_t n = 2 * c->op_fifo + c->fragment_fifo + c->filter_fifo;
	p->pool = calloc(n, sizeof(*p->pool));
	p->free_ops = calloc(n, sizeof(*p->free_ops));
	if (!p->pool || !p->free_ops)
		return -1;
	for (uint32_t i = 0; i < n; i++)
		p->free_ops[i] = n - 1 - i;
	p->n_free = n;
	return 0;
}

static bool unit_done(const struct tmu_pipe *p)
{
	return p->src_done && p->px_retired == p->px_setup && !p->seq_active &&
	       ring_empty(&p->quads) && ring_empty(&p->seq_out) && ring_empty(&p->tag_in) &&
	       ring_empty(&p->frag) && ring_empty(&p->reqs) && ring_empty(&p->filt) &&
	       p->rob_used == 0;
}

static void unit_step(struct tmu_pipe *p, uint64_t now)
{
	p->progress = false;
	p->wake = UINT64_MAX;
	p->stalled = 0;
	tmu_pipe_retire_step(p, now);
	tmu_pipe_filter_step(p, now);
	tmu_pipe_data_step(p, now);
	tmu_pipe_miss_step(p, now);
	tmu_pipe_tag_step(p, now);
	tmu_pipe_addr_step(p, now);
	tmu_pipe_seq_step(p, now);
	tmu_pipe_setup_step(p, now);
}

static void add_stats(struct tmu_pipe_stats *a, const struct tmu_pipe_stats *b)
{
	a->pixels += b->pixels;
	a->quads += b->quads;
	a->warps += b->warps;
	a->ops += b->ops;
	a->bilinear_ops += b->bilinear_ops;
	a->point_ops += b->point_ops;
	a->seq_busy_cycles += b->seq_busy_cycles;
	a->l1_lines += b->l1_lines;
	a->l1_misses += b->l1_misses;
	a->l1_hits_in_flight += b->l1_hits_in_flight;
	for (int i = 0; i < TMU_STALL_COUNT; i++)
		a->stall[i] += b->stall[i];
	tmu_hist_merge(&a->hist_miss_latency, &b->hist_miss_latency);
	tmu_hist_merge(&a->hist_hit_latency, &b->hist_hit_latency);
	if (b->analytic_cycles > a->analytic_cycles)
		a->analytic_cycles = b->analytic_cycles;   /* the units run in parallel */
}

int tmu_timed_run(const struct tmu_pipe_config *cfg, struct mem_hier *h, uint32_t elem_bytes,
		  tmu_pipe_source_fn src, tmu_pipe_retire_fn on_retire, void *ctx,
		  struct tmu_timed_result *out, char *err, size_t errlen)
{
	memset(out, 0, sizeof(*out));
	if (tmu_pipe_config_check(cfg, err, errlen) < 0)
		return -1;
	if (cfg->n_tmus != mem_hier_cfg(h)->n_tmus) {
		snprintf(err, errlen, "timing: %u units but the hierarchy has %u L1s", cfg->n_tmus,
			 mem_hier_cfg(h)->n_tmus);
		return -1;
	}
	int rc = -1;
	struct mem_timed *mt = NULL;
	struct tmu_pipe *u = calloc(cfg->n_tmus, sizeof(*u));
	if (!u) {
		snprintf(err, errlen, "timing: out of memory");
		return -1;
	}
	if (!cfg->perfect_memory) {
		struct mem_timed_config mc = { cfg->l2_latency, cfg->l2_banks, cfg->core_ghz };
		mt = mem_timed_create(h, &mc, err, errlen);
		if (!mt)
			goto out_free;
	}
	for (unsigned i = 0; i < cfg->n_tmus; i++) {
		if (unit_init(&u[i], cfg, i, h, mt, elem_bytes, src, on_retire, ctx) < 0) {
			snprintf(err, errlen, "timing: out of memory for the pipeline state");
			goto out_free;
		}
	}
	uint64_t now = 0;
	for (;;) {
		if (mt) {
			mem_timed_step(mt, now);
			struct mem_timed_resp r;
			while (mem_timed_pop(mt, now, &r)) {
				struct tmu_pipe *p = &u[r.tag >> 32];
				struct rob_slot *s = &p->rob[(uint32_t)r.tag];
				s->runs_left--;
				if (r.cycle > s->ready)
					s->ready = r.cycle;
			}
		}
		bool progress = false, done = true;
		uint64_t wake = UINT64_MAX;
		/* round-robin priority at the shared L2: a different unit first
		 * each cycle */
		unsigned first = cfg->n_tmus == 1 ? 0 : (unsigned)(now % cfg->n_tmus);
		for (unsigned k = 0; k < cfg->n_tmus; k++) {
			unsigned at = first + k;
			struct tmu_pipe *p = &u[at < cfg->n_tmus ? at : at - cfg->n_tmus];
			unit_step(p, now);
			if (p->failed) {
				snprintf(err, errlen, "timing: unit %u failed at cycle %llu (out of memory or a source error)",
					 p->id, (unsigned long long)now);
				goto out_free;
			}
			progress |= p->progress;
			wake = p->wake < wake ? p->wake : wake;
		}
		for (unsigned k = 0; k < cfg->n_tmus; k++)
			done &= unit_done(&u[k]);
		if (mt && mem_timed_failed(mt)) {
			snprintf(err, errlen, "timing: out of memory in the memory model");
			goto out_free;
		}
		if (done && (!mt || mem_timed_pending(mt) == 0)) {
			out->cycles = now + 1;
			for (unsigned k = 0; k < cfg->n_tmus; k++)
				for (uint32_t m = u[k].stalled; m; m &= m - 1)
					u[k].st.stall[__builtin_ctz(m)]++;
			break;
		}
		uint64_t next = now + 1;
		if (!progress) {
			uint64_t e = mt ? mem_timed_next_event(mt, now) : UINT64_MAX;
			e = wake < e ? wake : e;
			if (e == UINT64_MAX) {
				snprintf(err, errlen, "timing: deadlock at cycle %llu (no stage can move and no event is pending)",
					 (unsigned long long)now);
				goto out_free;
			}
			if (e > next) {
				out->skipped_cycles += e - next;
				next = e;
			}
		}
		for (unsigned k = 0; k < cfg->n_tmus; k++)
			for (uint32_t m = u[k].stalled; m; m &= m - 1)
				u[k].st.stall[__builtin_ctz(m)] += next - now;
		now = next;
		if (cfg->max_cycles && now > cfg->max_cycles) {
			snprintf(err, errlen, "timing: stopped at the cycle limit (%llu cycles)",
				 (unsigned long long)cfg->max_cycles);
			goto out_free;
		}
	}
	for (unsigned k = 0; k < cfg->n_tmus; k++) {
		tmu_hist_add_n(&u[k].st.hist_hit_latency, cfg->l1_hit_latency, u[k].plain_hits);
		add_stats(&out->pipe, &u[k].st);
	}
	if (mt) {
		out->dram = *mem_dsched_stats(mem_timed_dram(mt));
		out->l2 = *mem_timed_stats(mt);
		out->dram_timing = *mem_dsched_timing(mem_timed_dram(mt));
	}
	rc = 0;
out_free:
	for (unsigned k = 0; k < cfg->n_tmus; k++)
		unit_free(&u[k]);
	free(u);
	mem_timed_destroy(mt);
	return rc;
}

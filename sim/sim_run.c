/* sim_run.c — texture loading and the render loop (functional and timed drivers). */
#include "sim_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mem_layout.h"
#include "tmu_dds.h"
#include "tmu_image.h"
#include "tmu_mem.h"
#include "tmu_footprint.h"
#include "tmu_procedural.h"
#include "tmu_quality.h"
#include "tmu_unit.h"
#include "trace_file.h"
#include "trace_scene.h"
#include "tmusim_alloc.h"

static enum tmu_format resolve_format(enum sim_texformat f, unsigned channels)
{
	switch (f) {
	case SIM_TEXFORMAT_R8_UNORM: return TMU_FORMAT_R8_UNORM;
	case SIM_TEXFORMAT_RGBA8_UNORM: return TMU_FORMAT_RGBA8_UNORM;
	case SIM_TEXFORMAT_RGBA8_SRGB: return TMU_FORMAT_RGBA8_SRGB;
	case SIM_TEXFORMAT_BC1:
	case SIM_TEXFORMAT_BC3:
	case SIM_TEXFORMAT_BC7: return TMU_FORMAT_RGBA8_SRGB;
	case SIM_TEXFORMAT_BC4:
	case SIM_TEXFORMAT_BC5: return TMU_FORMAT_RGBA8_UNORM;
	case SIM_TEXFORMAT_RG8_UNORM: return TMU_FORMAT_RG8_UNORM;
	case SIM_TEXFORMAT_RGBA16F: return TMU_FORMAT_RGBA16F;
	default: return channels == 1 ? TMU_FORMAT_R8_UNORM : TMU_FORMAT_RGBA8_SRGB;
	}
}

static enum tmu_compression compression_of(enum sim_texformat f)
{
	return f == SIM_TEXFORMAT_BC1 ? TMU_COMPRESSION_BC1 : f == SIM_TEXFORMAT_BC3 ? TMU_COMPRESSION_BC3 :
	       f == SIM_TEXFORMAT_BC7 ? TMU_COMPRESSION_BC7 : f == SIM_TEXFORMAT_BC4 ? TMU_COMPRESSION_BC4 :
	       f == SIM_TEXFORMAT_BC5 ? TMU_COMPRESSION_BC5 : TMU_COMPRESSION_NONE;
}

static bool is_dds(const char *path)
{
	size_t n = strlen(path);
	return n >= 4 && (strcmp(path + n - 4, ".dds") == 0 || strcmp(path + n - 4, ".DDS") == 0);
}

/* The texture as loaded, then compressed when texture.format asks. */
static struct tmu_texture *load_plain(const struct sim_texture_config *cfg, char *err, size_t errlen);

struct tmu_texture *sim_texture_load(const struct sim_texture_config *cfg,
				     char *err, size_t errlen)
{
	char why[512];
	struct stat sb;
	if ((unsigned)cfg->format >= SIM_TEXFORMAT_COUNT || !memchr(cfg->source, '\0', sizeof(cfg->source))) {
		snprintf(err, errlen, "texture.format: not one of its values (got %d)", (int)cfg->format);
		return NULL;
	}
	if (!tmu_procedural_is(cfg->source) && stat(cfg->source, &sb) == 0 && S_ISDIR(sb.st_mode)) {
		snprintf(err, errlen, "texture.source: %s: a folder, not a texture file", cfg->source);
		return NULL;
	}
	if (is_dds(cfg->source)) {
		if (cfg->format != SIM_TEXFORMAT_AUTO) {
			snprintf(err, errlen, "texture.format: a DDS file keeps its own format (expected auto)");
			return NULL;
		}
		struct tmu_texture *t = tmu_dds_load(cfg->source, why, sizeof(why));
		if (!t)
			snprintf(err, errlen, "texture.source: %s", why);
		return t;
	}
	struct tmu_texture *t = load_plain(cfg, err, errlen);
	enum tmu_compression c = compression_of(cfg->format);
	if (t && c != TMU_COMPRESSION_NONE && tmu_texture_compress(t, c, why, sizeof(why)) < 0) {
		snprintf(err, errlen, "texture.format: %s", why);
		tmu_texture_destroy(t);
		return NULL;
	}
	return t;
}

static struct tmu_texture *load_plain(const struct sim_texture_config *cfg, char *err, size_t errlen)
{
	char why[512];
	if (tmu_procedural_is(cfg->source)) {
		struct tmu_texture *t = tmu_procedural_create(cfg->source, cfg->size,
							      resolve_format(cfg->format, 4),
							      why, sizeof(why));
		if (!t)
			snprintf(err, errlen, "texture.source: %s", why);
		return t;
	}
	struct tmu_image img;
	if (tmu_image_load(cfg->source, &img, why, sizeof(why)) < 0) {
		if (access(cfg->source, F_OK) != 0)
			snprintf(err, errlen, "texture.source: %s; not a procedural texture either (expected checker[:N], grid[:N], mipcolors, noise[:SEED], a netpbm file or a .dds file)",
				 why);
		else
			snprintf(err, errlen, "texture.source: %s", why);
		return NULL;
	}
	struct tmu_texture *t = tmu_texture_from_image(&img, resolve_format(cfg->format, img.channels),
						       why, sizeof(why));
	tmu_image_free(&img);
	if (!t)
		snprintf(err, errlen, "texture.source: %s: %s", cfg->source, why);
	return t;
}

int sim_run(const struct sim_config *cfg, const struct tmu_sampler_config *smp,
		const struct tmu_texture *tex, struct sim_result *res,
		char *err, size_t errlen)
{
	return sim_run_opts(cfg, smp, tex, NULL, res, err, errlen);
}

/* The memory side of a run: layout and hierarchy, or nothing. */
struct sim_mem {
	struct mem_layout layout;       /* the L1's view of the texture */
	struct mem_layout fill_layout;  /* decode on fill: the blocks below the L1 */
	struct mem_layout_sep sep, fill_sep;   /* their address tables */
	bool decoded;                   /* the L1 holds decoded texels of a compressed texture */
	struct mem_hier *hier;
	uint32_t tiles_x, tile;
};

static int sim_mem_open(struct sim_mem *m, const struct sim_config *cfg,
			const struct tmu_texture *tex, const struct sim_opts *opts,
			struct sim_result *res, char *err, size_t errlen)
{
	memset(m, 0, sizeof(*m));
	if (!cfg->memory.enabled || (opts && opts->no_memory))
		return 0;
	m->decoded = tex->compression != TMU_COMPRESSION_NONE && cfg->memory.l1_holds == SIM_L1_DECODED;
	if (sim_config_memory(cfg, &res->mem.cfg, err, errlen) < 0 ||
	    tmu_mem_layout(&m->layout, &cfg->layout, tex, !m->decoded, err, errlen) < 0 ||
	    (m->decoded && tmu_mem_layout(&m->fill_layout, &cfg->layout, tex, true, err, errlen) < 0) ||
	    mem_layout_sep_init(&m->sep, &m->layout, err, errlen) < 0 ||
	    (m->decoded && mem_layout_sep_init(&m->fill_sep, &m->fill_layout, err, errlen) < 0))
		return -1;
	m->hier = mem_hier_create(&res->mem.cfg, err, errlen);
	if (!m->hier)
		return -1;
	if (opts && opts->line_hook)
		mem_hier_set_line_hook(m->hier, opts->line_hook, opts->line_ctx);
	if (opts && opts->burst_hook)
		mem_hier_set_burst_hook(m->hier, opts->burst_hook, opts->burst_ctx);
	if (opts && opts->timed_burst_hook)
		mem_hier_set_timed_burst_hook(m->hier, opts->timed_burst_hook, opts->burst_ctx);
	m->tile = cfg->memory.tmu_tile;
	m->tiles_x = (cfg->scene.width + m->tile - 1) / m->tile;
	res->mem.enabled = true;
	res->mem.layout_bytes = m->layout.end - m->layout.cfg.base;
	res->mem.texture_bytes = m->layout.data_bytes;
	res->mem.layout_padding = mem_layout_padding(&m->layout);
	return 0;
}

static void sim_mem_free(struct sim_mem *m)
{
	mem_hier_destroy(m->hier);
	m->hier = NULL;
	mem_layout_sep_free(&m->sep);
	mem_layout_sep_free(&m->fill_sep);
}

/* Screen tiles go round-robin to the texture units. */
static unsigned sim_mem_tmu(const struct sim_mem *m, uint32_t x, uint32_t y, uint32_t n_tmus)
{
	uint64_t tile = (uint64_t)(y / m->tile) * m->tiles_x + x / m->tile;
	return (unsigned)(tile % n_tmus);
}

static int sim_mem_close(struct sim_mem *m, struct sim_result *res, char *err, size_t errlen)
{
	if (!m->hier)
		return 0;
	struct sim_mem_result *r = &res->mem;
	if (mem_hier_lost_keys(m->hier)) {
		snprintf(err, errlen, "out of memory for the sets of lines seen and sectors filled "
			 "(their counts would be low)");
		return -1;
	}
	r->hier = *mem_hier_stats(m->hier);
	mem_hier_l1_total(m->hier, &r->l1);
	if (mem_hier_l2(m->hier))
		r->l2 = *mem_cache_stats(mem_hier_l2(m->hier));
	r->dram = *mem_dram_stats(mem_hier_dram(m->hier));
	r->dram_banked = mem_dram_is_banked(mem_hier_dram(m->hier));
	if (res->timing.enabled && !res->timing.perfect_memory) {
		/* the controller's order, not the functional request order */
		const struct mem_dsched_stats *d = &res->timing.r.dram;
		r->dram.reads = d->bursts;
		r->dram.bursts = d->bursts;
		r->dram.bytes = d->bursts * r->cfg.dram.burst_bytes;
		r->dram.row_hits = d->row_hits;
		r->dram.row_misses = d->row_misses;
		r->dram.row_conflicts = d->row_conflicts;
		r->dram.activates = d->activates;
		r->dram.precharges = d->precharges;
	}
	size_t n;
	const struct mem_hier_frame *f = mem_hier_frames(m->hier, &n);
	int rc = 0;
	if (n) {
		r->frames = tmusim_malloc(n * sizeof(*f));
		if (r->frames) {
			memcpy(r->frames, f, n * sizeof(*f));
			r->n_frames = n;
		} else {
			snprintf(err, errlen, "out of memory for the frame records");
			rc = -1;
		}
	}
	mem_hier_destroy(m->hier);
	m->hier = NULL;
	return rc;
}

/* One functional-mode quad buffer per texture unit (memory.issue = quad). */
struct qbuf {
	uint32_t n;
	uint32_t pixel[4], frame[4], misses[4], accesses[4];
	struct tmu_pipe_op *ops[4];
	uint32_t n_ops[4], cap[4];
	bool point[4];                  /* the lane's pixel has point ops */
};

/* Records waiting for their unit (timed mode). */
struct rqueue {
	struct trace_record *r;
	size_t head, n, cap;
};

struct sim {
	const struct sim_config *cfg;
	const struct tmu_texture *tex;
	struct tmu_unit *unit;
	struct sim_result *res;
	struct sim_mem mem;
	bool srgb;
	struct trace_scene_stream st;
	struct trace_reader *trace;     /* replay: the requests come from a file */
	bool failed;                    /* the source failed (err written) */
	uint64_t polls;                 /* requests taken (the interrupt check's clock) */
	struct qbuf *qb;
	struct rqueue *q;
	unsigned flush_tmu;
	bool (*stop)(void *ctx);   /* polled; true stops the run ("interrupted") */
	void *stop_ctx;
	char *err;
	size_t errlen;
};

/* The next request of the run: 1, 0 at the end, -1 (err written). */
static int sim_next(struct sim *s, struct trace_record *rec)
{
	if ((++s->polls & 63) == 0 && s->stop && s->stop(s->stop_ctx)) {
		snprintf(s->err, s->errlen, "interrupted");
		s->failed = true;
		return -1;
	}
	if (!s->trace)
		return trace_scene_stream_next(&s->st, rec) ? 1 : 0;
	int r = trace_reader_next(s->trace, rec, s->err, s->errlen);
	if (r < 0)
		s->failed = true;
	return r;
}

/* Filters one request into the image; returns its plan, NULL on failure. */
static const struct tmu_plan *sim_pixel(struct sim *s, const struct trace_record *rec)
{
	struct sim_result *res = s->res;
	struct tmu_request req = { .s = rec->s, .t = rec->t, .dsdx = rec->dsdx, .dtdx = rec->dtdx,
				   .dsdy = rec->dsdy, .dtdy = rec->dtdy, .frame = rec->frame };
	float rgba[4];
	if (tmu_unit_sample(s->unit, &req, rgba) < 0) {
		snprintf(s->err, s->errlen, "out of memory planning pixel (%u, %u)", rec->x, rec->y);
		return NULL;
	}
	size_t pi = (size_t)rec->y * res->width + rec->x;
	uint8_t *px = res->image + 3 * pi;
	for (int c = 0; c < 3; c++)
		px[c] = s->srgb ? tmu_srgb_encode8(rgba[c]) : tmu_unorm_encode8(rgba[c]);
	const struct tmu_plan *plan = tmu_unit_last_plan(s->unit);
	res->mask[pi] = 1;
	struct tmu_footprint fp;
	tmu_footprint_from_derivs(rec->dsdx, rec->dtdx, rec->dsdy, rec->dtdy, s->tex->width,
				  s->tex->height, &fp);
	res->hi_mask[pi] = fp.r_major > 16.0 * fp.r_minor;
	res->work[pi] = (uint32_t)tmu_cost_ops(plan->n_bilinear, plan->n_point);
	res->covered_pixels++;
	return plan;
}

static void quad_op(void *ctx, unsigned lane, uint32_t op)
{
	struct sim *s = ctx;
	struct qbuf *q = &s->qb[s->flush_tmu];
	const struct tmu_pipe_op *o = &q->ops[lane][op];
	struct mem_op_result r;
	if (s->mem.decoded)
		mem_hier_op_fill(s->mem.hier, s->flush_tmu, o->addr, o->fill, o->count,
				 s->mem.layout.elem_bytes, s->mem.fill_layout.elem_bytes, &r);
	else
		mem_hier_op_fill(s->mem.hier, s->flush_tmu, o->addr, NULL, o->count,
				 s->mem.layout.elem_bytes, 0, &r);
	q->misses[lane] += r.l1_misses;
	q->accesses[lane] += r.l1_accesses;
}

/* Issues a unit's buffered quad in the sequencer's lane order. Returns 0,
 * or -1 with a reason. */
static int quad_flush(struct sim *s, unsigned tmu)
{
	struct qbuf *q = &s->qb[tmu];
	if (!q->n)
		return 0;
	struct tmu_pipe_pixel px[4];
	for (unsigned l = 0; l < q->n; l++) {
		px[l] = (struct tmu_pipe_pixel){ q->pixel[l], q->n_ops[l], q->ops[l], NULL, 0 };
		q->misses[l] = q->accesses[l] = 0;
	}
	s->flush_tmu = tmu;
	/* a quad's traffic counts in the frame of its first pixel */
	if (mem_hier_begin_frame(s->mem.hier, q->frame[0]) < 0) {
		snprintf(s->err, s->errlen, "out of memory for the frame records");
		return -1;
	}
	uint32_t bops = s->cfg->timing.pipe.bilinear_ops_per_clock;
	bool point = false;
	uint32_t most = 0;
	for (unsigned l = 0; l < q->n; l++) {
		point |= q->point[l];
		most = q->n_ops[l] > most ? q->n_ops[l] : most;
	}
	if (!point && bops >= 4 && bops % 4 == 0) {
		/* only bilinear ops: each lane issues bops / 4 of them a cycle,
		 * lane by lane (tmu_pipe_quad_order's order, without the calls) */
		uint32_t k = bops / 4, eb = s->mem.layout.elem_bytes;
		struct mem_hier *h = s->mem.hier;
		for (uint32_t c = 0; c < most; c += k)
			for (unsigned l = 0; l < q->n; l++)
				for (uint32_t i = c; i < c + k && i < q->n_ops[l]; i++) {
					if (s->mem.decoded) {
						quad_op(s, l, i);
						continue;
					}
					struct mem_op_result r;
					mem_hier_op_fill(h, tmu, q->ops[l][i].addr, NULL, 4, eb, 0, &r);
					q->misses[l] += r.l1_misses;
					q->accesses[l] += r.l1_accesses;
				}
	} else {
		tmu_pipe_quad_order(px, q->n, bops, quad_op, s);
	}
	for (unsigned l = 0; l < q->n; l++) {
		s->res->misses[q->pixel[l]] = q->misses[l];
		tmu_hist_add(&s->res->mem.hist_l1_misses, q->misses[l]);
		tmu_hist_add(&s->res->mem.hist_l1_accesses, q->accesses[l]);
	}
	q->n = 0;
	return 0;
}

static int run_functional(struct sim *s)
{
	struct trace_record rec;
	struct sim_mem *m = &s->mem;
	bool quad = s->cfg->memory.issue == SIM_ISSUE_QUAD;
	int got;
	while ((got = sim_next(s, &rec)) > 0) {
		const struct tmu_plan *plan = sim_pixel(s, &rec);
		if (!plan)
			return -1;
		if (!m->hier)
			continue;
		unsigned tmu = sim_mem_tmu(m, rec.x, rec.y, s->res->mem.cfg.n_tmus);
		size_t pi = (size_t)rec.y * s->res->width + rec.x;
		if (quad) {
			struct qbuf *q = &s->qb[tmu];
			unsigned l = q->n;
			int64_t n = tmu_mem_plan_ops(plan, &m->sep, m->decoded ? &m->fill_sep : NULL,
						     &q->ops[l], &q->cap[l]);
			if (n < 0) {
				snprintf(s->err, s->errlen, "out of memory for the ops of pixel (%u, %u)",
					 rec.x, rec.y);
				return -1;
			}
			q->n_ops[l] = (uint32_t)n;
			q->point[l] = plan->n_point > 0;
			q->pixel[l] = (uint32_t)pi;
			q->frame[l] = rec.frame;
			if (++q->n == 4 && quad_flush(s, tmu) < 0)
				return -1;
			continue;
		}
		struct mem_op_result acc = { 0 };
		if (mem_hier_begin_frame(m->hier, rec.frame) < 0 ||
		    tmu_mem_issue_fill(plan, &m->sep, m->layout.elem_bytes, m->decoded ? &m->fill_sep : NULL,
				       m->fill_layout.elem_bytes, m->hier, tmu, &acc) < 0) {
			snprintf(s->err, s->errlen, "memory model failed at pixel (%u, %u)", rec.x, rec.y);
			return -1;
		}
		s->res->misses[pi] = acc.l1_misses;
		tmu_hist_add(&s->res->mem.hist_l1_misses, acc.l1_misses);
		tmu_hist_add(&s->res->mem.hist_l1_accesses, acc.l1_accesses);
	}
	if (got < 0)
		return -1;
	if (m->hier && quad)
		for (unsigned t = 0; t < s->res->mem.cfg.n_tmus; t++)
			if (quad_flush(s, t) < 0)
				return -1;
	return 0;
}

static int rq_push(struct rqueue *q, const struct trace_record *r)
{
	if (q->n == q->cap) {
		size_t ncap = q->cap ? 2 * q->cap : 256;
		struct trace_record *n = tmusim_malloc(ncap * sizeof(*n));
		if (!n)
			return -1;
		for (size_t i = 0; i < q->n; i++)
			n[i] = q->r[(q->head + i) % q->cap];
		tmusim_free(q->r);
		q->r = n;
		q->cap = ncap;
		q->head = 0;
	}
	q->r[(q->head + q->n) % q->cap] = *r;
	q->n++;
	return 0;
}

/* The pipeline's source: the next request of unit tmu, filtered. */
static int timed_source(void *ctx, unsigned tmu, struct tmu_pipe_pixel *px)
{
	struct sim *s = ctx;
	struct trace_record rec;
	struct rqueue *q = &s->q[tmu];
	if (q->n) {
		rec = q->r[q->head];
		q->head = (q->head + 1) % q->cap;
		q->n--;
	} else {
		for (;;) {
			int got = sim_next(s, &rec);
			if (got <= 0)
				return got;
			unsigned t = sim_mem_tmu(&s->mem, rec.x, rec.y, s->res->mem.cfg.n_tmus);
			if (t == tmu)
				break;
			if (rq_push(&s->q[t], &rec) < 0) {
				snprintf(s->err, s->errlen, "out of memory queueing requests");
				return -1;
			}
		}
	}
	const struct tmu_plan *plan = sim_pixel(s, &rec);
	if (!plan)
		return -1;
	if (mem_hier_begin_frame(s->mem.hier, rec.frame) < 0) {
		snprintf(s->err, s->errlen, "out of memory for the frame records");
		return -1;
	}
	int64_t n = tmu_mem_plan_ops(plan, &s->mem.sep, s->mem.decoded ? &s->mem.fill_sep : NULL,
				     &px->buf, &px->buf_cap);
	if (n < 0) {
		snprintf(s->err, s->errlen, "out of memory for the ops of pixel (%u, %u)", rec.x, rec.y);
		return -1;
	}
	px->id = (uint32_t)((size_t)rec.y * s->res->width + rec.x);
	px->n_ops = (uint32_t)n;
	px->ops = px->buf;
	return 1;
}

static void timed_retire(void *ctx, uint32_t id, uint32_t accesses, uint32_t misses,
			 uint64_t setup, uint64_t done)
{
	struct sim *s = ctx;
	s->res->misses[id] = misses;
	if (s->res->latency)
		s->res->latency[id] = (uint32_t)(done - setup > UINT32_MAX ? UINT32_MAX : done - setup);
	tmu_hist_add(&s->res->mem.hist_l1_misses, misses);
	tmu_hist_add(&s->res->mem.hist_l1_accesses, accesses);
	tmu_hist_add(&s->res->timing.hist_pixel_latency, done - setup);
}

static int run_timed(struct sim *s, bool perfect)
{
	struct tmu_pipe_config pc;
	sim_config_pipe(s->cfg, &pc);
	pc.perfect_memory = perfect;
	pc.fill_bytes = s->mem.decoded ? s->mem.fill_layout.elem_bytes : 0;
	s->res->timing.enabled = true;
	s->res->timing.perfect_memory = perfect;
	char why[600];
	if (tmu_timed_run(&pc, s->mem.hier, s->mem.layout.elem_bytes, timed_source, timed_retire, s,
			  &s->res->timing.r, why, sizeof(why)) < 0) {
		/* a source failure has already written s->err */
		if (strstr(why, "the cycle limit"))
			snprintf(s->err, s->errlen, "timing.max_mcycles: stopped after %u million cycles "
				 "(raise timing.max_mcycles, or 0 for no limit)",
				 (unsigned)(s->cfg->timing.pipe.max_cycles / 1000000u));
		else if (!strstr(why, "source error") || !s->err[0])
			snprintf(s->err, s->errlen, "%s", why);
		return -1;
	}
	return 0;
}

int sim_run_opts(const struct sim_config *cfg, const struct tmu_sampler_config *smp,
		     const struct tmu_texture *tex, const struct sim_opts *opts,
		     struct sim_result *res, char *err, size_t errlen)
{
	memset(res, 0, sizeof(*res));
	/* a configuration filled in by code is checked like a parsed one */
	if (sim_config_check(cfg, err, errlen) < 0)
		return -1;
	if (!smp)
		smp = &cfg->sampler;
	uint32_t w = cfg->scene.width, h = cfg->scene.height;
	struct sim s = { .cfg = cfg, .tex = tex, .res = res, .err = err, .errlen = errlen,
			 .stop = opts ? opts->stop : NULL, .stop_ctx = opts ? opts->stop_ctx : NULL };
	err[0] = '\0';
	s.unit = tmu_unit_create(smp, tex, err, errlen);
	if (!s.unit)
		return -1;
	if (sim_mem_open(&s.mem, cfg, tex, opts, res, err, errlen) < 0) {
		sim_mem_free(&s.mem);
		tmu_unit_destroy(s.unit);
		return -1;
	}
	bool timed = s.mem.hier && cfg->timing.mode == SIM_MODE_TIMED;
	tmu_sampler_label(smp, res->filter_label, sizeof(res->filter_label));
	res->width = w;
	res->height = h;
	res->screen_pixels = (uint64_t)w * h;
	res->core_ghz = cfg->timing.pipe.core_ghz;
	res->image = tmusim_malloc((size_t)w * h * 3);
	res->mask = tmusim_calloc((size_t)w * h, 1);
	res->hi_mask = tmusim_calloc((size_t)w * h, 1);
	res->work = tmusim_calloc((size_t)w * h, sizeof(uint32_t));
	if (timed)
		res->latency = tmusim_calloc((size_t)w * h, sizeof(uint32_t));
	if (s.mem.hier) {
		res->misses = tmusim_calloc((size_t)w * h, sizeof(uint32_t));
		s.qb = tmusim_calloc(res->mem.cfg.n_tmus, sizeof(*s.qb));
		s.q = tmusim_calloc(res->mem.cfg.n_tmus, sizeof(*s.q));
	}
	int rc = -1;
	if (!res->image || !res->mask || !res->hi_mask || !res->work ||
	    (s.mem.hier && (!res->misses || !s.qb || !s.q)) || (timed && !res->latency)) {
		snprintf(err, errlen, "out of memory for a %ux%u image", w, h);
		goto out;
	}
	for (uint32_t y = 0; y < h; y++) {
		if (s.stop && s.stop(s.stop_ctx)) {
			snprintf(err, errlen, "interrupted");
			goto out;
		}
		for (size_t i = (size_t)y * w; i < (size_t)(y + 1) * w; i++)
			memcpy(res->image + 3 * i, trace_scene_sky_rgb, 3);
	}
	s.srgb = tmu_format_is_srgb(tex->format);
	trace_scene_stream_start(&s.st, &cfg->scene, &cfg->raster, tex->width, tex->height);
	if (opts && opts->trace_path) {
		struct trace_header th;
		s.trace = trace_reader_open(opts->trace_path, &th, err, errlen);
		if (!s.trace)
			goto out;
		if (th.width != w || th.height != h) {
			snprintf(err, errlen, "%s: screen %ux%u but the run is %ux%u", opts->trace_path,
				 th.width, th.height, w, h);
			goto out;
		}
	}
	if ((timed ? run_timed(&s, opts && opts->perfect_memory) : run_functional(&s)) < 0)
		goto out;
	res->tmu = *tmu_unit_stats(s.unit);
	snprintf(res->texture.source, sizeof(res->texture.source), "%s", cfg->texture.source);
	res->texture.format = tex->format;
	res->texture.compression = tex->compression;
	res->trace_path = opts ? opts->trace_path : NULL;
	res->texture.width = tex->width;
	res->texture.height = tex->height;
	res->texture.levels = tex->levels;
	rc = sim_mem_close(&s.mem, res, err, errlen);
out:
	trace_reader_close(s.trace);
	tmu_unit_destroy(s.unit);
	sim_mem_free(&s.mem);
	if (s.qb)
		for (unsigned t = 0; t < res->mem.cfg.n_tmus; t++)
			for (int l = 0; l < 4; l++)
				tmusim_free(s.qb[t].ops[l]);
	if (s.q)
		for (unsigned t = 0; t < res->mem.cfg.n_tmus; t++)
			tmusim_free(s.q[t].r);
	tmusim_free(s.qb);
	tmusim_free(s.q);
	if (rc < 0)
		sim_result_free(res);
	return rc;
}

void sim_result_free(struct sim_result *res)
{
	tmusim_free(res->image);
	tmusim_free(res->mask);
	tmusim_free(res->hi_mask);
	tmusim_free(res->work);
	tmusim_free(res->misses);
	tmusim_free(res->latency);
	res->latency = NULL;
	tmusim_free(res->mem.frames);
	res->mem.frames = NULL;
	res->mem.n_frames = 0;
	res->misses = NULL;
	res->image = NULL;
	res->mask = NULL;
	res->hi_mask = NULL;
	res->work = NULL;
}

int sim_quality(struct sim_result *res, const struct sim_result *ref, bool (*stop)(void *ctx),
		void *stop_ctx, char *err, size_t errlen)
{
	/* NaN (reports: n/a, JSON: null) where a figure cannot be computed: a
	 * subset without pixels, or no SSIM window inside the image over a
	 * pixel of the subset (the library's value below -1) */
	struct sim_quality_result *q = &res->quality;
	q->valid = true;
	uint64_t n = 0, hi = 0;
	for (size_t i = 0; i < (size_t)res->width * res->height; i++) {
		n += ref->mask[i];
		hi += ref->hi_mask[i];
	}
	q->mse = q->psnr_db = q->ssim = NAN;
	if (n) {
		q->mse = tmu_quality_mse(res->image, ref->image, ref->mask, res->width, res->height);
		q->psnr_db = tmu_quality_psnr(q->mse);
		q->ssim = tmu_quality_ssim_stop(res->image, ref->image, ref->mask, res->width,
						res->height, stop, stop_ctx);
		if (q->ssim == -4)
			goto oom;
		q->ssim = q->ssim >= -1 ? q->ssim : NAN;
	}
	q->hi_pixels = hi;
	q->hi_mse = q->hi_psnr_db = q->hi_ssim = NAN;
	if (hi) {
		q->hi_mse = tmu_quality_mse(res->image, ref->image, ref->hi_mask, res->width, res->height);
		q->hi_psnr_db = tmu_quality_psnr(q->hi_mse);
		q->hi_ssim = tmu_quality_ssim_stop(res->image, ref->image, ref->hi_mask, res->width,
						   res->height, stop, stop_ctx);
		if (q->hi_ssim == -4)
			goto oom;
		q->hi_ssim = q->hi_ssim >= -1 ? q->hi_ssim : NAN;
	}
	if (stop && stop(stop_ctx)) {
		snprintf(err, errlen, "interrupted");
		return -1;
	}
	return 0;
oom:
	snprintf(err, errlen, "out of memory for the SSIM window sums of a %ux%u screen",
		 res->width, res->height);
	return -1;
}

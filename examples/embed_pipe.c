/*
 * embed_pipe.c — the texture unit embedded in a host simulator's loop.
 *
 * The host builds a texture (a procedural checker) and a sampler, turns each
 * request of a small screen (a 16x16 rotated quad scene) into the ops the
 * pipeline times (tmu_unit plans the taps, tmu_mem_plan_ops gives their
 * element addresses), and creates the timed pipeline with its OWN memory
 * behind the port: a toy memory that answers every request a fixed number of
 * cycles later and holds a few requests in flight. It then steps the
 * pipeline cycle by cycle, pushing a 2x2 quad whenever the pipeline takes
 * one, until every pixel retired, and prints the cycles and a checksum.
 *
 * usage: embed_pipe [latency [in_flight]]   (defaults 40 and 4)
 * Exit status 0 when every request retired and every request sent to the
 * toy memory was answered; 1 otherwise.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tmusim.h>

enum { W = 16, H = 16, MAX_FLIGHT = 64 };

/* The host's memory: a fixed latency, at most `cap` requests in flight,
 * answered in order. */
struct toy_mem {
	uint64_t latency;
	unsigned cap, head, n;
	struct tmu_mem_resp q[MAX_FLIGHT];
	uint64_t sent, answered, bytes, refused;
};

static bool toy_can_accept(void *ctx, uint64_t addr, uint64_t now)
{
	struct toy_mem *m = ctx;
	(void)addr;
	(void)now;
	if (m->n < m->cap)
		return true;
	m->refused++;
	return false;
}

static int toy_send(void *ctx, const struct tmu_mem_req *req, uint64_t now)
{
	struct toy_mem *m = ctx;
	if (m->n == m->cap)
		return -1;   /* the pipeline asked can_accept first: cannot happen */
	m->q[(m->head + m->n++) % MAX_FLIGHT] = (struct tmu_mem_resp){ req->tag, now + m->latency };
	m->sent++;
	m->bytes += req->size;
	return 0;
}

static int toy_tick(void *ctx, uint64_t now)
{
	(void)ctx;
	(void)now;
	return 0;   /* nothing to advance: the answer times are fixed at send */
}

static bool toy_pop(void *ctx, uint64_t now, struct tmu_mem_resp *out)
{
	struct toy_mem *m = ctx;
	if (!m->n || m->q[m->head].cycle > now)
		return false;
	*out = m->q[m->head];
	m->head = (m->head + 1) % MAX_FLIGHT;
	m->n--;
	m->answered++;
	return true;
}

static uint64_t toy_next_event(void *ctx, uint64_t now)
{
	struct toy_mem *m = ctx;
	if (!m->n)
		return UINT64_MAX;
	return m->q[m->head].cycle > now ? m->q[m->head].cycle : now + 1;
}

/* What the host learns as pixels retire. */
struct host {
	uint32_t retired;
	uint64_t latency_sum;
};

static void on_retire(void *ctx, uint32_t id, uint32_t l1_accesses, uint32_t l1_misses,
		      uint64_t setup_cycle, uint64_t done_cycle)
{
	struct host *h = ctx;
	(void)id;
	(void)l1_accesses;
	(void)l1_misses;
	h->retired++;
	h->latency_sum += done_cycle - setup_cycle;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
	const unsigned char *b = p;
	for (size_t i = 0; i < n; i++)
		h = (h ^ b[i]) * 0x100000001b3ull;
	return h;
}

int main(int argc, char **argv)
{
	char err[512];
	int rc = 1;
	struct toy_mem mem = { .latency = argc > 1 ? strtoull(argv[1], NULL, 10) : 40,
			       .cap = argc > 2 ? (unsigned)atoi(argv[2]) : 4 };
	if (mem.cap < 1 || mem.cap > MAX_FLIGHT) {
		fprintf(stderr, "embed_pipe: in_flight must be 1..%d\n", MAX_FLIGHT);
		return 1;
	}
	struct tmu_texture *tex = NULL;
	struct tmu_unit *unit = NULL;
	struct mem_hier *hier = NULL;
	struct tmu_pipe *pipe = NULL;
	struct mem_layout layout;
	struct mem_layout_sep sep = { 0 };
	struct tmu_pipe_op *ops[4] = { NULL };
	uint32_t cap[4] = { 0 };

	/* the texture unit's functional side: texture, sampler, memory layout */
	tex = tmu_procedural_create("checker:8", 64, TMU_FORMAT_RGBA8_SRGB, err, sizeof(err));
	struct tmu_sampler_config smp;
	tmu_sampler_config_default(&smp);
	if (!tex || tmu_sampler_apply_spec(&smp, "trilinear", err, sizeof(err)) < 0 ||
	    !(unit = tmu_unit_create(&smp, tex, err, sizeof(err))))
		goto out;
	struct mem_layout_config lc = mem_layout_config_default();
	if (tmu_mem_layout(&layout, &lc, tex, false, err, sizeof(err)) < 0 ||
	    mem_layout_sep_init(&sep, &layout, err, sizeof(err)) < 0)
		goto out;
	struct mem_hier_config hc = mem_hier_config_default();   /* one unit's L1 (and an L2 the
	                                                            toy memory replaces) */
	if (!(hier = mem_hier_create(&hc, err, sizeof(err))))
		goto out;

	/* the timed pipeline on the host's memory port, requests pushed */
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	struct tmu_mem_port port = { &mem, toy_can_accept, toy_send, toy_tick, toy_pop,
				     toy_next_event };
	struct host host = { 0 };
	struct tmu_pipe_io io = tmu_pipe_io_default();
	io.hier = hier;
	io.elem_bytes = layout.elem_bytes;
	io.port = &port;
	io.on_retire = on_retire;
	io.ctx = &host;
	if (!(pipe = tmu_pipe_create(&pc, &io, err, sizeof(err))))
		goto out;

	struct trace_scene_config sc;
	trace_scene_config_default(&sc);
	sc.name = TRACE_SCENE_QUAD;
	sc.width = W;
	sc.height = H;
	sc.zoom = 1.5;
	sc.rotate_deg = 30;
	uint64_t sum = 0xcbf29ce484222325ull;
	unsigned next_quad = 0, n_quads = (W / 2) * (H / 2);
	bool have = false;
	struct tmu_pipe_pixel px[4];
	uint32_t requests = 0;
	/* the host loop: one iteration per cycle */
	while (!tmu_pipe_done(pipe)) {
		if (!have && next_quad < n_quads) {
			/* the next 2x2 quad: filter its pixels, plan their ops */
			uint32_t qx = 2 * (next_quad % (W / 2)), qy = 2 * (next_quad / (W / 2));
			for (unsigned l = 0; l < 4; l++) {
				uint32_t x = qx + (l & 1), y = qy + (l >> 1);
				struct trace_record rec;
				if (!trace_scene_eval(&sc, tex->width, tex->height, x, y, &rec)) {
					snprintf(err, sizeof(err), "pixel (%u, %u) not covered", x, y);
					goto out;
				}
				struct tmu_request req = { .s = rec.s, .t = rec.t, .dsdx = rec.dsdx,
							   .dtdx = rec.dtdx, .dsdy = rec.dsdy,
							   .dtdy = rec.dtdy };
				float rgba[4];
				if (tmu_unit_sample(unit, &req, rgba) < 0) {
					snprintf(err, sizeof(err), "out of memory");
					goto out;
				}
				uint8_t c[3] = { tmu_srgb_encode8(rgba[0]), tmu_srgb_encode8(rgba[1]),
						 tmu_srgb_encode8(rgba[2]) };
				sum = fnv(sum, c, 3);
				int64_t n = tmu_mem_plan_ops(tmu_unit_last_plan(unit), &sep, NULL, &ops[l],
							     &cap[l]);
				if (n < 0) {
					snprintf(err, sizeof(err), "out of memory");
					goto out;
				}
				px[l] = (struct tmu_pipe_pixel){ y * W + x, (uint32_t)n, ops[l], NULL, 0 };
			}
			have = true;
			next_quad++;
		}
		if (have && tmu_pipe_can_push(pipe, 0)) {
			if (tmu_pipe_push_quad(pipe, 0, px, 4) < 0) {
				snprintf(err, sizeof(err), "push refused");
				goto out;
			}
			requests += 4;
			have = false;
			if (next_quad == n_quads)
				tmu_pipe_end_input(pipe);
		}
		/* ... the host's own components would step here ... */
		if (tmu_pipe_step(pipe) < 0) {
			snprintf(err, sizeof(err), "%s", tmu_pipe_error(pipe));
			goto out;
		}
	}
	struct tmu_timed_result r;
	tmu_pipe_result(pipe, &r);
	sum = fnv(sum, &r.cycles, sizeof(r.cycles));
	printf("embed_pipe: %u requests, %llu cycles (%llu idle), %llu ops, %llu L1 misses\n",
	       requests, (unsigned long long)r.cycles, (unsigned long long)r.skipped_cycles,
	       (unsigned long long)r.pipe.ops, (unsigned long long)r.pipe.l1_misses);
	printf("embed_pipe: toy memory (latency %llu, %u in flight): %llu sent, %llu answered, "
	       "%llu bytes, %llu refusals\n",
	       (unsigned long long)mem.latency, mem.cap, (unsigned long long)mem.sent,
	       (unsigned long long)mem.answered, (unsigned long long)mem.bytes,
	       (unsigned long long)mem.refused);
	printf("embed_pipe: mean pixel latency %.2f cycles, checksum %016llx\n",
	       host.retired ? (double)host.latency_sum / host.retired : 0.0, (unsigned long long)sum);
	if (host.retired != requests || r.pipe.pixels != requests || mem.sent != mem.answered ||
	    mem.sent != tmu_pipe_port_sent(pipe) || mem.n != 0) {
		snprintf(err, sizeof(err), "conservation broken: %u of %u retired, %llu sent, %llu answered",
			 host.retired, requests, (unsigned long long)mem.sent,
			 (unsigned long long)mem.answered);
		goto out;
	}
	rc = 0;
out:
	if (rc)
		fprintf(stderr, "embed_pipe: %s\n", err);
	tmu_pipe_destroy(pipe);
	for (unsigned l = 0; l < 4; l++)
		tmusim_free(ops[l]);   /* grown by tmu_mem_plan_ops through the library's allocator */
	mem_layout_sep_free(&sep);
	mem_hier_destroy(hier);
	tmu_unit_destroy(unit);
	tmu_texture_destroy(tex);
	return rc;
}

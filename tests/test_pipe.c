/* test_pipe.c — the steppable timed pipeline (tmu_pipe_create ...): stepping
 * equals tmu_timed_run, the memory port with a host's toy memory, pushed
 * input, the per-op event trace, the op pool's bound, the API's errors. */
#include <stdlib.h>
#include <string.h>

#include "mem_hier.h"
#include "tmu_pipe.h"
#include "test.h"

/* A hand-made stream: pixel i has 1 + (i * 7) % 5 bilinear ops, every
 * third one a point op; addresses walk `stride` bytes an op, wrapping in
 * `span` bytes, so lines are missed, hit and hit again while in flight. */
struct stream {
	uint32_t pixels, next;
	uint64_t stride, span;
	struct tmu_pipe_op buf[8];
};

static uint32_t make_pixel(struct stream *s, uint32_t i, struct tmu_pipe_op *buf)
{
	uint32_t n = 1 + (i * 7) % 5;
	for (uint32_t k = 0; k < n; k++) {
		uint64_t a = (s->stride * (i * 5 + k)) % s->span;
		buf[k].count = (i + k) % 3 == 2 ? 1 : 4;
		for (int j = 0; j < 4; j++)
			buf[k].addr[j] = a + 4 * (uint64_t)j;
	}
	return n;
}

static int stream_src(void *ctx, unsigned tmu, struct tmu_pipe_pixel *px)
{
	struct stream *s = ctx;
	(void)tmu;
	if (s->next == s->pixels)
		return 0;
	px->id = s->next;
	px->n_ops = make_pixel(s, s->next, s->buf);
	px->ops = s->buf;
	s->next++;
	return 1;
}

static struct mem_hier *hier(void)
{
	char msg[300];
	struct mem_hier_config hc = mem_hier_config_default();
	return mem_hier_create(&hc, msg, sizeof(msg));
}

static struct tmu_pipe *make(const struct tmu_pipe_config *pc, struct mem_hier *h,
			     struct stream *s, const struct tmu_mem_port *port)
{
	char msg[300];
	struct tmu_pipe_io io = tmu_pipe_io_default();
	io.hier = h;
	io.elem_bytes = 4;
	io.source = s ? stream_src : NULL;
	io.ctx = s;
	io.port = port;
	struct tmu_pipe *p = tmu_pipe_create(pc, &io, msg, sizeof(msg));
	if (!p)
		fprintf(stderr, "  %s\n", msg);
	return p;
}

TEST(pipe_stepping_equals_timed_run)
{
	char msg[300];
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	pc.warp_pixels = 8;
	for (int blocking = 0; blocking < 2; blocking++) {
		pc.miss_path = blocking ? TMU_MISS_BLOCKING : TMU_MISS_PREFETCH;
		struct stream s = { .pixels = 203, .stride = 96, .span = 1 << 15 };
		struct tmu_timed_result ref, got;
		struct mem_hier *h = hier();
		CHECK(tmu_timed_run(&pc, h, 4, stream_src, NULL, &s, &ref, msg, sizeof(msg)) == 0);
		mem_hier_destroy(h);
		CHECK(ref.skipped_cycles > 0);   /* the run has idle cycles to skip */
		/* cycle by cycle; then in chunks of 7; then event to event */
		for (int how = 0; how < 3; how++) {
			s.next = 0;
			h = hier();
			struct tmu_pipe *p = make(&pc, h, &s, NULL);
			if (!CHECK(p)) {
				mem_hier_destroy(h);
				continue;
			}
			uint64_t steps = 0;
			bool ok = true;
			while (!tmu_pipe_done(p) && ok) {
				uint64_t now = tmu_pipe_now(p), ev = tmu_pipe_next_event(p);
				ok &= ev >= now && ev != UINT64_MAX;
				if (how == 0)
					ok &= tmu_pipe_step(p) == 0;
				else if (how == 1)
					ok &= tmu_pipe_run_until(p, now + 7) == 0;
				else
					ok &= tmu_pipe_run_until(p, ev > now ? ev : now + 1) == 0;
				steps++;
			}
			CHECK(ok);
			CHECK_EQ(tmu_pipe_next_event(p), UINT64_MAX);
			tmu_pipe_result(p, &got);
			CHECK_EQ(got.cycles, ref.cycles);
			CHECK_EQ(got.skipped_cycles, ref.skipped_cycles);
			CHECK(memcmp(&got, &ref, sizeof(got)) == 0);
			if (how == 0)
				CHECK_EQ(steps, ref.cycles);
			if (how == 2)   /* event to event: only the simulated cycles */
				CHECK(steps <= 2 * (ref.cycles - ref.skipped_cycles));
			CHECK_EQ(tmu_pipe_port_sent(p), tmu_pipe_port_answered(p));
			CHECK(tmu_pipe_step(p) == 0 && tmu_pipe_now(p) == ref.cycles);   /* done: no-op */
			tmu_pipe_destroy(p);
			mem_hier_destroy(h);
		}
	}
}

/* The host's toy memory: a fixed latency, at most cap requests in flight. */
struct toy {
	uint64_t latency;
	uint32_t cap, head, n;
	struct tmu_mem_resp q[8192];
	uint64_t sent, answered, ticks;
	bool bad_tag;      /* answer with a tag nobody sent */
};

static bool toy_can_accept(void *ctx, uint64_t addr, uint64_t now)
{
	struct toy *t = ctx;
	(void)addr;
	(void)now;
	return t->n < t->cap;
}

static int toy_send(void *ctx, const struct tmu_mem_req *r, uint64_t now)
{
	struct toy *t = ctx;
	if (t->n == t->cap)
		return -1;
	t->q[(t->head + t->n++) % 8192] =
		(struct tmu_mem_resp){ t->bad_tag ? r->tag + 12345 : r->tag, now + t->latency };
	t->sent++;
	return 0;
}

static int toy_tick(void *ctx, uint64_t now)
{
	(void)now;
	((struct toy *)ctx)->ticks++;
	return 0;
}

static bool toy_pop(void *ctx, uint64_t now, struct tmu_mem_resp *out)
{
	struct toy *t = ctx;
	if (!t->n || t->q[t->head].cycle > now)
		return false;
	*out = t->q[t->head];
	t->head = (t->head + 1) % 8192;
	t->n--;
	t->answered++;
	return true;
}

static uint64_t toy_next(void *ctx, uint64_t now)
{
	struct toy *t = ctx;
	if (!t->n)
		return UINT64_MAX;
	return t->q[t->head].cycle > now ? t->q[t->head].cycle : now + 1;
}

struct retired {
	uint32_t n;
	uint8_t seen[1024];
	bool twice;
};

static void count_retire(void *ctx, uint32_t id, uint32_t acc, uint32_t miss, uint64_t setup,
			 uint64_t done)
{
	struct retired *r = ctx;
	(void)acc;
	(void)miss;
	(void)setup;
	(void)done;
	r->twice |= r->seen[id % 1024]++ != 0;
	r->n++;
}

/* The host loop: push quads of the stream when the pipeline takes them,
 * step cycle by cycle. Returns the cycles, 0 on failure. */
static uint64_t host_loop(const struct tmu_pipe_config *pc, struct toy *toy, bool next_event,
			  struct stream *s, struct retired *ret)
{
	char msg[300];
	struct mem_hier *h = hier();
	struct tmu_mem_port port = { toy, toy_can_accept, toy_send, toy_tick, toy_pop,
				     next_event ? toy_next : NULL };
	struct tmu_pipe_io io = tmu_pipe_io_default();
	io.hier = h;
	io.elem_bytes = 4;
	io.port = &port;
	io.on_retire = count_retire;
	io.ctx = ret;
	struct tmu_pipe *p = tmu_pipe_create(pc, &io, msg, sizeof(msg));
	uint64_t cycles = 0;
	if (!CHECK(p)) {
		mem_hier_destroy(h);
		return 0;
	}
	struct tmu_pipe_op ops[4][8];
	memset(ops, 0, sizeof(ops));   /* elem_bytes, fill_bytes 0: the pipeline's */
	struct tmu_pipe_pixel px[4];
	s->next = 0;
	bool ok = true;
	while (!tmu_pipe_done(p) && ok) {
		if (s->next < s->pixels && tmu_pipe_can_push(p, 0)) {
			unsigned n = 0;
			for (; n < 4 && s->next < s->pixels; n++, s->next++)
				px[n] = (struct tmu_pipe_pixel){ s->next, make_pixel(s, s->next, ops[n]),
								 ops[n], NULL, 0 };
			ok &= tmu_pipe_push_quad(p, 0, px, n) == 0;
			if (s->next == s->pixels)
				tmu_pipe_end_input(p);
		}
		ok &= tmu_pipe_step(p) == 0;
	}
	if (!CHECK(ok))
		fprintf(stderr, "  %s\n", tmu_pipe_error(p));
	struct tmu_timed_result r;
	tmu_pipe_result(p, &r);
	if (ok)
		cycles = r.cycles;
	CHECK_EQ(r.pipe.pixels, s->pixels);
	CHECK_EQ(tmu_pipe_port_sent(p), toy->sent);
	CHECK_EQ(tmu_pipe_port_answered(p), toy->answered);
	tmu_pipe_destroy(p);
	mem_hier_destroy(h);
	return cycles;
}

TEST(pipe_toy_port_conserves_and_zero_latency_is_perfect_memory)
{
	char msg[300];
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	pc.warp_pixels = 8;
	/* a miss path that never holds the tag stage back */
	pc.misses_per_clock = 64;
	pc.request_fifo = 4096;
	pc.reorder_buffer = 4096;
	struct stream s = { .pixels = 301, .stride = 96, .span = 1 << 15 };
	struct tmu_pipe_config perfect = pc;
	perfect.perfect_memory = true;
	struct tmu_timed_result ref;
	struct mem_hier *h = hier();
	CHECK(tmu_timed_run(&perfect, h, 4, stream_src, NULL, &s, &ref, msg, sizeof(msg)) == 0);
	mem_hier_destroy(h);
	CHECK(ref.pipe.l1_misses > 50);
	/* a miss found at the tag check (cycle t) is sent at t + 1; an answer
	 * for cycle t + 1 + N is popped then (N = 0: at t + 2); the op's data
	 * is due at t + l1_hit_latency anyway, so any N <= l1_hit_latency - 1
	 * gives the perfect memory's cycles exactly */
	uint64_t lat[] = { 0, pc.l1_hit_latency - 1, pc.l1_hit_latency + 5 };
	for (unsigned i = 0; i < 3; i++) {
		for (int ne = 0; ne < 2; ne++) {
			struct toy *t = calloc(1, sizeof(*t));
			struct retired *ret = calloc(1, sizeof(*ret));
			if (!CHECK(t && ret)) {
				free(t);
				free(ret);
				return;
			}
			t->latency = lat[i];
			t->cap = 8192;
			uint64_t c = host_loop(&pc, t, ne, &s, ret);
			/* conservation: every request retired once, every send answered */
			CHECK_EQ(ret->n, s.pixels);
			CHECK(!ret->twice);
			CHECK(t->sent > 0 && t->sent == t->answered && t->n == 0);
			if (i < 2)
				CHECK_EQ(c, ref.cycles);
			else
				CHECK(c > ref.cycles);
			if (!ne)   /* no next_event: every cycle simulated, the port ticked each */
				CHECK_EQ(t->ticks, c);
			else
				CHECK(t->ticks < c || lat[i] == 0);
			free(t);
			free(ret);
		}
	}
	/* a narrow toy memory (one request in flight, long latency): back-pressure
	 * through can_accept, still everything answered and retired */
	struct toy *t = calloc(1, sizeof(*t));
	struct retired *ret = calloc(1, sizeof(*ret));
	if (CHECK(t && ret)) {
		t->latency = 50;
		t->cap = 1;
		uint64_t c = host_loop(&pc, t, true, &s, ret);
		CHECK(c > 50 * t->sent);
		CHECK_EQ(ret->n, s.pixels);
		CHECK(t->sent == t->answered);
	}
	free(t);
	free(ret);
}

/* Events recorded by the trace. */
struct evlog {
	struct tmu_pipe_trace_event *e;
	size_t n, cap;
};

static void log_event(void *ctx, const struct tmu_pipe_trace_event *ev)
{
	struct evlog *l = ctx;
	if (l->n == l->cap) {
		size_t nc = l->cap ? 2 * l->cap : 1024;
		struct tmu_pipe_trace_event *n = realloc(l->e, nc * sizeof(*n));
		if (!n)
			return;
		l->e = n;
		l->cap = nc;
	}
	l->e[l->n++] = *ev;
}

TEST(pipe_trace_events_in_stage_order_and_window)
{
	char msg[300];
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	pc.warp_pixels = 8;
	pc.op_fifo = 4;
	pc.fragment_fifo = 8;
	pc.filter_fifo = 2;
	struct stream s = { .pixels = 120, .stride = 96, .span = 1 << 15 };
	struct tmu_timed_result ref, got;
	struct mem_hier *h = hier();
	CHECK(tmu_timed_run(&pc, h, 4, stream_src, NULL, &s, &ref, msg, sizeof(msg)) == 0);
	mem_hier_destroy(h);
	struct evlog all = { 0 }, win = { 0 };
	for (int pass = 0; pass < 2; pass++) {
		s.next = 0;
		h = hier();
		struct tmu_pipe *p = make(&pc, h, &s, NULL);
		if (!CHECK(p)) {
			mem_hier_destroy(h);
			break;
		}
		if (pass == 0)
			tmu_pipe_set_trace(p, log_event, &all, 0, UINT64_MAX);
		else
			tmu_pipe_set_trace(p, log_event, &win, 200, 400);
		CHECK(tmu_pipe_run_until(p, UINT64_MAX) == 0);
		tmu_pipe_result(p, &got);
		CHECK(memcmp(&got, &ref, sizeof(got)) == 0);   /* the trace changes nothing */
		tmu_pipe_destroy(p);
		mem_hier_destroy(h);
	}
	/* every op: issue, addr, tag, (send, fill)*, read, filter, in stage order,
	 * cycles non-decreasing; a fill after its send */
	uint64_t n_ops = ref.pipe.ops;
	int *last_stage = calloc(n_ops, sizeof(int));
	uint64_t *last_cycle = calloc(n_ops, sizeof(uint64_t));
	uint32_t *count = calloc(n_ops * TMU_EV_COUNT, sizeof(uint32_t));
	uint64_t pixels_setup = 0, pixels_retired = 0, in_flight = 0, most = 0, sends = 0, fills = 0;
	bool order = true, ids = true;
	if (CHECK(last_stage && last_cycle && count && all.n > 0)) {
		for (size_t i = 0; i < all.n; i++) {
			const struct tmu_pipe_trace_event *e = &all.e[i];
			if (e->op == UINT64_MAX) {
				pixels_setup += e->event == TMU_EV_SETUP;
				pixels_retired += e->event == TMU_EV_RETIRE;
				continue;
			}
			if (e->op >= n_ops) {
				ids = false;
				continue;
			}
			order &= (int)e->stage >= last_stage[e->op] && e->cycle >= last_cycle[e->op];
			last_stage[e->op] = (int)e->stage;
			last_cycle[e->op] = e->cycle;
			count[e->op * TMU_EV_COUNT + e->event]++;
			sends += e->event == TMU_EV_SEND;
			fills += e->event == TMU_EV_FILL;
			if (e->event == TMU_EV_ISSUE && ++in_flight > most)
				most = in_flight;
			if (e->event == TMU_EV_FILTER)
				in_flight--;
		}
		CHECK(order);
		CHECK(ids);
		bool once = true;
		for (uint64_t o = 0; o < n_ops; o++)
			for (int ev = TMU_EV_ISSUE; ev <= TMU_EV_FILTER; ev++)
				if (ev != TMU_EV_SEND && ev != TMU_EV_FILL)
					once &= count[o * TMU_EV_COUNT + ev] == 1;
		CHECK(once);
		CHECK_EQ(pixels_setup, s.pixels);
		CHECK_EQ(pixels_retired, s.pixels);
		CHECK(sends > 0);
		CHECK_EQ(sends, fills);
		CHECK_EQ(sends, ref.l2.requests);
		/* the pool holds every op in flight, and the FIFOs can fill it */
		CHECK_EQ(tmu_pipe_op_pool_size(&pc), 2 * pc.op_fifo + pc.fragment_fifo + pc.filter_fifo);
		CHECK(most <= tmu_pipe_op_pool_size(&pc));
		CHECK(most > pc.fragment_fifo);
		/* the window holds exactly the events of [200, 400) */
		size_t in = 0;
		for (size_t i = 0; i < all.n; i++)
			in += all.e[i].cycle >= 200 && all.e[i].cycle < 400;
		CHECK_EQ(win.n, in);
		CHECK(win.n > 0 && win.n < all.n);
		bool inside = true;
		for (size_t i = 0; i < win.n; i++)
			inside &= win.e[i].cycle >= 200 && win.e[i].cycle < 400;
		CHECK(inside);
	}
	free(last_stage);
	free(last_cycle);
	free(count);
	free(all.e);
	free(win.e);
}

TEST(pipe_api_errors_and_push_rules)
{
	char msg[300] = "";
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	struct tmu_pipe_io io = tmu_pipe_io_default();
	tmu_pipe_destroy(NULL);
	CHECK(!tmu_pipe_create(&pc, &io, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "hierarchy");
	struct mem_hier *h = hier();
	io.hier = h;
	io.elem_bytes = 4;
	pc.n_tmus = 2;
	CHECK(!tmu_pipe_create(&pc, &io, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "2 units but the hierarchy has 1");
	pc.n_tmus = 1;
	pc.op_fifo = 1;
	CHECK(!tmu_pipe_create(&pc, &io, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "op_fifo");
	pc = tmu_pipe_config_default();
	struct toy *t = calloc(1, sizeof(*t));
	if (!CHECK(t)) {
		mem_hier_destroy(h);
		return;
	}
	struct tmu_mem_port port = { t, toy_can_accept, toy_send, toy_tick, NULL, toy_next };
	io.port = &port;
	CHECK(!tmu_pipe_create(&pc, &io, msg, sizeof(msg)));
	CHECK_CONTAINS(msg, "memory port");
	port.pop = toy_pop;
	t->cap = 8;
	t->latency = 3;
	io.input_quads = 2;
	struct tmu_pipe *p = tmu_pipe_create(&pc, &io, msg, sizeof(msg));
	if (CHECK(p)) {
		struct tmu_pipe_op op = { .addr = { 0, 4, 8, 12 }, .count = 4 };
		struct tmu_pipe_pixel px[4] = { { 0, 1, &op, NULL, 0 }, { 1, 1, &op, NULL, 0 },
						{ 2, 1, &op, NULL, 0 }, { 3, 1, &op, NULL, 0 } };
		CHECK(tmu_pipe_push_quad(p, 0, px, 0) < 0);
		CHECK(tmu_pipe_push_quad(p, 0, px, 5) < 0);
		CHECK(tmu_pipe_push_quad(p, 1, px, 4) < 0);          /* no such unit */
		CHECK(tmu_pipe_push_quad(p, 0, px, 4) == 0);
		CHECK(tmu_pipe_push_quad(p, 0, px, 3) == 0);
		CHECK(!tmu_pipe_can_push(p, 0));                     /* input_quads = 2 */
		CHECK(tmu_pipe_push_quad(p, 0, px, 1) < 0);
		/* waiting for the host alone: next_event says so, and running to
		 * the end of time is an error */
		CHECK(tmu_pipe_run_until(p, 1000) == 0);
		CHECK(!tmu_pipe_done(p));
		CHECK_EQ(tmu_pipe_next_event(p), UINT64_MAX);
		CHECK_EQ(tmu_pipe_now(p), 1000);
		CHECK(tmu_pipe_can_push(p, 0));
		tmu_pipe_end_input(p);
		CHECK(!tmu_pipe_can_push(p, 0));
		CHECK(tmu_pipe_push_quad(p, 0, px, 1) < 0);
		if (!CHECK(tmu_pipe_run_until(p, UINT64_MAX) == 0))
			fprintf(stderr, "  %s\n", tmu_pipe_error(p));
		CHECK(tmu_pipe_done(p));
		struct tmu_timed_result r;
		tmu_pipe_result(p, &r);
		CHECK_EQ(r.pipe.pixels, 7);
		CHECK_EQ(r.cycles, tmu_pipe_now(p));
		CHECK_EQ(r.l2.requests, 0);   /* the host's memory: no built-in counters */
		CHECK(t->sent == t->answered && t->sent > 0);
		tmu_pipe_destroy(p);
	}
	/* open input, run to the end of time: an error, not a hang */
	p = tmu_pipe_create(&pc, &io, msg, sizeof(msg));
	if (CHECK(p)) {
		CHECK(tmu_pipe_run_until(p, UINT64_MAX) < 0);
		CHECK_CONTAINS(tmu_pipe_error(p), "tmu_pipe_end_input");
		CHECK(tmu_pipe_step(p) < 0);
		tmu_pipe_destroy(p);
	}
	/* a port answering a tag it was never sent: an error naming it */
	mem_hier_destroy(h);
	h = hier();
	io.hier = h;
	memset(t, 0, sizeof(*t));
	t->cap = 8;
	t->bad_tag = true;
	p = tmu_pipe_create(&pc, &io, msg, sizeof(msg));
	if (CHECK(p)) {
		struct tmu_pipe_op op = { .addr = { 0, 4, 8, 12 }, .count = 4 };
		struct tmu_pipe_pixel px = { 0, 1, &op, NULL, 0 };
		CHECK(tmu_pipe_push_quad(p, 0, &px, 1) == 0);
		tmu_pipe_end_input(p);
		CHECK(tmu_pipe_run_until(p, UINT64_MAX) < 0);
		CHECK_CONTAINS(tmu_pipe_error(p), "no request is waiting for");
		tmu_pipe_destroy(p);
	}
	/* a source given: nothing may be pushed */
	io.port = NULL;
	struct stream s = { .pixels = 4, .stride = 64, .span = 4096 };
	io.source = stream_src;
	io.ctx = &s;
	p = tmu_pipe_create(&pc, &io, msg, sizeof(msg));
	if (CHECK(p)) {
		CHECK(!tmu_pipe_can_push(p, 0));
		CHECK(tmu_pipe_run_until(p, UINT64_MAX) == 0 && tmu_pipe_done(p));
		tmu_pipe_destroy(p);
	}
	free(t);
	mem_hier_destroy(h);
}

TEST(pipe_port_that_never_answers_is_a_deadlock_not_a_hang)
{
	struct tmu_pipe_config pc = tmu_pipe_config_default();
	pc.warp_pixels = 8;
	struct stream s = { .pixels = 16, .stride = 96, .span = 1 << 15 };
	/* answers only at the end of time, and cannot say when: no next_event */
	struct toy *toy = calloc(1, sizeof(*toy));
	if (!CHECK(toy))
		return;
	toy->latency = UINT64_MAX / 2;
	toy->cap = 8;
	struct tmu_mem_port port = { toy, toy_can_accept, toy_send, toy_tick, toy_pop, NULL };
	struct mem_hier *h = hier();
	struct tmu_pipe *p = make(&pc, h, &s, &port);
	if (CHECK(p)) {
		CHECK(tmu_pipe_run_until(p, UINT64_MAX) < 0);
		CHECK_CONTAINS(tmu_pipe_error(p), "no progress for");
		CHECK(toy->sent > 0 && toy->answered == 0);
	}
	tmu_pipe_destroy(p);
	mem_hier_destroy(h);
	free(toy);
}

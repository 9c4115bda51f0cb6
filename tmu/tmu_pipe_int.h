/*
 * tmu_pipe_int.h — state shared by the stages of the timed pipeline (one
 * file per stage: tmu_pipe_setup.c, _seq.c, _addr.c, _tag.c, _miss.c,
 * _data.c, _filter.c, _retire.c; tmu_pipe.c drives them). Internal to tmu/.
 */
#ifndef TMU_PIPE_INT_H
#define TMU_PIPE_INT_H

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "tmu_pipe.h"

#define PIPE_NONE UINT32_MAX

_Static_assert(TMU_STALL_COUNT <= 32, "stall reasons are bits of a uint32_t");

/* A bounded FIFO of fixed-size elements. */
struct ring {
	uint8_t *buf;
	uint32_t esize, cap, head, n;
};

static inline bool ring_full(const struct ring *r) { return r->n == r->cap; }
static inline bool ring_empty(const struct ring *r) { return r->n == 0; }
static inline uint32_t ring_room(const struct ring *r) { return r->cap - r->n; }
static inline void *ring_peek(const struct ring *r)
{
	return r->buf + (size_t)r->head * r->esize;
}
static inline void ring_push(struct ring *r, const void *e)
{
	uint32_t i = r->head + r->n;
	if (i >= r->cap)
		i -= r->cap;
	if (r->esize == sizeof(uint32_t))     /* the op FIFOs: a constant-size copy */
		memcpy(r->buf + (size_t)i * sizeof(uint32_t), e, sizeof(uint32_t));
	else
		memcpy(r->buf + (size_t)i * r->esize, e, r->esize);
	r->n++;
}
static inline void ring_pop(struct ring *r)
{
	if (++r->head == r->cap)
		r->head = 0;
	r->n--;
}

/* An op in flight. */
struct pop {
	uint32_t pixel;           /* pixel slot: sequence number mod px_cap */
	uint8_t count;            /* texels: 4 bilinear, 1 point */
	uint8_t array_cycles;
	uint8_t n_wait, n_own;
	uint16_t elem_bytes, fill_bytes;   /* its texture's (tmu_pipe_op's, resolved) */
	uint64_t addr[4];
	uint64_t fill[4];         /* decode on fill: each texel's block */
	uint64_t seq;             /* the unit's op number (the event trace's op id) */
	uint64_t ready;           /* data ready, as far as known: hits, tag + hit latency */
	uint64_t tag_cycle;
	uint32_t wait[4], wait_gen[4];   /* reorder-buffer slots the op needs */
	uint32_t own[4];          /* slots its misses allocated (freed when it reads) */
	uint32_t cost_left;       /* data stage: quarter-op units still to read */
};

/* A reorder-buffer entry: one L1 line in flight. */
struct rob_slot {
	bool used;
	uint32_t gen;             /* bumped on free, so stale references read as "arrived" */
	uint64_t line;
	uint32_t runs_left;       /* fill requests not yet answered */
	uint64_t ready;           /* latest answer */
	uint64_t tag_cycle;
	uint64_t op;              /* the op that missed: its number and pixel (the trace's) */
	uint32_t pixel_id;
};

/* A miss waiting for the miss handler. */
struct miss_req {
	uint32_t slot;
	uint64_t line, fetch;     /* sectors still to request */
	uint64_t blocks[4];       /* decode on fill: the blocks to request instead */
	uint8_t n_blocks, next_block;
	uint16_t fill_bytes;      /* bytes of each block */
};

struct pix {
	uint32_t id, l1_accesses, l1_misses;
	uint64_t setup_cycle;
	const struct tmu_pipe_op *ops;   /* in an op buffer until its quad is sequenced */
	uint32_t n_ops;
	uint32_t ops_left;        /* not yet filtered */
	uint64_t done_cycle;      /* valid when ops_left == 0 */
};

struct quad {
	uint64_t first;           /* pixel sequence number of its first pixel */
	uint32_t n;               /* 1..4 */
};

/* A quad pushed by the host, waiting for setup; its ops in buf (owned). */
struct in_quad {
	uint32_t n;
	struct tmu_pipe_pixel px[4];
};

struct tmu_pipe_unit {
	const struct tmu_pipe_config *cfg;
	unsigned id;
	struct mem_hier *h;
	const struct tmu_mem_port *port;   /* NULL with perfect memory */
	uint32_t elem_bytes, l1_line, l1_sector;
	tmu_pipe_source_fn src;
	tmu_pipe_retire_fn on_retire;
	void *ctx;
	bool src_done, failed;
	const char *why;          /* the failure, when not the source's or out of memory */
	/* pushed input (src == NULL): a ring of quads */
	struct in_quad *inq;
	uint32_t inq_cap, inq_head, inq_n;
	bool input_ended;
	uint64_t sent;            /* requests sent to the port */
	uint64_t next_op;         /* op numbers issued */
	tmu_pipe_trace_fn trace;  /* NULL: no trace (the only cost when off) */
	void *trace_ctx;
	uint64_t trace_from, trace_to;

	struct pix *px;           /* ring of pixel slots, indexed seq % px_cap */
	uint32_t px_cap;
	uint64_t px_mask;         /* px_cap - 1 when px_cap is a power of two, else 0 */
	/* op buffers, indexed seq & (n_bufs - 1): only pixels between setup and
	 * the sequencer hold one (at most quad_fifo + 2 quads; n_bufs is that
	 * many pixels rounded up to a power of two), so a few stay hot */
	struct tmu_pipe_op **bufs;
	uint32_t *buf_cap, n_bufs;
	uint64_t px_setup, px_retired;   /* pixel sequence numbers */

	/* ops live in a pool; the op FIFOs (seq_out, tag_in, frag, filt) carry
	 * their indices, so moving an op between stages copies 4 bytes */
	struct ring quads, seq_out, tag_in, frag, reqs, filt;
	struct pop *pool;
	uint32_t *free_ops, n_free, pool_size;   /* pool_size = tmu_pipe_op_pool_size() */

	/* sequencer */
	bool seq_active;
	struct quad seq_q;
	uint32_t seq_cursor[4];
	const struct tmu_pipe_op *seq_ops[4];   /* the active quad's lanes */
	uint32_t seq_n_ops[4];
	uint32_t seq_step_ops;    /* bilinear ops per lane per cycle when the quad has
	                             only bilinear ops (0: count op by op) */

	/* tag stage */
	uint32_t tag_hold;        /* extra cycles of a multi-cycle lookup */
	uint64_t plain_hits;      /* hits on lines not in flight: each l1_hit_latency */

	struct rob_slot *rob;
	uint32_t rob_used;
	/* lines in flight: open addressing, line -> reorder-buffer slot */
	uint64_t *fl_key;             /* line + 1, 0 = empty */
	uint32_t *fl_slot;
	uint32_t fl_mask;
	uint64_t retire_scan;         /* first pixel of the head warp not yet seen done */

	bool progress;            /* something moved this cycle */
	uint32_t stalled;         /* bit per enum tmu_stall: stalled this cycle */
	uint64_t wake;            /* a stage's earliest useful future cycle */
	struct tmu_pipe_stats st;
};

/* The slot of pixel sequence number seq. */
static inline uint32_t pix_index(const struct tmu_pipe_unit *p, uint64_t seq)
{
	return (uint32_t)(p->px_mask ? seq & p->px_mask : seq % p->px_cap);
}

static inline struct pix *pix_at(struct tmu_pipe_unit *p, uint64_t seq)
{
	return &p->px[pix_index(p, seq)];
}

static inline void stall(struct tmu_pipe_unit *p, enum tmu_stall why)
{
	p->stalled |= 1u << why;
}

static inline void wake_at(struct tmu_pipe_unit *p, uint64_t t)
{
	if (t < p->wake)
		p->wake = t;
}

/* Emits one trace event if it falls into the window (tmu_pipe.c). */
void tmu_pipe_trace_emit(struct tmu_pipe_unit *p, uint64_t now, enum tmu_pipe_stage stage,
			 enum tmu_pipe_event ev, uint64_t op, uint32_t pixel, uint64_t arg);
/* The event trace's call sites: nothing but a NULL check when it is off. */
#define PIPE_TRACE(p, now, stage, ev, op, pixel, arg)                                   \
	do {                                                                            \
		if ((p)->trace)                                                         \
			tmu_pipe_trace_emit((p), (now), (stage), (ev), (op), (pixel), (arg)); \
	} while (0)

/* The lines-in-flight map (tmu_pipe_tag.c). */
void tmu_pipe_flight_add(struct tmu_pipe_unit *p, uint64_t line, uint32_t slot);
void tmu_pipe_flight_del(struct tmu_pipe_unit *p, uint64_t line);
uint32_t tmu_pipe_flight_find(const struct tmu_pipe_unit *p, uint64_t line);

void tmu_pipe_setup_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_seq_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_addr_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_tag_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_miss_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_data_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_filter_step(struct tmu_pipe_unit *p, uint64_t now);
void tmu_pipe_retire_step(struct tmu_pipe_unit *p, uint64_t now);

#endif

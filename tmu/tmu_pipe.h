/*
 * tmu_pipe.h — the cycle-approximate texture-unit pipeline and its driver.
 *
 * Models: setup -> tap sequencer -> address -> tag check -> miss handling ->
 * data read (banks) -> filter -> retire, one file per stage
 * (tmu_pipe_<stage>.c), bounded FIFOs between stages, every stage stepped
 * once per cycle, last stage first (so a token moves one stage per cycle).
 * Pixels arrive as 2x2 quads (four consecutive requests of a unit's stream);
 * the four lanes of a quad run in lockstep, each lane issuing
 * bilinear_ops_per_clock / 4 bilinear ops (or four times as many point ops)
 * per cycle, so a quad costs max over its pixels of their ops, and a
 * trilinear pixel costs 2 (docs/math.md's cost model). Groups of warp_pixels
 * pixels retire together. The tag stage looks up the L1 (the functional
 * cache, in the same order as functional mode) ahead of the data; misses go
 * to the request FIFO and the miss handler sends them to the timed L2/DRAM
 * (mem_timed); with miss_path = prefetch the op waits in the fragment FIFO
 * while its lines come back into reorder-buffer entries (Igehy, Eldridge &
 * Proudfoot 1998); with blocking, no op passes the tag stage while a miss is
 * outstanding. The data stage reads an op when all its lines are there, its
 * bank conflicts costing extra array cycles. Idle cycles (every stage
 * waiting on memory) are skipped to the next event.
 * The pipeline decides when, never what: the pixel values come from the
 * functional filter (the caller's source), so the image is bit-identical.
 * Leaves out: texture-coordinate and LOD computation latency (part of setup's
 * one cycle), decompression, the return network.
 */
#ifndef TMU_PIPE_H
#define TMU_PIPE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mem_hier.h"
#include "mem_timed.h"
#include "tmu_op.h"
#include "tmu_stats.h"

enum tmu_miss_path { TMU_MISS_PREFETCH, TMU_MISS_BLOCKING, TMU_MISS_PATH_COUNT };
extern const char *const tmu_miss_path_names[TMU_MISS_PATH_COUNT];

struct tmu_pipe_config {
	uint32_t n_tmus;               /* units stepped in lockstep (= memory.n_tmus) */
	uint32_t quads_per_clock;      /* setup rate */
	uint32_t bilinear_ops_per_clock; /* per unit, 4 lanes: power of two 1..16 */
	uint32_t tags_per_clock;       /* L1 tag lookups per cycle */
	uint32_t l1_hit_latency;       /* cycles, tag check to data */
	uint32_t filter_latency;       /* cycles, filter to pixel done */
	enum tmu_miss_path miss_path;
	uint32_t quad_fifo;            /* setup -> sequencer, quads */
	uint32_t op_fifo;              /* sequencer -> address -> tag, ops (each) */
	uint32_t fragment_fifo;        /* tag -> data, ops */
	uint32_t request_fifo;         /* tag -> miss handler, misses */
	uint32_t reorder_buffer;       /* lines in flight per unit */
	uint32_t misses_per_clock;     /* miss handler sends per cycle */
	uint32_t filter_fifo;          /* data -> filter, ops */
	uint32_t warp_pixels;          /* pixels that retire together, multiple of 4 */
	uint32_t warps_in_flight;      /* warps between setup and retire */
	uint32_t l2_latency, l2_banks; /* the timed L2 */
	double core_ghz;
	bool perfect_memory;           /* every line arrives at the hit latency */
	uint32_t fill_bytes;           /* decode on fill: ops carry block addresses (fill[]) and
	                                  a missing line fetches its texels' blocks of this size;
	                                  0 = the line itself */
	uint64_t max_cycles;           /* safety stop (error), 0 = none */
};

struct tmu_pipe_config tmu_pipe_config_default(void);
int tmu_pipe_config_check(const struct tmu_pipe_config *cfg, char *err, size_t errlen);

/*
 * The request stream of unit `tmu`: fills *px and returns 1, returns 0 at the
 * end of that unit's stream, -1 on an error (the run stops).
 */
typedef int (*tmu_pipe_source_fn)(void *ctx, unsigned tmu, struct tmu_pipe_pixel *px);
/* Called when a pixel retires: its id, L1 line accesses and misses, and its
 * setup and done cycles. */
typedef void (*tmu_pipe_retire_fn)(void *ctx, uint32_t id, uint32_t l1_accesses,
				   uint32_t l1_misses, uint64_t setup_cycle, uint64_t done_cycle);

enum tmu_stall {
	TMU_STALL_SETUP_QUAD_FIFO,     /* quad FIFO full */
	TMU_STALL_SETUP_WARPS,         /* warps_in_flight reached */
	TMU_STALL_SEQ_OP_FIFO,         /* op FIFO full */
	TMU_STALL_ADDR_OP_FIFO,        /* the tag stage's input full */
	TMU_STALL_TAG_PORTS,           /* an op with more lines than tag ports */
	TMU_STALL_TAG_FRAGMENT_FIFO,
	TMU_STALL_TAG_REQUEST_FIFO,
	TMU_STALL_TAG_REORDER_BUFFER,
	TMU_STALL_TAG_BLOCKING,        /* blocking miss path: a miss outstanding */
	TMU_STALL_MISS_L2_BUSY,        /* L2 bank taken or DRAM queue full */
	TMU_STALL_DATA_WAIT,           /* head op's lines not back yet */
	TMU_STALL_DATA_BANK,           /* extra array cycles of bank conflicts */
	TMU_STALL_DATA_FILTER_FIFO,
	TMU_STALL_RETIRE_WARP,         /* head warp not complete */
	TMU_STALL_COUNT
};
extern const char *const tmu_stall_names[TMU_STALL_COUNT];

struct tmu_pipe_stats {
	uint64_t pixels, quads, warps;     /* retired */
	uint64_t ops, bilinear_ops, point_ops;
	uint64_t seq_busy_cycles;          /* cycles the sequencer issued */
	uint64_t l1_lines, l1_misses;      /* tag-stage lookups (lines) and misses */
	uint64_t l1_hits_in_flight;        /* hits on lines still coming */
	uint64_t stall[TMU_STALL_COUNT];   /* cycles a stage could not proceed, by reason */
	struct tmu_hist hist_miss_latency; /* L1 miss: tag check to data, cycles */
	struct tmu_hist hist_hit_latency;  /* L1 hit: tag check to data, cycles */
	uint64_t analytic_cycles;          /* sum over quads of their sequencer cost */
};

struct tmu_timed_result {
	uint64_t cycles;                   /* first setup to last retire, + 1 */
	uint64_t skipped_cycles;           /* cycles jumped over while idle */
	struct tmu_pipe_stats pipe;        /* summed over the units */
	struct mem_dsched_stats dram;
	struct mem_timed_stats l2;
	struct mem_dram_core_timing dram_timing;
};

/*
 * Runs the units over their streams until every pixel retired, with the
 * hierarchy h (functional caches and counters, shared with functional mode).
 * elem_bytes: bytes per texel element; on_retire may be NULL. Returns 0, or
 * -1 with a reason.
 */
int tmu_timed_run(const struct tmu_pipe_config *cfg, struct mem_hier *h, uint32_t elem_bytes,
		  tmu_pipe_source_fn src, tmu_pipe_retire_fn on_retire, void *ctx,
		  struct tmu_timed_result *out, char *err, size_t errlen);

#endif

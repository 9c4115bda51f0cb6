/*
 * mem_hier.h — the texture memory hierarchy in functional mode: one private
 * L1 per texture unit, an optional shared L2, DRAM.
 *
 * Models: each filter op (the texels of one bilinear or point lookup) is
 * presented with its element addresses. Texels of the op in one L1 line are
 * one L1 access (line-level coalescing); the op's distinct bank words decide
 * its data-array cycles (bank conflicts). An L1 miss fetches its missing
 * sectors from the L2 (one L2 access per L2 line touched), an L2 miss fetches
 * its missing sectors from DRAM. Counters are exact for the order the ops
 * arrive in. Bytes are counted at every boundary and per frame.
 * Leaves out: time (the timed pipeline), writes, coherence (textures are
 * read-only), L2 banking (timed).
 * Conservation: sum of L1 bytes_in == l2_bytes_requested (== L2 bytes out);
 * L2 bytes_in == DRAM bytes requested (== dram.bytes when bursts equal
 * sectors); texel_reads == coalesced_texels + L1 accesses.
 * Regions (per-texture counters): with mem_hier_set_regions, every counter
 * of struct mem_region_stats is attributed by address to one texture's
 * region, and the sums over the regions equal the totals
 * (mem_hier_region_check; docs/memory.md, "Per-texture counters").
 */
#ifndef MEM_HIER_H
#define MEM_HIER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "mem_cache.h"
#include "mem_dram.h"

#define MEM_HIER_MAX_TMUS 64
#define MEM_HIER_MAX_OP_TEXELS 64

struct mem_hier_config {
	uint32_t n_tmus;              /* texture units, each with its own L1, 1..64 */
	struct mem_cache_config l1;
	bool l2_enabled;              /* false: L1 misses go straight to DRAM */
	struct mem_cache_config l2;
	struct mem_dram_config dram;
};

struct mem_hier_stats {
	uint64_t ops;                 /* filter ops presented */
	uint64_t texel_reads;         /* element reads of those ops */
	uint64_t texel_bytes;         /* texel_reads * element bytes: traffic with no cache */
	uint64_t coalesced_texels;    /* reads merged into an access of the same op and line */
	uint64_t bank_conflict_ops;   /* ops whose words needed more than one array cycle */
	uint64_t bank_conflict_cycles;/* extra array cycles over one per op */
	uint64_t l2_bytes_requested;  /* bytes the L1s asked of the next level */
	uint64_t dram_bytes_requested;/* bytes the L2 (or the L1s without L2) asked of DRAM */
	uint64_t unique_l1_bytes;     /* distinct L1 sectors ever filled, in bytes */
};

/* Cumulative byte counts at the end of one frame. */
struct mem_hier_frame {
	uint32_t frame;
	uint64_t ops;
	uint64_t l1_bytes_in, l2_bytes_in, dram_bytes;
	uint64_t l1_misses, l2_misses;
};

/* What one op did, for per-pixel counters. */
struct mem_op_result {
	uint32_t l1_accesses, l1_misses, l2_misses;
	uint32_t array_cycles;        /* data-array cycles (1 + bank conflicts) */
};

/*
 * One texture's share of the traffic. Each field has a total elsewhere,
 * and the sum over the regions (and the `outside` slot) equals it:
 *   ops, texel_reads, texel_bytes        mem_hier_stats's (texel_bytes: the
 *                                        bytes the L1s hand the unit)
 *   l1_accesses, l1_misses, l1_bytes_in  the L1s' sums (bytes filled, in
 *                                        the L1's view)
 *   l2_bytes_requested                   mem_hier_stats's: the bytes the L2
 *                                        (or DRAM without one) supplies the L1s
 *   l2_accesses, l2_misses, l2_bytes_in  the L2's (bytes_in: from DRAM)
 *   dram_bytes_requested                 mem_hier_stats's
 *   dram_bursts, dram_bytes              the functional DRAM's bursts and
 *                                        bytes plus the timed controller's
 *                                        bursts queued (x burst bytes)
 * An op counts for the region of its first texel's address (an op is one
 * texture's taps), an L2 access for its line's, a request and a burst for
 * their first byte's.
 */
struct mem_region_stats {
	uint64_t ops, texel_reads, texel_bytes;
	uint64_t l1_accesses, l1_misses, l1_bytes_in;
	uint64_t l2_bytes_requested;
	uint64_t l2_accesses, l2_misses, l2_bytes_in;
	uint64_t dram_bytes_requested;
	uint64_t dram_bursts, dram_bytes;
};

#define MEM_HIER_MAX_REGIONS 65536

/* One L1 line access as the cache saw it: the sectors the op touched
 * (`want`, bit i = sector i) and those it had to fetch (`fetch`, 0 on a
 * hit). */
struct mem_l1_access {
	unsigned tmu;
	uint64_t line;            /* line address */
	uint32_t line_bytes, sector_bytes;
	uint64_t want, fetch;
};
/* Callback seeing every L1 line access of every unit, each unit's in its
 * order, after the access (din export). Setting it sends every op down the
 * general L1 road. */
typedef void (*mem_hier_line_fn)(void *ctx, const struct mem_l1_access *a);

struct mem_hier;

/* Defaults of docs/memory.md: 16 KB 4-way 64 B LRU L1 with 4 XOR-mapped banks of
 * 4 B; 256 KB 16-way 128 B L2 in 32 B sectors; gddr6. */
struct mem_hier_config mem_hier_config_default(void);
int mem_hier_config_check(const struct mem_hier_config *cfg, char *err, size_t errlen);
struct mem_hier *mem_hier_create(const struct mem_hier_config *cfg, char *err, size_t errlen);
void mem_hier_destroy(struct mem_hier *h);

/*
 * Presents one op of TMU `tmu`: n element addresses of elem_bytes each
 * (element-aligned, n <= MEM_HIER_MAX_OP_TEXELS). Fills *res when non-NULL.
 * Returns 0, or -1 when n or tmu is out of range.
 */
int mem_hier_op(struct mem_hier *h, unsigned tmu, const uint64_t *addrs, unsigned n,
		uint32_t elem_bytes, struct mem_op_result *res);

/* The L1 half of an op: coalescing, bank cycles and the L1 accesses
 * (counted), without fetching. fetch[j] is the sector mask line j must fetch
 * from the next level (0 on a hit). mem_hier_op = this + the functional fill. */
struct mem_l1_lookup {
	unsigned n_lines, n_misses;
	uint32_t array_cycles;
	uint64_t line[MEM_HIER_MAX_OP_TEXELS];    /* distinct L1 line addresses */
	uint64_t fetch[MEM_HIER_MAX_OP_TEXELS];
};
int mem_hier_l1_lookup(struct mem_hier *h, unsigned tmu, const uint64_t *addrs, unsigned n,
		       uint32_t elem_bytes, struct mem_l1_lookup *out);
uint32_t mem_hier_l1_sector_bytes(const struct mem_hier *h);
/* For the timed model, which moves the fills itself: the shared L2 (NULL
 * without one) and the counters of the boundaries it crosses (by address,
 * for the regions): a fill request of `bytes` at addr asked of the L2; an
 * L2 access of line whose missing sectors were `fetch` (0: a hit); a DRAM
 * request; one burst queued at the controller. */
struct mem_cache *mem_hier_l2_mut(struct mem_hier *h);
void mem_hier_count_l2_request(struct mem_hier *h, uint64_t addr, uint64_t bytes);
void mem_hier_count_l2_access(struct mem_hier *h, uint64_t line, uint64_t fetch);
void mem_hier_count_dram_request(struct mem_hier *h, uint64_t addr, uint64_t bytes);
void mem_hier_count_dram_burst(struct mem_hier *h, uint64_t addr);

/*
 * Per-texture counters. Sets n regions, region i = texture i's addresses
 * [bases[i], ends[i]), sorted and disjoint (the allocator's bases and the
 * layouts' ends; a decoded texture's region covers both of its views, which
 * share its base). An address in the gap after region i counts for region
 * i (a line or burst starting in padding between textures); one below the
 * first base or at or past the last end counts as outside (the slot n). Call
 * before the first op; n = 0 removes them. With one region nothing is
 * counted per region: its counters are the totals. Returns 0, or -1 with a
 * reason (unsorted, overlapping, empty, too many, after traffic).
 */
int mem_hier_set_regions(struct mem_hier *h, unsigned n, const uint64_t *bases,
			 const uint64_t *ends, char *err, size_t errlen);
unsigned mem_hier_regions(const struct mem_hier *h);
/* Region i's counters (i == mem_hier_regions(h): outside every region).
 * Returns 0, or -1 when i is out of range (*out zeroed). */
int mem_hier_region_stats(const struct mem_hier *h, unsigned i, struct mem_region_stats *out);
struct mem_dsched_stats;
/*
 * The conservation laws of the regions: for every counter, the sum over the
 * regions equals the total, and nothing counted outside every region. In
 * timed mode pass the controller's statistics (timed_dram, after the run:
 * its completed bursts must equal the bursts counted here); NULL in
 * functional mode. Returns 0, or -1 naming the first counter that differs.
 */
int mem_hier_region_check(const struct mem_hier *h, const struct mem_dsched_stats *timed_dram,
			  char *err, size_t errlen);

/*
 * The same with the L1 caching a different address space than the levels
 * below it (a block-compressed texture decoded on fill): addrs are the
 * texels' addresses in the L1's (decoded) view, fills[i] the address of
 * the fill_bytes the next level must supply for texel i (its block). A
 * missing L1 line fetches the distinct blocks of the op's texels in it.
 * With fills NULL it is mem_hier_op (a missing line fetches its sectors).
 */
int mem_hier_op_fill(struct mem_hier *h, unsigned tmu, const uint64_t *addrs,
		     const uint64_t *fills, unsigned n, uint32_t elem_bytes, uint32_t fill_bytes,
		     struct mem_op_result *res);

/*
 * mem_hier_op_fill of a bilinear quad (four texels, elem_bytes each) in two
 * halves, when mem_hier_quad_split_ok: the L1 half looks the quad's lines
 * up in unit tmu's L1 and touches nothing else (the halves of different
 * units may run on different threads at once; one unit's in its order);
 * the L2 half, called in the run's op order, does the rest (the
 * hierarchy's counters, the L2 and DRAM fetches of the missed lines). The
 * two, in that order for every op, are exactly mem_hier_op_fill; frame
 * records (mem_hier_begin_frame) need every earlier op's two halves done.
 * split_ok: every unit's quads take the short road (an unsectored L1, no
 * per-texture counting, no line hook) and a texel fits a bank word.
 */
struct mem_quad_l1 {
	uint64_t line[4];            /* the distinct lines, in order of first appearance */
	uint8_t nl, miss;            /* lines; of which missed */
	uint8_t fetch;               /* bit j: line[j] missed */
	uint8_t cycles;              /* data-array cycles */
};
bool mem_hier_quad_split_ok(const struct mem_hier *h, uint32_t elem_bytes);
/*
 * A 2x2 quad's bilinear ops through unit tmu in a texture unit's issue
 * order: cycle c issues op c of lane 0, 1, ... lanes - 1 (each lane that
 * has an op c); lane l's op c has its four addresses at a[l] + c *
 * stride[l]. Exactly mem_hier_op_fill of each op in that order, the
 * unit's counters and its L1's hit test kept in locals; each lane's L1
 * misses and line accesses are added to misses[l] and accesses[l]. Where
 * the short road does not apply (a sectored L1, per-texture counting, the
 * line hook) each op goes by mem_hier_op_fill.
 */
void mem_hier_quad_lanes(struct mem_hier *h, unsigned tmu, unsigned lanes,
			 const uint64_t *const a[4], const uint32_t stride[4], const uint32_t n[4],
			 uint32_t elem_bytes, uint32_t misses[4], uint32_t accesses[4]);
/* The same for lanes of point ops (one texel each): cycle c issues ops
 * [c * per, (c + 1) * per) of lane 0, 1, ... (a texture unit's order with
 * per = bilinear_ops_per_clock, a point op a quarter of a bilinear one). */
void mem_hier_point_lanes(struct mem_hier *h, unsigned tmu, unsigned lanes, uint32_t per,
			  const uint64_t *const a[4], const uint32_t stride[4], const uint32_t n[4],
			  uint32_t elem_bytes, uint32_t misses[4], uint32_t accesses[4]);
void mem_hier_quad_l1(struct mem_hier *h, unsigned tmu, const uint64_t *addrs,
		      struct mem_quad_l1 *q);
void mem_hier_quad_l2(struct mem_hier *h, uint32_t elem_bytes, const struct mem_quad_l1 *q,
		      struct mem_op_result *res);

/* Marks the start of a frame: closes the record of the previous one. */
int mem_hier_begin_frame(struct mem_hier *h, uint32_t frame);
/* Whether the L1 data array's bank conflicts are counted (default true).
 * false: every op takes one array cycle (array_cycles 1, the bank
 * conflict counters 0), which saves a tenth of an op's lookup; not for
 * the timed pipeline, whose data stage the cycles time. */
void mem_hier_set_bank_stats(struct mem_hier *h, bool on);
/* Zeroes every counter (the caches', DRAM's, the hierarchy's, the
 * regions' and the frame records), keeping the state: the caches' lines
 * and replacement state, the lines seen, the sectors filled (so
 * unique_l1_bytes counts the sectors filled for the first time since the
 * hierarchy was made), DRAM's open rows. A warm-up's end
 * (sim_opts.warmup_frames). */
void mem_hier_clear_stats(struct mem_hier *h);
/* Frame records so far, the current frame's included (cumulative counts). */
const struct mem_hier_frame *mem_hier_frames(struct mem_hier *h, size_t *n);

void mem_hier_set_line_hook(struct mem_hier *h, mem_hier_line_fn fn, void *ctx);
void mem_hier_set_burst_hook(struct mem_hier *h, mem_dram_burst_fn fn, void *ctx);
/* The timed DRAM controller's stream (timed mode: mem_timed_create hands
 * it to its controller), and the hook set (NULL if none). */
void mem_hier_set_timed_burst_hook(struct mem_hier *h, mem_dram_timed_burst_fn fn, void *ctx);
mem_dram_timed_burst_fn mem_hier_timed_burst_hook(const struct mem_hier *h, void **ctx);

const struct mem_hier_config *mem_hier_cfg(const struct mem_hier *h);
const struct mem_hier_stats *mem_hier_stats(const struct mem_hier *h);
/* Whether a set behind the counters (L1 sectors filled; classify's lines
 * seen) ran out of memory: those counts are then low, so a run must fail. */
bool mem_hier_lost_keys(const struct mem_hier *h);
const struct mem_cache *mem_hier_l1(const struct mem_hier *h, unsigned tmu);
const struct mem_cache *mem_hier_l2(const struct mem_hier *h);   /* NULL without L2 */
const struct mem_dram *mem_hier_dram(const struct mem_hier *h);
/* Sum of every L1's counters. */
void mem_hier_l1_total(const struct mem_hier *h, struct mem_cache_stats *out);

#endif

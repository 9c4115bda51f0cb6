/*
 * sim_cachesim.h — a din trace's records through tmusim's own caches, with
 * no rendering (`tmusim cachesim`): one L1 (memsim/mem_cache, any geometry,
 * replacement, set hash, sectors, 3C classification) and the optional L2
 * behind it, fed exactly as the functional hierarchy (memsim/mem_hier)
 * feeds them.
 *
 * Models: a record of `size` bytes at `addr` is one L1 access per L1 line it
 * touches, wanting the sectors its bytes cover (Dinero IV also splits a
 * record at block boundaries). A misc record (m, 3) whose first line is the
 * line of the access just before it continues that access: this is how
 * `--export-din` writes one sectored L1 access as several sub-block
 * records, so replaying an export gives the run's L1 accesses, misses and
 * bytes exactly. An L1 miss fetches its missing sectors, run by run, from
 * the L2 (one L2 access per L2 line a run touches, wanting the sectors it
 * covers) or, without an L2, from memory; an L2 miss fetches its missing
 * sectors from memory. Copy-back records do nothing (a read-only cache holds
 * nothing dirty).
 * Leaves out: writes and invalidations (refused: texture caches are
 * read-only and tmusim's caches have no invalidate), prefetch (Dinero's
 * fetch policies other than demand), DRAM timing and row outcomes, bank
 * conflicts, several units sharing the L2 (one stream is one L1), decode on
 * fill (memory.l1_holds = decoded: the L2 would see the blocks' addresses).
 * Memory: the caches' state; with classify, the set of lines ever seen
 * (proportional to the trace's footprint, not its length).
 * Conservation: l1.bytes_in == l2_bytes_requested; with an L2,
 * l2.bytes_in == mem_bytes_requested (without one l1.bytes_in is).
 */
#ifndef SIM_CACHESIM_H
#define SIM_CACHESIM_H

#include <stddef.h>
#include <stdint.h>

#include "mem_cache.h"
#include "mem_hier.h"
#include "trace_din.h"

struct sim_cachesim_stats {
	uint64_t records[TRACE_DIN_LABEL_COUNT]; /* by label (writes and invalidations: 0) */
	uint64_t record_bytes;        /* sum of the sizes of read, ifetch and misc records */
	uint64_t multi_line;          /* records spanning more than one L1 line */
	uint64_t merged;              /* misc records continuing the access before them */
	uint64_t l1_accesses[TRACE_DIN_LABEL_COUNT]; /* L1 accesses by the label that began them */
	uint64_t l1_misses[TRACE_DIN_LABEL_COUNT];
	uint64_t l2_bytes_requested;  /* bytes the L1 asked of the next level */
	uint64_t mem_bytes_requested; /* bytes the last cache asked of memory */
};

struct sim_cachesim;

/* The L1 and (cfg->l2_enabled) the L2 of cfg; n_tmus and dram are not
 * used. NULL with a reason naming the key. */
struct sim_cachesim *sim_cachesim_create(const struct mem_hier_config *cfg, char *err, size_t errlen);
void sim_cachesim_destroy(struct sim_cachesim *cs);
/* One record. Returns 0, or -1 for a write or an invalidation (the reason
 * says which; the caller adds the file and line). */
int sim_cachesim_record(struct sim_cachesim *cs, const struct trace_din_rec *rec, char *err,
			size_t errlen);
/* Completes the last access (call once after the last record). */
void sim_cachesim_finish(struct sim_cachesim *cs);
const struct sim_cachesim_stats *sim_cachesim_stats(const struct sim_cachesim *cs);
const struct mem_cache *sim_cachesim_l1(const struct sim_cachesim *cs);
const struct mem_cache *sim_cachesim_l2(const struct sim_cachesim *cs);   /* NULL without L2 */
/* Whether classify's set of lines seen ran out of memory (3C counts low). */
bool sim_cachesim_lost_keys(const struct sim_cachesim *cs);

#endif

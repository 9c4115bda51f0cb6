/*
 * cli_refcache.h — the ideal reference cached on disk (--ref-cache DIR,
 * docs/performance.md "The reference cache").
 *
 * The reference render (the ideal filter, no memory model) is the same for
 * every filter of a compare, every memory point of a sweep and every rerun
 * of a run; it is the most expensive render of a default run. With a cache
 * folder, a reference is stored there under a key of everything it depends
 * on — the binary itself, the configuration without the keys that cannot
 * change it (the run's filter, memory, caches, DRAM, layout, timing,
 * outputs), the contents of texture files and the identity of a replayed
 * trace — and later runs load it instead of rendering it. A loaded
 * reference holds what the reports and images use of it (image, masks,
 * bands, label); it is byte-identical to the render it stands for, so the
 * outputs are the same with and without the cache.
 */
#ifndef CLI_REFCACHE_H
#define CLI_REFCACHE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "sim_run.h"

/* Takes "--ref-cache DIR" out of argv in place (DIR "off": no cache); else
 * $TMUSIM_REF_CACHE if set and not empty. Makes the folder if missing.
 * Returns 0 or an exit code (one line on err). */
int cli_refcache_take_flag(int *argc, char **argv, FILE *err);
/* Calls fn(ctx, line, length) for every line of cfg's INI text
 * (sim_config_write_ini) outside the sections named in skip ("[out]"),
 * and, with skip_sampler_filter, not [sampler]'s filter line: what a key
 * of a configuration hashes. false: out of memory. */
bool cli_config_lines(const struct sim_config *cfg, const char *const *skip, size_t n_skip,
		      bool skip_sampler_filter, void (*fn)(void *ctx, const char *line, size_t n),
		      void *ctx);
/* The binary's own bytes hashed (128 bits; false if it cannot be read):
 * what ties a saved result to the binary that made it. */
bool cli_refcache_binary_key(uint64_t out[2]);
/* The folder in use (NULL: no cache). */
const char *cli_refcache_dir(void);

enum cli_refcache_state {
	CLI_REFCACHE_OFF,            /* no folder, or the inputs cannot be keyed */
	CLI_REFCACHE_HIT,            /* loaded */
	CLI_REFCACHE_STORED,         /* rendered and stored */
	CLI_REFCACHE_NOT_STORED,     /* rendered; the store failed (the folder's problem) */
};

/* The reference render of (cfg, smp, tex, opts) as sim_run_opts would make
 * it, through the cache when one is in use; *state says which (may be
 * NULL). Returns sim_run_opts's result. */
int cli_refcache_run(const struct sim_config *cfg, const struct tmu_sampler_config *smp,
		     const struct tmu_texture *tex, const struct sim_opts *opts,
		     struct sim_result *res, enum cli_refcache_state *state, char *msg, size_t n);

#endif

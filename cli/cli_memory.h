/*
 * cli_memory.h — a command's peak memory, estimated from its configuration
 * before anything screen- or texture-sized is allocated, and checked against
 * --max-memory (docs/performance.md, "Memory").
 *
 * The estimate is an upper bound made of terms: the screen results of every
 * job that is alive at once (image, reference, perfect-memory run, compare's
 * filters), the strip-wise passes (quality, heat maps, PNG: a few rows), the
 * texture with its mip chain and load buffers, the memory model of every
 * simulation running at once (cache tag arrays, address tables, the set of
 * filled sectors, timed mode's request queues) and a fixed base. Nothing is
 * allocated to make it.
 */
#ifndef CLI_MEMORY_H
#define CLI_MEMORY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sim_config.h"

/* A screen result: image 3 + coverage mask 1 + eccentricity mask 1 + work 4
 * bytes a pixel; + L1 misses 4 with the memory model; + latency 4 timed. */
#define CLI_MEM_RESULT_BPP 9u

#define CLI_MEM_TERMS 8

struct cli_mem_estimate {
	unsigned n;
	struct {
		uint64_t bytes;
		char what[200];   /* "screen 16384x16384 x 2 results (9 + 9 B/pixel)" */
	} term[CLI_MEM_TERMS];
	uint64_t total;
};

/* The default limit: half the physical memory (sysconf), 4 GiB if unknown. */
uint64_t cli_mem_default_limit(void);
/* Parses a size: bytes, or a number with K, M, G or T (powers of 1024;
 * "512M", "1.5G", "4GiB"). Returns 0, or -1 if it is not one or is 0. */
int cli_mem_parse_size(const char *s, uint64_t *bytes);
/* Formats bytes as "12.3 GiB" (B, KiB, MiB, GiB, TiB). */
void cli_mem_format(uint64_t bytes, char *buf, size_t n);

/* Takes "--max-memory SIZE" (or =SIZE) out of argv in place; *limit gets
 * it, else the default. Returns 0 or an exit code (reason printed). */
int cli_mem_take_flag(int *argc, char **argv, uint64_t *limit, FILE *err);

/* Bytes per screen pixel of one job's result. */
uint32_t cli_mem_result_bpp(bool memory_model, bool timed);
/* The texture, its mip chain and the buffers it is loaded through. */
uint64_t cli_mem_texture_bytes(const struct sim_config *cfg);
/* One running simulation's model besides its result (caches, tables,
 * queues), for cfg as run with or without the memory model. */
uint64_t cli_mem_sim_bytes(const struct sim_config *cfg, bool memory_model);

/* run and replay (n_filters = 0) or compare (n_filters filters and the
 * reference), on `threads` render threads. */
void cli_mem_estimate_run(struct cli_mem_estimate *e, const struct sim_config *cfg,
			  unsigned threads, size_t n_filters);
/* sweep: the references (ref_of[p] = reference of point p, SIZE_MAX for
 * none; n_refs of them, all kept) and `threads` points at once; with
 * shared_texture one texture for all points, else one per running point. */
void cli_mem_estimate_sweep(struct cli_mem_estimate *e, const struct sim_config *cfgs,
			    size_t n_points, const size_t *ref_of, size_t n_refs, unsigned threads,
			    bool shared_texture);

/* 0 if e->total <= limit, else -1 with the one-line reason: the estimate,
 * the limit and every term. */
int cli_mem_check(const struct cli_mem_estimate *e, uint64_t limit, char *err, size_t errlen);

#endif

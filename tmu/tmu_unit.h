/*
 * tmu_unit.h — one texture unit in functional mode: footprint, tap plan,
 * execution and counters for a stream of requests.
 *
 * Models: what a texture unit computes for each request, and how much work
 * (probes, lookups, bilinear ops, texel reads) it takes. Leaves out: time
 * (the timed pipeline) and memory (memsim, fed from tmu_unit_last_plan()).
 */
#ifndef TMU_UNIT_H
#define TMU_UNIT_H

#include <stddef.h>
#include <stdint.h>

#include "tmu_plan.h"
#include "tmu_sampler.h"
#include "tmu_stats.h"
#include "tmu_texture.h"

/* One texture request: normalised coordinates and their screen derivatives
 * (normalised units per pixel). */
struct tmu_request {
	double s, t;
	double dsdx, dtdx, dsdy, dtdy;
	uint32_t frame;
};

struct tmu_unit;

/*
 * Creates a unit filtering `tex` (borrowed; must outlive the unit) with the
 * sampler configuration (copied). NULL with a reason on a bad configuration
 * or allocation failure.
 */
struct tmu_unit *tmu_unit_create(const struct tmu_sampler_config *cfg,
				 const struct tmu_texture *tex,
				 char *err, size_t errlen);
void tmu_unit_destroy(struct tmu_unit *u);

/*
 * Plans, executes and counts one request; writes the linear RGBA result.
 * Returns 0, or -1 if the plan could not grow (out of memory).
 */
int tmu_unit_sample(struct tmu_unit *u, const struct tmu_request *req, float rgba[4]);

/* The plan of the last request (valid until the next call). */
const struct tmu_plan *tmu_unit_last_plan(const struct tmu_unit *u);
/* Distinct texels (level, x, y) the last request read. */
uint32_t tmu_unit_last_distinct(const struct tmu_unit *u);
const struct tmu_stats *tmu_unit_stats(const struct tmu_unit *u);

#endif

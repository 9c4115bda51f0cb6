/*
 * edge_spread.h — the edge-spread measurement of docs/filters.md (the
 * multi-ellipse seam): a step edge across u (0 left of u = W/2, 1 right of
 * it) in an R8 texture, sampled by a filter with a footprint whose major
 * axis lies along u (level-0 Jacobian diag(e r_minor, r_minor)); the width
 * is the distance along u between the response's 10% and 90% crossings,
 * each found by bisection to 1e-3 texel. Shared by tests/test_me_seam.c and
 * docs/experiments/edge_spread.c.
 */
#ifndef EDGE_SPREAD_H
#define EDGE_SPREAD_H

#include <stddef.h>

struct edge_spread;

/* A 2048 x 16 step texture and a unit for the filter spec; NULL on a bad
 * spec (the reason in err). */
struct edge_spread *edge_spread_create(const char *spec, char *err, size_t errlen);
void edge_spread_destroy(struct edge_spread *es);
/* Edge width in level-0 texels for eccentricity e (>= 1) and minor radius
 * r_minor; -1 if a sample fails. */
double edge_spread_width(struct edge_spread *es, double e, double r_minor);

#endif

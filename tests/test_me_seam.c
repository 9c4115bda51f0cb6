/* test_me_seam.c — docs/filters.md, "The multi-ellipse seam": the edge-spread
 * width along the major axis (tests/edge_spread.h: a step edge, minor radius
 * 2 texels) per unit of eccentricity, w/e, changes by less than 5% across
 * every step of 0.1 in e from 1 to 64 for the default multi-ellipse filter
 * and its counts and the fixed mode. w itself grows in proportion to e, so a
 * step of 0.1 at e = 1 is a 10% change of w for any filter (the ideal EWA's
 * is 11.6% there); w/e is what a seam breaks. The test fails on the paper's
 * own-derivatives probe (me5:own jumps by 111% at e = 8.1) and passes on the
 * ideal EWA reference. */
#include <math.h>

#include "edge_spread.h"
#include "test.h"

/* The largest relative change of w/e over e = 1, 1.1, ..., 64 and its e. */
static double worst_step(const char *spec, double *at)
{
	char err[300];
	struct edge_spread *es = edge_spread_create(spec, err, sizeof(err));
	if (!es) {
		fprintf(stderr, "  %s: %s\n", spec, err);
		return 1e9;
	}
	double prev = -1, worst = 0;
	*at = 0;
	for (int i = 10; i <= 640; i++) {
		double e = i / 10.0, w = edge_spread_width(es, e, 2.0) / e;
		if (w <= 0) {
			worst = 1e9;
			break;
		}
		if (prev > 0 && fabs(w / prev - 1) > worst) {
			worst = fabs(w / prev - 1);
			*at = e;
		}
		prev = w;
	}
	edge_spread_destroy(es);
	return worst;
}

TEST(me_default_is_continuous_in_eccentricity)
{
	static const char *const specs[] = { "me5", "me3", "me7", "me9", "ewa_ideal" };
	for (size_t i = 0; i < sizeof(specs) / sizeof(specs[0]); i++) {
		double at, w = worst_step(specs[i], &at);
		if (!CHECK(w < 0.05))
			fprintf(stderr, "  %s: w/e changes by %.1f%% at e = %.1f\n", specs[i], w * 100, at);
	}
	/* the seam the default removes: the paper's probe below alpha = 8 */
	double at, w = worst_step("me5:own", &at);
	CHECK(w > 1.0);
	CHECK_NEAR(at, 8.1, 1e-9);
}

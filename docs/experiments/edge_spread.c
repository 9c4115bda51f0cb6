/*
 * edge_spread.c — docs/filters.md, "The multi-ellipse seam": for each filter
 * spec given, the edge-spread width along the major axis (tests/edge_spread.h:
 * a step edge, minor radius 2 texels) at e = 1, 2, 4, 7.9, 8.0, 8.1, 16, 32,
 * 64, and the largest change per 0.1 step of e in 1..64 of w and of w/e.
 * Built and run by docs/experiments/edge_spread.sh.
 */
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include "edge_spread.h"
int main(int argc, char **argv)
{
	char err[300];
	for (int a = 1; a < argc; a++) {
		struct edge_spread *es = edge_spread_create(argv[a], err, sizeof err);
		if (!es) { fprintf(stderr, "%s\n", err); return 1; }
		double prev = -1, wr = 0, wn = 0, er = 0, en = 0;
		for (int i = 10; i <= 640; i++) {
			double e = i / 10.0, w = edge_spread_width(es, e, 2.0);
			if (prev > 0) {
				double d = fabs(w / prev - 1), dn = fabs((w / e) / (prev / (e - 0.1)) - 1);
				if (d > wr) { wr = d; er = e; }
				if (dn > wn) { wn = dn; en = e; }
			}
			prev = w;
		}
		printf("| %s", argv[a]);
		static const double at[] = { 1, 2, 4, 7.9, 8.0, 8.1, 16, 32, 64 };
		for (size_t k = 0; k < sizeof(at) / sizeof(at[0]); k++)
			printf(" | %.2f", edge_spread_width(es, at[k], 2.0));
		printf(" | %.1f%% (e = %.1f) | %.1f%% (e = %.1f) |\n", wr * 100, er, wn * 100, en);
		edge_spread_destroy(es);
	}
	return 0;
}

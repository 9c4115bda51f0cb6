#!/bin/sh
# docs/experiments/edge_spread.sh [SPEC...] — the edge-spread experiment of
# docs/filters.md ("The multi-ellipse seam"): builds docs/experiments/
# edge_spread.c with tests/edge_spread.c against build/libtmusim.a and runs it
# on the given filter specs (default: every multi-ellipse variant, aniso16,
# ewa, ewa_ideal). Run from the repository root after `make`.
set -e
OUT=${OUT:-out/edge_spread}
mkdir -p "$OUT"
${CC:-cc} -std=c11 -O2 -D_XOPEN_SOURCE=700 -Itests -Itmu -Imemsim -Ibase \
	-o "$OUT/edge_spread" docs/experiments/edge_spread.c tests/edge_spread.c \
	build/libtmusim.a -lm -lpthread
[ $# -gt 0 ] || set -- me5 me3 me7 me9 me5:adaptive me5:own me5:demo me5:spatial \
	me5:temporal aniso16 ewa ewa_ideal
echo "| filter | e = 1 | 2 | 4 | 7.9 | 8.0 | 8.1 | 16 | 32 | 64 | largest step of w | of w/e |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
"$OUT/edge_spread" "$@"

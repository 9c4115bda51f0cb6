#!/bin/sh
# docs/experiments/lod.sh — the LOD-formula experiment of docs/filters.md:
# builds docs/experiments/lod.c against the library of `make` (build/) and
# runs it; prints the tables. Run from the repository root after `make`.
set -e
OUT=${OUT:-out/lod}
mkdir -p "$OUT"
${CC:-cc} -std=c11 -O2 -D_XOPEN_SOURCE=700 -Itmu -Imemsim -Ibase -Itraces \
	-o "$OUT/lod" docs/experiments/lod.c build/libtmusim.a -lm -lpthread
"$OUT/lod"

#!/bin/sh
# docs/experiments/capture.sh — the workload table of docs/capture.md for a
# captured trace: requests per frame, bindings, texture footprint; L1 hit
# rate and DRAM bytes per textured pixel for linear vs blocked layouts and
# a 4 KB vs 16 KB L1; the cost and traffic of trilinear, aniso16 and me5 on
# every sampler (the captured filters replaced). Every run replays the whole
# trace without the reference render.
# Usage: sh docs/experiments/capture.sh TRACE [NAME] > table.md
set -eu
TMUSIM=${TMUSIM:-./tmusim}
OUT=${OUT:-/tmp/tmusim-capture-experiment}
[ $# -ge 1 ] || { echo "usage: $0 TRACE [NAME]" >&2; exit 2; }
T=$1
NAME=${2:-$(basename "$T")}
RUN_ARGS=""
. "$(dirname "$0")/lib.sh"
"$TMUSIM" trace info "$T" > "$OUT.info" 2>&1 || { cat "$OUT.info" >&2; exit 1; }
records=$(awk '/^records [0-9]/ { print $2 }' "$OUT.info" | tr -d ';')
frames=$(awk '/^screen / { print $3 }' "$OUT.info")
screen=$(awk '/^screen / { print $2 }' "$OUT.info" | tr -d ',')
ntex=$(awk '/^screen / { print $5 }' "$OUT.info")
nsmp=$(awk '/^  samplers / { print $2 }' "$OUT.info")
kinds=$(sed -n 's/^request kinds: //p' "$OUT.info")
# f3 X: X with 3 decimals; f2 X: with 2
f3() { awk -v x="$1" 'BEGIN { printf "%.3f", x }'; }
f2() { awk -v x="$1" 'BEGIN { printf "%.2f", x }'; }
rp() {
	name=$1; shift
	"$TMUSIM" replay "$T" --quiet --set quality.reference=false --out "$OUT/$name" "$@"
}
rp base
echo "### $NAME"
echo
echo "| figure | value |"
echo "|---|---|"
echo "| screen, frames | $screen, $frames |"
echo "| requests | $records ($(awk -v r="$records" -v f="$frames" 'BEGIN { printf "%.0f", r / f }') per frame) |"
echo "| request kinds | $kinds |"
texlist=$(b=0; while [ "$b" -lt "$ntex" ]; do
	sec=texture; [ "$ntex" -gt 1 ] && sec=binding$b
	r="$OUT/base/report.txt"
	d=$(val "$r" "$sec" depth); [ -n "$d" ] || d=1
	echo "$(awk -v b="$b:" '$1 == "texture" && $2 == b { print $3 }' "$OUT.info") $(val "$r" "$sec" width)x$(val "$r" "$sec" height)$([ "$d" -gt 1 ] && echo "x$d") $(val "$r" "$sec" format)"
	b=$((b + 1))
done | sort | uniq -c | sort -rn | awk '{ printf "%s%d x %s %s %s", sep, $1, $2, $3, $4; sep = ", " }')
echo "| textures ($ntex): count x type, size, format | $texlist |"
echo "| texture footprint (texel bytes, every level) | $(val "$OUT/base/report.txt" layout texture_bytes) B |"
echo "| sampler states | $nsmp: $(awk -F'=' '/^  set sampler[0-9]*\.filter=/ { printf "%s%s", sep, $2; sep = ", " }' "$OUT.info") |"
echo "| captured filters: cost per textured pixel | $(f2 "$(val "$OUT/base/report.txt" workload cost_per_pixel.mean)") bilinear ops |"
echo
echo "| layout | L1 | L1 hit rate | DRAM B/px |"
echo "|---|---|---|---|"
for layout in linear blocked; do
	for kb in 4 16; do
		rp "m-$layout-$kb" --set layout.kind=$layout --set l1.size_kb=$kb
		r="$OUT/m-$layout-$kb/report.txt"
		echo "| $layout | $kb KB | $(f3 "$(val "$r" l1 hit_rate)") | $(f2 "$(val "$r" dram bytes_per_pixel)") |"
	done
done
echo
echo "| filter (every sampler) | cost per textured pixel (bilinear ops) | L1 hit rate | DRAM B/px |"
echo "|---|---|---|---|"
for f in trilinear aniso16 me5; do
	sets="--set sampler.filter=$f"
	k=1
	while [ "$k" -lt "$nsmp" ]; do sets="$sets --set sampler$k.filter=$f"; k=$((k + 1)); done
	# shellcheck disable=SC2086
	rp "f-$f" $sets
	r="$OUT/f-$f/report.txt"
	echo "| $f | $(f2 "$(val "$r" workload cost_per_pixel.mean)") | $(f3 "$(val "$r" l1 hit_rate)") | $(f2 "$(val "$r" dram bytes_per_pixel)") |"
done

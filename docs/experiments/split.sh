#!/bin/sh
# docs/experiments/split.sh — the error a replay split by frames leaves
# (docs/performance.md "Replays split by frames"): a 16-frame trace of the
# plane (the camera moving scene.move a frame) replayed whole, then split
# into 4 and 8 jobs with 0, 1 and 2 warm-up frames and merged; prints each
# merged figure's difference from the whole replay. MODE=timed adds the
# cycles (slower); ARGS are every replay's options (ARGS="--set
# l2.size_kb=8192": an L2 that holds several frames' texels, where the
# warm-up matters most). Usage: sh docs/experiments/split.sh > table.md
set -eu
TMUSIM=${TMUSIM:-./tmusim}
OUT=${OUT:-/tmp/tmusim-split-experiment}
MODE=${MODE:-functional}
FRAMES=${FRAMES:-16}
ARGS=${ARGS:-}
rm -rf "$OUT"
mkdir -p "$OUT"
. "$(dirname "$0")/lib.sh"
"$TMUSIM" trace gen --quiet --frames "$FRAMES" --width 512 --height 384 -o "$OUT/t.tmt" >/dev/null
# shellcheck disable=SC2086
"$TMUSIM" replay "$OUT/t.tmt" --quiet --mode "$MODE" $ARGS --set quality.reference=false \
	--set out.images=false --out "$OUT/whole" >/dev/null
figures="l1 misses|l2 misses|dram bytes|dram row_hits"
[ "$MODE" = timed ] && figures="$figures|timing cycles"
row() {  # row LABEL REPORT
	printf "| %s |" "$1"
	echo "$figures" | tr '|' '\n' | while read -r s k; do
		w=$(val "$OUT/whole/report.txt" "$s" "$k")
		v=$(val "$2" "$s" "$k")
		if [ "$2" = "$OUT/whole/report.txt" ]; then
			printf " %s |" "$w"
		else
			awk -v w="$w" -v v="$v" 'BEGIN { printf " %+d (%+.4f%%) |", v - w, w ? 100 * (v - w) / w : 0 }'
		fi
	done
	printf "\n"
}
printf "| run (%s, %s frames, 512x384 me5 %s) |" "$MODE" "$FRAMES" "$ARGS"
echo "$figures" | tr '|' '\n' | while read -r s k; do printf " %s.%s |" "$s" "$k"; done
printf "\n|---|"
echo "$figures" | tr '|' '\n' | while read -r _; do printf -- "---|"; done
printf "\n"
row "whole replay" "$OUT/whole/report.txt"
for k in 4 8; do
	for w in 0 1 2 "$FRAMES"; do
		d="$OUT/split-$k-$w"
		# shellcheck disable=SC2086
		"$TMUSIM" replay "$OUT/t.tmt" --mode "$MODE" $ARGS --set quality.reference=false --split "$k" \
			--warmup "$w" --emit-jobs "$OUT/jobs-$k-$w.sh" --out "$d" >/dev/null
		sh "$OUT/jobs-$k-$w.sh"
		"$TMUSIM" merge "$d" >/dev/null
		row "$k jobs, warm-up $w" "$d/merged/report.txt"
	done
done

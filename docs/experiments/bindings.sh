#!/bin/sh
# docs/experiments/bindings.sh — the textures-per-pixel experiment of
# docs/memory.md: L1 hit rate and DRAM bytes per pixel for 1, 2, 4 and 6
# bindings sampled per pixel (docs/experiments/bindings.ini), linear vs
# blocked layout, L1 of 2..64 KB. One sweep (48 points); prints the table
# and leaves the plot in $OUT/sweep.svg (docs/img/bindings-l1.svg is a copy).
# Usage: sh docs/experiments/bindings.sh > table.md
set -eu
TMUSIM=${TMUSIM:-./tmusim}
OUT=${OUT:-/tmp/tmusim-bindings-experiment}
"$TMUSIM" sweep --quiet --config docs/experiments/bindings.ini --width 512 --height 384 \
	--set quality.reference=false --set l1.size_kb=2,4,8,16,32,64 \
	--set scene.material_bindings=1,2,4,6 --set layout.kind=linear,blocked \
	--plot-y l1.hit_rate --out "$OUT" >/dev/null 2>&1
# the columns by name, so the table does not depend on their order
awk -F, '
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
{
	kb = $c["l1.size_kb"]; n = $c["scene.material_bindings"]; l = $c["layout.kind"]
	hit[kb, n, l] = $c["l1.hit_rate"]; if (kb == 16) dram[n, l] = $c["dram.bytes_per_pixel"]
	if (!(kb in seen)) { seen[kb] = 1; kbs[++nk] = kb }
}
END {
	printf "| textures per pixel | layout |"
	for (i = 1; i <= nk; i++) printf " L1 %s KB |", kbs[i]
	printf " DRAM B/px (16 KB L1) |\n|---|---|"
	for (i = 1; i <= nk + 1; i++) printf "---|"
	printf "\n"
	split("1 2 4 6", ns, " ")
	split("linear blocked", ls, " ")
	for (a = 1; a <= 4; a++) for (b = 1; b <= 2; b++) {
		printf "| %s | %s |", ns[a], ls[b]
		for (i = 1; i <= nk; i++) printf " %.3f |", hit[kbs[i], ns[a], ls[b]]
		printf " %.2f |\n", dram[ns[a], ls[b]]
	}
}' "$OUT/sweep.csv"

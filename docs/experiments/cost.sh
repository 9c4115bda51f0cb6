#!/bin/sh
# docs/experiments/cost.sh — the paper's cost comparison (docs/filters.md,
# "Cost models"): the multi-ellipse filters and aniso16 on the texture unit
# (hardware costing) against EWA as a shader (one texelFetch per texel plus
# ALU: workload.cost_model = shader), cycles per pixel in the timed pipeline
# on the same memory system, with the quality by eccentricity band.
# Usage: sh docs/experiments/cost.sh > table.md
set -eu
TMUSIM=${TMUSIM:-./tmusim}
OUT=${OUT:-/tmp/tmusim-cost-experiment}
ARGS=${ARGS:-"--width 512 --height 384"}
mkdir -p "$OUT"
. "$(dirname "$0")/lib.sh"
echo "| filter | costed as | cost per pixel | cycles per pixel | perfect-memory cycles per pixel | PSNR e < 8 | 8-16 | > 16 |"
echo "|---|---|---|---|---|---|---|---|"
row() {   # NAME FILTER MODEL [ALU]
	# shellcheck disable=SC2086
	"$TMUSIM" run --quiet $ARGS --filter "$2" --mode timed --set workload.cost_model="$3" \
		--set workload.alu_per_texel="${4:-1}" --set out.images=false --out "$OUT/$1"
	r="$OUT/$1/report.txt"
	px=$(val "$r" screen covered_pixels)
	printf '| %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n' "$2" "$3${4:+, alu $4}" \
		"$(val "$r" workload cost_per_pixel.mean)" "$(val "$r" timing cycles_per_pixel)" \
		"$(awk -v c="$(val "$r" timing perfect_memory_cycles)" -v p="$px" 'BEGIN { print c / p }')" \
		"$(val "$r" quality e1_8_psnr_db)" "$(val "$r" quality e8_16_psnr_db)" \
		"$(val "$r" quality e16_inf_psnr_db)"
}
row aniso16 aniso16 hardware
row me3 me3 hardware
row me5 me5 hardware
row me7 me7 hardware
row ewa_hw ewa hardware
row ewa_shader ewa shader 1
row ewa_shader4 ewa shader 4

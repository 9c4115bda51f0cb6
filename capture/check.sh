#!/usr/bin/env bash
# capture/check.sh — `make capture-check`: the capture path end to end.
# Builds the driver (capture/setup.sh), captures one glmark2 frame, converts
# it (tmusim trace import --capture), replays it with --check-colours and
# fails below 60 dB against softpipe's colours.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
TMUSIM=${TMUSIM:-$repo/tmusim}
out=${CAPTURE_CHECK_DIR:-$repo/build/capture-check}
start=$(date +%s)

"$here/setup.sh" >/dev/null
mkdir -p "$out"
rm -rf "$out/capture"
# frame 1 of glmark2's texture scene (trilinear: the mipmapped crate on a cube)
if ! "$here/tmusim-capture" --frames 1-1 --keep "$out/capture" -o "$out/capture.tmt" -- \
	glmark2 -s 400x300 -b texture:texture-filter=mipmap:nframes=2 >"$out/capture.log" 2>&1; then
	cat "$out/capture.log" >&2
	echo "capture-check: the capture or its conversion failed (log above)" >&2
	exit 1
fi
grep "^wrote" "$out/capture.log" | sed 's/^/capture-check: /'
"$TMUSIM" replay "$out/capture.tmt" --check-colours --quiet --out "$out/replay"
cat "$out/replay/colours.txt"
# the goal of docs/capture.md: at least 60 dB on trilinear requests
psnr=$(awk '$1 == "all" { print $5 }' "$out/replay/colours.txt")
case $psnr in exact) ;; *)
	awk -v p="$psnr" 'BEGIN { exit !(p + 0 >= 60) }' ||
		{ echo "capture-check: PSNR against softpipe $psnr dB, below 60" >&2; exit 1; } ;;
esac
echo "capture-check: done in $(( $(date +%s) - start )) s (PSNR against softpipe: $psnr)"

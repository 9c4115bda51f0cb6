#!/usr/bin/env bash
# capture/check.sh — `make capture-check`: the capture path end to end.
# Builds the driver (capture/setup.sh), captures one glmark2 frame, prints
# its record counts, converts it with `tmusim trace import --capture` and
# replays it with `tmusim replay --check-colours` once those exist.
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
	if grep -q "capture empty\|no instrumented\|program not found" "$out/capture.log"; then
		cat "$out/capture.log" >&2; exit 1
	fi
	converted=0
else
	converted=1
fi
python3 - "$out/capture/capture.tmc" <<'PY'
import struct, sys
n = {1: 0, 2: 0, 3: 0, 4: 0, 5: 0}; lanes = 0
with open(sys.argv[1], 'rb') as f:
    assert f.read(16)[:8] == b'TMUSIMC\0'
    while True:
        h = f.read(8)
        if len(h) < 8: break
        tag, size = struct.unpack('<II', h)
        d = f.read(size)
        n[tag] += 1
        if tag == 5: lanes += bin(d[17]).count('1')
print('capture-check: %d frames, %d draws, %d textures, %d samplers, %d quads, %d lanes'
      % (n[1], n[2], n[3], n[4], n[5], lanes))
PY
if [ $converted = 0 ]; then
	echo "capture-check: not converted (tmusim trace import --capture not there yet?): $(tail -1 "$out/capture.log")" >&2
	echo "capture-check: the capture is kept in $out/capture"
elif "$TMUSIM" replay --help 2>&1 | grep -q -- --check-colours; then
	"$TMUSIM" replay --check-colours "$out/capture.tmt"
else
	echo "capture-check: converted to $out/capture.tmt; tmusim replay --check-colours not available yet"
fi
echo "capture-check: done in $(( $(date +%s) - start )) s"

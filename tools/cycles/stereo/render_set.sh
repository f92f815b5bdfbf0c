#!/usr/bin/env bash
# Plans and path-traces the stereo validation set: subsets a, b, c (one rig and one
# marker layout each), FRAMES frames each, frame i of every subset before frame i+1 so
# that a partial render covers every rig and condition. Resumable: rendered frames are
# skipped. Usage: tools/cycles/stereo/render_set.sh OUT_DIR [FRAMES=72] [THREADS=2] [SAMPLES=12]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$1"; frames="${2:-72}"; threads="${3:-2}"; samples="${4:-12}"
for s in a b c; do
  [[ -f "$out/$s/plan.json" ]] || /usr/bin/python3 "$here/plan.py" --subset "$s" --frames "$frames" --seed 1 --samples "$samples" --out "$out/$s"
done
for ((i = 0; i < frames; i++)); do
  for s in a b c; do
    blender -b -t "$threads" -P "$here/render_pair.py" -- --set "$out/$s" --first "$i" --count 1 2>&1 | grep -E "^frame|Error|Traceback" || true
  done
done

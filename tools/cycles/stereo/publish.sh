#!/usr/bin/env bash
# Copies a rendered stereo set (render_set.sh's OUT_DIR) into the repository: for every
# subset its stereo.yaml, marker.json, plan.json, truth.json and the images truth.json
# lists. Usage: tools/cycles/stereo/publish.sh SRC_DIR DEST_DIR
set -euo pipefail
src="$1"; dst="$2"
for d in "$src"/*/; do
  s=$(basename "$d")
  [[ -f "$d/truth.json" ]] || continue
  mkdir -p "$dst/$s/left" "$dst/$s/right"
  cp "$d/stereo.yaml" "$d/marker.json" "$d/plan.json" "$d/truth.json" "$d/frame_conditions.json" "$dst/$s/"
  /usr/bin/python3 - "$d" "$dst/$s" <<'PY'
import json, os, shutil, sys
src, dst = sys.argv[1], sys.argv[2]
for f in json.load(open(os.path.join(src, "truth.json")))["frames"]:
    for k in ("left", "right"):
        shutil.copyfile(os.path.join(src, f[k]), os.path.join(dst, f[k]))
PY
done
du -sh "$dst"

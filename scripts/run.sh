#!/usr/bin/env bash
# Sets everything up and runs vdock's main job. Until the docking simulator lands this
# is `vdock estimate` on the example stereo pair shipped under data/example/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/vdock estimate --calib data/example/stereo.yaml --marker data/example/marker.json \
  --left data/example/L.png --right data/example/R.png

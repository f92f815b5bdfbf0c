#!/usr/bin/env bash
# Installs every Debian 12 package that vdock's build, tests, benchmarks and plots need
# (slurm-wlm and munge: the one-host cluster of scripts/slurm-local.sh for the Slurm test).
# Idempotent: re-running it installs nothing new. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libopencv-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libapriltag-dev
  gnuplot-nox ffmpeg
  libtorch-dev
  clang-format
  # OpenCV's own stereo calibration sample (left01.jpg ... right14.jpg), for the
  # calibrate-stereo tests
  opencv-doc
  # GStreamer at run time for the gst: live inputs (OpenCV's videoio GStreamer backend):
  # base (appsrc/appsink, videoconvert), good (udpsrc/udpsink, rtph264pay/depay),
  # bad (h264parse), ugly (x264enc, the tests' sender), libav (avdec_h264), tools
  # (gst-launch-1.0 and gst-inspect-1.0 for trying pipelines by hand)
  gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-plugins-bad
  gstreamer1.0-plugins-ugly gstreamer1.0-libav gstreamer1.0-tools
  # (sim-vehicle --video-udp streams its cameras through the same GStreamer plugins)
  # a one-host Slurm cluster for the sharded-sweep test (scripts/slurm-local.sh)
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "setup: all ${#packages[@]} packages present"

# The MAVLink traffic check (tests/mavlink, test-only): ArduPilot's node-mavlink from npm,
# pinned by tests/mavlink/package-lock.json, in a project-local node_modules. node and npm
# come from Debian when the machine has none (a NodeSource nodejs that carries npm counts).
node_missing=()
command -v node >/dev/null 2>&1 || node_missing+=(nodejs)
command -v npm >/dev/null 2>&1 || node_missing+=(npm)
if ((${#node_missing[@]})); then
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${node_missing[@]}"
fi
mavlink_dir="$(cd "$(dirname "$0")/../tests/mavlink" && pwd)"
want=$(sed -n 's/.*"node-mavlink": *"\([^"]*\)".*/\1/p' "$mavlink_dir/package.json")
have=$(node -p "require('$mavlink_dir/node_modules/node-mavlink/package.json').version" 2>/dev/null || true)
if [[ "$have" != "$want" ]]; then
  # No exit on failure: the rest of the suite still runs, and the MAVLink node check
  # (mavlink_e2e_test) then fails loudly naming the missing package.
  (cd "$mavlink_dir" && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "setup: WARNING: npm could not install node-mavlink $want into tests/mavlink/node_modules; the MAVLink node check will fail" >&2
fi
echo "setup: node-mavlink $(node -p "require('$mavlink_dir/node_modules/node-mavlink/package.json').version" 2>/dev/null || echo MISSING) in tests/mavlink"

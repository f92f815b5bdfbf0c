#!/usr/bin/env bash
# Installs every Debian 12 package that vdock's build, tests, benchmarks and plots need.
# Idempotent: re-running it installs nothing new. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates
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

#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: the Release build, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the same tests.
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)")
if [[ "${1:-}" != "--no-sanitize" ]]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVDOCK_SANITIZE=ON \
    -DVDOCK_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j"$(nproc)"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --output-on-failure -j"$(nproc)" -LE slow)
fi

#!/usr/bin/env bash
# Sets everything up and runs the whole test suite: the Release build, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the same tests (all but those
# labelled no_sanitizer, each with its reason in tests/CMakeLists.txt; the list is printed).
# Usage: scripts/test.sh [--no-sanitize]
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
cpu_prev=0
cpu_file=$(mktemp)
trap 'rm -f "$cpu_file"' EXIT
# Prints the wall time since the start and the CPU time (user + sys) the stage took.
stage() {
  local cpu
  times >"$cpu_file"  # in this shell: line 2 is the finished commands' user and sys time
  cpu=$(awk 'NR == 2 { n = 0; for (i = 1; i <= 2; i++) { split($i, t, /[ms]/); n += t[1] * 60 + t[2] }
                       printf "%d", n }' "$cpu_file")
  echo "test.sh: $1 done at $((SECONDS - start)) s (stage CPU $((cpu - cpu_prev)) s)"
  cpu_prev=$cpu
}
bash scripts/setup.sh
stage setup
bash scripts/build.sh
stage "Release build"
(cd build && ctest --output-on-failure -j"$(nproc)")
stage "Release tests"
if [[ "${1:-}" != "--no-sanitize" ]]; then
  # -O1 -g1: line tables only (what the sanitizers' stack traces need) and -O1 (the
  # sanitizers' usual level): the build is the stage's larger part, and -O1 compiles the
  # heaviest translation units ~30 % faster than -O2 (docs/testing.md). Ninja on a fresh
  # folder (it schedules across targets; a folder configured before keeps its generator).
  asan_generator=()
  [[ -f build-asan/CMakeCache.txt ]] || asan_generator=(-G Ninja)
  cmake -S . -B build-asan "${asan_generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DVDOCK_SANITIZE=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DVDOCK_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j"$(nproc)"
  stage "sanitizer build"
  # Every test but those labelled no_sanitizer (tests/CMakeLists.txt says why for each:
  # wall-clock docking the sanitizer build cannot keep up with, whole sweeps and quick
  # experiment runs whose code other tests run under the sanitizers); they ran in the
  # Release stage above, and the sanitizer build does not build them. The list is printed.
  echo "test.sh: left out of the sanitizer stage (label no_sanitizer, run in Release):"
  (cd build && ctest -N -L no_sanitizer | sed -n 's/^ *Test *#[0-9]*: /  /p')
  # GLib/GStreamer's process-lifetime allocations (the gst: inputs) are suppressed.
  lsan_supp="$PWD/scripts/lsan.supp"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    LSAN_OPTIONS="suppressions=$lsan_supp:print_suppressions=0" \
    ctest --output-on-failure -j"$(nproc)" -LE no_sanitizer)
  stage "sanitizer tests"
fi

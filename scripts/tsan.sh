#!/usr/bin/env bash
# Builds the SLAM tests with ThreadSanitizer into ./build-tsan and runs the threaded pipeline
# tests under it: local mapping in its own thread (System.*, RunCommand.*), loop closing and
# its global BA in their own threads on the short rendered loop
# (LoopClosing.ClosesTheLoopInItsOwnThread), a map reset with keyframes queued for loop
# closing (LoopClosingReset.*) and the HGI thread's frame feed (HgiFrameFeed.*). Exits
# non-zero on any TSAN report. The TSAN build of the library takes long on 2 cores: it is
# niced and builds only the SLAM test binary (and the executable it depends on).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-tsan}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHGI_SANITIZE=thread \
  -DHGI_BUILD_BENCHMARKS=OFF >/dev/null
nice -n 10 cmake --build "$BUILD_DIR" --target hgi_slam_test -j "${JOBS:-2}"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$(pwd)/scripts/tsan.supp ${TSAN_OPTIONS:-}"
DEFAULT_FILTER="System.*:RunCommand.*:LoopClosing.ClosesTheLoopInItsOwnThread:LoopClosingReset.*:HgiFrameFeed.*"
nice -n 10 "$BUILD_DIR/tests/hgi_slam_test" --gtest_filter="${FILTER:-$DEFAULT_FILTER}"

#!/usr/bin/env bash
# Builds the SLAM tests with ThreadSanitizer into ./build-tsan and runs the threaded pipeline
# tests (local mapping in its own thread) under it. Exits non-zero on any TSAN report.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-tsan}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHGI_SANITIZE=thread \
  -DHGI_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD_DIR" --target hgi_slam_test -j "${JOBS:-2}"
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
"$BUILD_DIR/tests/hgi_slam_test" --gtest_filter="${FILTER:-System.*:RunCommand.*}"

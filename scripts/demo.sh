#!/usr/bin/env bash
# The main job: installs, builds, and runs the demo on data the project makes itself.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/hgi_slam demo --out "${1:-demo_out}"

#!/usr/bin/env bash
# The main job: installs, builds, and runs the demo on data the project makes itself: renders a
# two-lap loop through the synthetic city, trains a small vocabulary on a separate training
# render (first time only; cached in the output folder), runs the SLAM with loop closing and
# prints the ATE and the loops; the report is OUT/run/report.html.
#   bash scripts/demo.sh [OUT [demo options...]]     (default OUT: demo_out; e.g. --loop hgi)
set -euo pipefail
cd "$(dirname "$0")/.."
# The learned models when the shared folder is beside the clone (as scripts/test.sh does);
# without them the demo runs the model-free fallbacks (SIFT, spectral residual) and says so.
if [ -z "${HGI_MODELS:-}" ] && [ -d ../shared/models ]; then
  HGI_MODELS="$(cd ../shared/models && pwd)"
  export HGI_MODELS
fi
bash scripts/build.sh
bash scripts/saliency_copies.sh
out=${1:-demo_out}
[ $# -gt 0 ] && shift
./build/src/hgi_slam demo --out "$out" "$@"

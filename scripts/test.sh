#!/usr/bin/env bash
# Installs, builds and runs every test. Tests that need the shared data or models read
# HGI_DATA and HGI_MODELS (set here when ../shared exists) and skip with a message otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
here=$(pwd)
if [ -z "${HGI_DATA:-}" ] && [ -d "$here/../shared/data" ]; then export HGI_DATA="$here/../shared/data"; fi
if [ -z "${HGI_MODELS:-}" ] && [ -d "$here/../shared/models" ]; then export HGI_MODELS="$here/../shared/models"; fi
# The libtorch SuperPoint files are build outputs (tools/make_superpoint_torch.sh writes them).
if [ -z "${HGI_TORCH_MODELS:-}" ] && [ -f "$here/${BUILD_DIR:-build}/models/superpoint_v1_int8.pt" ]; then
  export HGI_TORCH_MODELS="$here/${BUILD_DIR:-build}/models"
fi
echo "HGI_DATA=${HGI_DATA:-<unset>} HGI_MODELS=${HGI_MODELS:-<unset>} HGI_TORCH_MODELS=${HGI_TORCH_MODELS:-<unset>}"
bash scripts/build.sh
bash scripts/saliency_copies.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "${JOBS:-2}" --timeout 600

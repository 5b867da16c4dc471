#!/usr/bin/env bash
# Writes the resized saliency copies into the build's models folder when they are missing and
# can be made (the shared model in HGI_MODELS or ../shared/models, python3-onnx and
# python3-opencv): they are build outputs, made in seconds by tools/make_saliency_models.sh.
# Without them hgi-slam runs the 640x480 original (slower, same loop figures, docs/BENCHMARKS.md).
#   bash scripts/saliency_copies.sh        (used by scripts/test.sh and scripts/demo.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
models=${HGI_MODELS:-../shared/models}
out="$(pwd)/${BUILD_DIR:-build}/models"
[ -f "$models/attention_center_saliency.onnx" ] || exit 0
[ -f "$out/attention_center_saliency_320x96.onnx" ] && exit 0
/usr/bin/python3 -c "import onnx, cv2" 2>/dev/null || exit 0
HGI_MODELS=$models bash tools/make_saliency_models.sh "$out" >/dev/null ||
  echo "resized saliency copies not made (tools/make_saliency_models.sh failed); the original runs"

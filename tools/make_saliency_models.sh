#!/usr/bin/env bash
# Writes the resized copies of the attention-centre saliency model that hgi-slam looks for
# (attention_center_saliency_<W>x<H>.onnx, see HGI.Saliency.width in docs/FEATURES.md): for
# each input width, the canvas of the KITTI aspect (1241x376, also that of the half-resolution
# renders) and of the EuRoC aspect (752x480), with the height rounded as hgi-slam rounds it.
#   bash tools/make_saliency_models.sh [OUT_DIR [WIDTH ...]]   (default build/models, 640 480 320)
# Needs ../shared/models (or HGI_MODELS) and python3-onnx, python3-opencv (Debian packages).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/models}
shift || true
widths=("$@")
[ ${#widths[@]} -gt 0 ] || widths=(640 480 320)
models=${HGI_MODELS:-../shared/models}
mkdir -p "$out"
for w in "${widths[@]}"; do
  for aspect in 1241x376 752x480; do
    iw=${aspect%x*} ih=${aspect#*x}
    # Nearest multiple of 32 of the letterboxed height, at least 32 (ResizedSaliencyInput).
    h=$(( (w * ih * 2 + iw * 32) / (iw * 64) * 32 ))
    [ "$h" -ge 32 ] || h=32
    [ "$w" = 640 ] && [ "$h" = 480 ] && continue  # the original itself
    /usr/bin/python3 tools/resize_saliency_onnx.py --onnx "$models/attention_center_saliency.onnx" \
      --height "$h" --width "$w" --out "$out/attention_center_saliency_${w}x${h}.onnx"
  done
done
echo "hgi-slam finds them in $out when it is \$HGI_TORCH_MODELS or the build's models folder"

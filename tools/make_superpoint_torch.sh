#!/usr/bin/env bash
# Writes the float and int8 (calibrated, then fine-tuned against float) SuperPoint TorchScript
# files used by the libtorch engines (and the resized saliency models,
# tools/make_saliency_models.sh), with the calibration set of docs/BENCHMARKS.md: training
# renders (seeds 1001 and 1002, never the seed-1 evaluation renders) and real EuRoC /
# churchill frames that no accuracy figure uses.
#   bash tools/make_superpoint_torch.sh [OUT_DIR [EXPORT_OPTION...]]   (default build/models)
# EXPORT_OPTIONs go to tools/export_superpoint_torch.py, e.g. --finetune-steps 300.
# Needs a build (build/src/hgi_slam), ../shared/data and ../shared/models (or HGI_DATA and
# HGI_MODELS), and HGI_TORCH_TOOLS=1 bash scripts/install_deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/models}
shift $(( $# > 0 ? 1 : 0 ))
data=${HGI_DATA:-../shared/data}
models=${HGI_MODELS:-../shared/models}
hgi=${HGI_SLAM:-build/src/hgi_slam}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
k=$data/kitti
"$hgi" sim --shape eight --seed 1001 --out "$scratch/eight" --only $(seq -s' ' 0 15 600) >/dev/null
"$hgi" sim --poses "$k/poses/03.txt" --times "$k/times/03.txt" --calib "$k/calib/03.txt" \
    --seed 1002 --out "$scratch/k03" --only $(seq -s' ' 0 40 800) >/dev/null
/usr/bin/python3 tools/export_superpoint_torch.py --onnx "$models/superpoint_v1.onnx" --out "$out" \
    --calibration "$scratch"/eight/sequences/00/image_0/*.png "$scratch"/k03/sequences/03/image_0/*.png \
    $(ls "$data"/euroc_v101_micro/mav0/cam0/data/*.png | awk 'NR%5==1') \
    "$data"/homography/churchill/*.ppm "$@"
# The resized saliency models are derived models too (no torch needed for them).
bash tools/make_saliency_models.sh "$out"
echo "use them with: export HGI_TORCH_MODELS=$out"

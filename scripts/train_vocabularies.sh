#!/usr/bin/env bash
# Trains the default bag-of-words vocabularies from sequences the project renders itself
# (`hgi_slam sim`), so the demo and the tests need no downloaded file. Usage:
#   bash scripts/train_vocabularies.sh [OUT_DIR]        (default: build/vocabularies)
# The training renders drive the figure-eight and out-and-back shapes through worlds of seeds
# 1001-1003: other trajectories and other cities than the ones evaluated on (the KITTI
# trajectories, the demo's loop with seed 7, the tests' loop with seed 1).
# Writes orb.hgivoc, salient.hgivoc, sift.hgivoc and, when $HGI_MODELS holds the SuperPoint
# model, superpoint.hgivoc. MAX_IMAGES (default 1500) caps the frames each vocabulary uses.
# TYPES (default "orb salient sift superpoint") picks the types; SUPERPOINT_WIDTH sets the
# SuperPoint working width of the superpoint vocabulary (default: HGI.SuperPoint.width, 512).
# Vocabularies trained on real images of the kind you run on are better: docs/VOCABULARIES.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/vocabularies}
max_images=${MAX_IMAGES:-1500}
hgi=./build/src/hgi_slam
[ -x "$hgi" ] || bash scripts/build.sh
renders="$out/renders"
mkdir -p "$renders"
inputs=()
for spec in "eight 1001" "reverse 1002" "eight 1003"; do
  read -r shape seed <<<"$spec"
  dir="$renders/$shape-$seed"
  [ -d "$dir/sequences/00/image_0" ] || "$hgi" sim --shape "$shape" --laps 1 --seed "$seed" --out "$dir"
  inputs+=("$dir/sequences/00")
done
types=${TYPES:-orb salient sift superpoint}
width_args=()
[ -n "${SUPERPOINT_WIDTH:-}" ] && width_args=(--width "$SUPERPOINT_WIDTH")
train() {  # type, output name, extra arguments
  local type=$1 name=$2
  shift 2
  case " $types " in *" $type "*) ;; *) return 0 ;; esac
  "$hgi" vocab train --type "$type" "${inputs[@]}" --max-images "$max_images" --out "$out/$name" "$@"
}
train orb orb.hgivoc
train salient salient.hgivoc
train sift sift.hgivoc
if [ -f "${HGI_MODELS:-/nonexistent}/superpoint_v1.onnx" ]; then
  train superpoint superpoint.hgivoc "${width_args[@]}"
else
  echo "no SuperPoint model in \$HGI_MODELS: superpoint.hgivoc not trained (sift.hgivoc serves the SIFT fallback)"
fi
for v in "$out"/*.hgivoc; do "$hgi" vocab info "$v" | sed -n '1p;3,6p'; done

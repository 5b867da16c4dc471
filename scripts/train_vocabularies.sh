#!/usr/bin/env bash
# Trains the default bag-of-words vocabularies from images the project makes itself, so the
# demo and the tests need no downloaded file. Usage:
#   bash scripts/train_vocabularies.sh [OUT_DIR] [--with-stand-ins]
# OUT_DIR defaults to build/vocabularies. SCENES (default 1000) sets how many synthetic scenes
# are generated; their seeds (1,000,000 on) differ from those tests and evaluations use.
#
# orb.hgivoc is trained with cv::ORB (ORB-SLAM2 settings), k 10, L 6. The SuperPoint and
# salient extractors are not wired in yet; --with-stand-ins also trains superpoint.hgivoc and
# salient.hgivoc from their OpenCV stand-ins (see src/hgi/bow/stand_in_features.h), which are
# only good for trying the pipeline out. Better vocabularies come from real images of the kind
# you will run on: see docs/VOCABULARIES.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=build/vocabularies
stand_ins=0
for arg in "$@"; do
  case "$arg" in
    --with-stand-ins) stand_ins=1 ;;
    *) out="$arg" ;;
  esac
done
scenes=${SCENES:-1000}
hgi=./build/src/hgi_slam
[ -x "$hgi" ] || bash scripts/build.sh
mkdir -p "$out"
"$hgi" vocab train --type orb --synthetic "$scenes" --out "$out/orb.hgivoc"
if [ "$stand_ins" = 1 ]; then
  "$hgi" vocab train --type salient --synthetic "$scenes" --out "$out/salient.hgivoc"
  "$hgi" vocab train --type superpoint --synthetic "$scenes" --out "$out/superpoint.hgivoc"
fi
for v in "$out"/*.hgivoc; do "$hgi" vocab info "$v" | sed -n '1p;3,6p'; done

#!/usr/bin/env bash
# Prints, as a Markdown table, how many query frames of KITTI sequences have a ground-truth loop
# (DESIGN.md section 5) for several radii, with and without the 30 m travel condition.
#   HGI_DATA=../shared/data bash scripts/loop_gt_table.sh [SEQUENCES...]
# Needs a built hgi_slam (BUILD_DIR, default build) and $HGI_DATA/kitti/poses/NN.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${BUILD_DIR:-build}/src/hgi_slam"
poses="${HGI_DATA:?set HGI_DATA to the shared data folder}/kitti/poses"
[ -x "$exe" ] || { echo "error: $exe not built (bash scripts/build.sh)" >&2; exit 2; }
sequences=("$@")
[ ${#sequences[@]} -gt 0 ] || sequences=(00 05 06 07)
radii=(4 5 6)
gap=50
travel=30

header="| sequence | frames |"
rule="| --- | ---: |"
for r in "${radii[@]}"; do
  header+=" ${r} m, travel >= ${travel} m | ${r} m, gap only |"
  rule+=" ---: | ---: |"
done
echo "$header"
echo "$rule"
for s in "${sequences[@]}"; do
  file="$poses/$s.txt"
  row="| $s | $(grep -c . "$file") |"
  for r in "${radii[@]}"; do
    with=$("$exe" eval loop-gt "$file" --radius "$r" --min-gap "$gap" --min-travel "$travel" --count)
    without=$("$exe" eval loop-gt "$file" --radius "$r" --min-gap "$gap" --min-travel 0 --count)
    row+=" $with | $without |"
  done
  echo "$row"
done

#!/usr/bin/env bash
# Reproduces the loop-detection tables of docs/LOOPS.md (the paper's Tables I-II layout):
# renders the KITTI trajectories with `hgi_slam sim` (seed 1, half resolution: the evaluation
# renders), runs the four detectors on each with `hgi_slam loops --mode all` and writes the
# table to docs/LOOPS_TABLE.md and the PR curves to docs/images/loops/.
#
#   bash scripts/reproduce_loops.sh [NN ...]        (default: 06 07 05 00 02 09 08)
#
# Environment:
#   RENDERS   folder of renders kNN/ (KITTI layout), reused when present   (/tmp/hgi-renders)
#   OUT       folder for the `loops` outputs, one NN/ each                  (/tmp/hgi-loops)
#   VOCAB     folder with orb, superpoint (or sift) and salient .hgivoc      (build/vocabularies;
#             made by scripts/train_vocabularies.sh when absent)
#   WIDTH     SuperPoint working width (default 320, chosen in docs/LOOPS.md)
#   KITTI     a real KITTI odometry folder (sequences/NN, poses/NN.txt): used instead of renders
#   EUROC     real EuRoC sequence folders (space-separated, each holding mav0/), run after KITTI
#   LOOPS_ARGS extra arguments for `hgi_slam loops` (thresholds, --max-frames, ...)
#   DOCS      where the table and figures go                                 (docs)
#   SKIP_DONE 1: a sequence whose OUT/NN/table.md exists is not run again (its earlier run,
#             same arguments, goes into the table): one table from runs made one at a time
# Each table ends with the averages over the sequences (scripts/loop_table_averages.py): once
# without KITTI 08 (the six sequences with loops of the paper), once over all.
# Sequence 08 revisits its streets in the opposite direction: an extra row beyond the paper.
set -euo pipefail
cd "$(dirname "$0")/.."
hgi=./build/src/hgi_slam
[ -x "$hgi" ] || bash scripts/build.sh
data=${HGI_DATA:-../shared/data}
renders=${RENDERS:-/tmp/hgi-renders}
out=${OUT:-/tmp/hgi-loops}
vocab=${VOCAB:-build/vocabularies}
docs=${DOCS:-docs}
sequences=("$@")
[ ${#sequences[@]} -gt 0 ] || sequences=(06 07 05 00 02 09 08)
models_args=()
[ -n "${HGI_MODELS:-}" ] && models_args=(--models "$HGI_MODELS")
width_args=(--width "${WIDTH:-320}")
read -r -a extra <<<"${LOOPS_ARGS:-}"
[ -f "$vocab/orb.hgivoc" ] || bash scripts/train_vocabularies.sh "$vocab"
mkdir -p "$out" "$docs/images/loops"

run_loops() {  # input, name, output folder; the process CPU time goes to OUT/NN/cpu_time.txt
  mkdir -p "$3"
  /usr/bin/time -f "%e s wall, %U s user, %S s system, %M KB peak" -o "$3/cpu_time.txt" \
    nice -n 10 "$hgi" loops "$1" --mode all --name "$2" --out "$3" --vocab "$vocab" \
    "${models_args[@]}" "${width_args[@]}" "${extra[@]}"
}

tables=()
gap_tables=()
evals=()  # NAME=OUT/NN/evaluation.json, for the averages
for s in "${sequences[@]}"; do
  if [ -n "${KITTI:-}" ]; then
    input="$KITTI/sequences/$s"
  else
    render="$renders/k$s"
    if [ ! -f "$render/poses/$s.txt" ]; then
      nice -n 10 "$hgi" sim --poses "$data/kitti/poses/$s.txt" --times "$data/kitti/times/$s.txt" \
        --calib "$data/kitti/calib/$s.txt" --seed 1 --out "$render"
    fi
    input="$render/sequences/$s"
  fi
  if [ "${SKIP_DONE:-0}" != 1 ] || [ ! -f "$out/$s/table.md" ]; then
    run_loops "$input" "KITTI $s" "$out/$s"
  fi
  tables+=("$out/$s/table.md")
  gap_tables+=("$out/$s/table_frame_gap_only.md")
  evals+=("KITTI $s=$out/$s/evaluation.json")
  cp "$out/$s/pr_curves.png" "$docs/images/loops/kitti$s-pr.png"
done
for e in ${EUROC:-}; do
  name=$(basename "$e")
  run_loops "$e" "EuRoC $name" "$out/euroc-$name"
  if [ -f "$out/euroc-$name/table.md" ]; then
    tables+=("$out/euroc-$name/table.md")
    gap_tables+=("$out/euroc-$name/table_frame_gap_only.md")
    evals+=("EuRoC $name=$out/euroc-$name/evaluation.json")
  fi
done

{
  echo "<!-- written by scripts/reproduce_loops.sh on $(date -u +%F); do not edit by hand -->"
  echo
  echo "Loop detection, precision (P) and recall (R) in %, at each mode's default threshold;"
  echo "ground truth 6 m / more than 50 frames / at least 30 m travelled. Averages: the mean of"
  echo "the rows above (a mode with no detection on a sequence counts as precision 100 there),"
  echo "without KITTI 08 (the extra row) and with it."
  echo
  head -n 2 "${tables[0]}"
  for t in "${tables[@]}"; do sed -n '3,$p' "$t"; done
  python3 scripts/loop_table_averages.py --extra "KITTI 08" "${evals[@]}"
  echo
  echo "The same detections under the literature's frame-gap-only rule (6 m, more than 50 frames):"
  echo
  head -n 2 "${gap_tables[0]}"
  for t in "${gap_tables[@]}"; do sed -n '3,$p' "$t"; done
  python3 scripts/loop_table_averages.py --rule frame_gap_only_rule --extra "KITTI 08" "${evals[@]}"
} >"$docs/LOOPS_TABLE.md"
echo "wrote $docs/LOOPS_TABLE.md"

#!/usr/bin/env bash
# Chooses the loop detectors' defaults on TRAINING renders (other seeds and trajectories than
# the evaluation renders of scripts/reproduce_loops.sh): renders them, computes the features
# once per render (`hgi_slam loops --mode all`, cached in OUT/NAME/loop_words.bin), then
# re-runs the detectors from the cache for each candidate setting and prints, per mode, the
# maximum recall at 100% precision, the best F1 with its threshold, and P/R at the threshold.
#
#   bash scripts/tune_loops.sh [SETTING ...]
#
# Each SETTING is a quoted list of `hgi_slam loops` options ("" = the defaults), e.g.
#   bash scripts/tune_loops.sh "" "--normaliser previous" "--storage-threshold 0.8"
# Environment: OUT (/tmp/hgi-tune), VOCAB (build/vocabularies), WIDTH, RENDERS (/tmp/hgi-tune/renders),
#   TRAINING (space-separated NAME=SPEC, SPEC "shape:SHAPE:SEED[:LATERAL]", "kitti:NN:SEED" or
#   "path:SEQUENCE_FOLDER" for a render made elsewhere; default: a two-lap block with a 2 m
#   lateral offset on the second lap, seed 1004, and the KITTI 07 trajectory (the stop at the
#   crossing) through the world of seed 2001), MODE (all; one mode runs only that detector).
set -euo pipefail
cd "$(dirname "$0")/.."
hgi=./build/src/hgi_slam
data=${HGI_DATA:-../shared/data}
out=${OUT:-/tmp/hgi-tune}
renders=${RENDERS:-$out/renders}
vocab=${VOCAB:-build/vocabularies}
training=${TRAINING:-loop1004=shape:loop:1004:2 k07s2001=kitti:07:2001}
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=("")
models_args=()
[ -n "${HGI_MODELS:-}" ] && models_args=(--models "$HGI_MODELS")
width_args=()
[ -n "${WIDTH:-}" ] && width_args=(--width "$WIDTH")
mkdir -p "$out" "$renders"

render() {  # name, spec -> prints the sequence folder
  local name=$1 kind a b c
  IFS=: read -r kind a b c <<<"$2"
  local dir="$renders/$name"
  if [ "$kind" = path ]; then
    echo "$a"
  elif [ "$kind" = shape ]; then
    [ -f "$dir/poses/00.txt" ] || nice -n 10 "$hgi" sim --shape "$a" --laps 2 --seed "$b" \
      --lateral-offset "${c:-0}" --out "$dir" >&2
    echo "$dir/sequences/00"
  else
    [ -f "$dir/poses/$a.txt" ] || nice -n 10 "$hgi" sim --poses "$data/kitti/poses/$a.txt" \
      --times "$data/kitti/times/$a.txt" --calib "$data/kitti/calib/$a.txt" --seed "$b" \
      --out "$dir" >&2
    echo "$dir/sequences/$a"
  fi
}

printf '| render | setting | mode | max R at 100%% P | best F1 (P, R) at threshold | P, R at default threshold |\n'
printf '| --- | --- | --- | --- | --- | --- |\n'
for item in $training; do
  name=${item%%=*}
  seq=$(render "$name" "${item#*=}")
  for setting in "${settings[@]}"; do
    read -r -a args <<<"$setting"
    dir="$out/$name"
    nice -n 10 "$hgi" loops "$seq" --mode "${MODE:-all}" --out "$dir" --vocab "$vocab" "${models_args[@]}" \
      "${width_args[@]}" "${args[@]}" >/dev/null
    jq -r --arg name "$name" --arg setting "${setting:-defaults}" '
      .evaluation | to_entries[] | .key as $m | .value.travel_rule as $e |
      ($e.pr_curve | max_by(.f1)) as $b |
      "| \($name) | \($setting) | \($m) | \($e.max_recall_at_100_precision * 1000 | round / 10) | " +
      "\($b.f1 * 1000 | round / 1000) (\($b.precision * 1000 | round / 10), \($b.recall * 1000 | round / 10)) at \($b.threshold * 10000 | round / 10000) | " +
      "\($e.at_threshold.precision * 1000 | round / 10), \($e.at_threshold.recall * 1000 | round / 10) |"' \
      "$dir/evaluation.json"
    cp "$dir/evaluation.json" "$dir/evaluation-$(echo "${setting:-defaults}" | tr -c 'a-zA-Z0-9.\n' '_').json"
  done
done

#!/usr/bin/env bash
# Reproduces the SLAM tables of docs/SLAM_TABLES.md (the paper's Tables III-V layout): renders
# the KITTI trajectories with `hgi_slam sim` (seed 1, half resolution: the evaluation renders;
# reused when present), runs `hgi_slam run` in every loop mode on each and writes the ATE,
# loop and per-thread timing tables with scripts/slam_tables.py; the top views of some modes
# go to docs/images/slam/.
#
#   bash scripts/reproduce_slam.sh                 (every sequence and mode: hours on 2 cores)
#   SEQS="06" MODES="none orb" FRAMES=150 DOCS=/tmp/t bash scripts/reproduce_slam.sh   (a try)
#
# Environment:
#   SEQS      KITTI sequences to render and run (SEQS="" for none: real EuRoC/TUM only)
#             (default: 00 02 05 06 07 09 08;
#             08 revisits its streets in the opposite direction: an extra row beyond the paper)
#   MODES     loop modes, each passed to `run --loop` unchanged (default: none orb geometric
#             salient hgi); a mode the build does not have leaves its cells "–" with the reason
#   RENDERS   folder of renders kNN/ (KITTI layout), reused when present   (/tmp/hgi-renders)
#   FRAMES    render (and run) only the first N frames of each trajectory (0: all; a partial
#             render goes to kNN-fN/ and never replaces a full one)
#   OUT       run outputs, OUT/ROW/MODE/ (summary.json, report.html, ...)  (/tmp/hgi-slam)
#   VOCAB     folder with orb.hgivoc (and salient, sift or superpoint .hgivoc for the HGI modes);
#             made by scripts/train_vocabularies.sh on its training renders when absent, never
#             on evaluation renders                                          (build/vocabularies)
#   HGI_ARGS  `run` options for the HGI modes               (default: --vocab VOCAB)
#   RUN_ARGS  more `run` options for every run (e.g. --settings FILE)
#   THREADED  1: run local mapping, loop closing (and HGI) in their own threads, as a live
#             system; default: --sequential, reproducible (per-thread CPU times either way)
#   KITTI     a real KITTI odometry folder (sequences/NN, poses/NN.txt): rows "KITTI NN" for SEQS
#   EUROC     real EuRoC sequence folders (space-separated, each holding mav0/)
#   TUM       real TUM RGB-D / mono sequence folders (space-separated)
#   FIGURES   modes whose top views are copied to DOCS/images/slam/    (default: orb hgi)
#   TOGETHER  1: start the MODES of a row at the same time (each `nice -n 10`) and wait for all,
#             so they see the same load: issue 9's "tracking time measured side by side in one
#             run" (e.g. MODES="orb hgi" TOGETHER=1); 0 (default): one mode after the other
#   SKIP_DONE 1: keep a run whose OUT/ROW/MODE/summary.json exists (a finished run) instead of
#             running it again, so results accumulate over several invocations; 0 (default):
#             every run is redone
#   DOCS      where SLAM_TABLES.md and the figures go                    (docs)
#   HGI_SLAM  the hgi_slam binary (a copy keeps long runs apart from rebuilds)
#                                                              (./build/src/hgi_slam)
set -euo pipefail
cd "$(dirname "$0")/.."
hgi=${HGI_SLAM:-./build/src/hgi_slam}
[ -x "$hgi" ] || bash scripts/build.sh
data=${HGI_DATA:-../shared/data}
renders=${RENDERS:-/tmp/hgi-renders}
out=${OUT:-/tmp/hgi-slam}
vocab=${VOCAB:-build/vocabularies}
docs=${DOCS:-docs}
frames=${FRAMES:-0}
read -r -a seqs <<<"${SEQS-00 02 05 06 07 09 08}"
read -r -a modes <<<"${MODES:-none orb geometric salient hgi}"
read -r -a hgi_args <<<"${HGI_ARGS:---vocab $vocab}"
read -r -a run_args <<<"${RUN_ARGS:-}"
read -r -a figures <<<"${FIGURES:-orb hgi}"
[ -f "$vocab/orb.hgivoc" ] || bash scripts/train_vocabularies.sh "$vocab"
mkdir -p "$out" "$docs/images/slam"
sequential=(--sequential)
[ "${THREADED:-0}" = 1 ] && sequential=()
max_frames=()
[ "$frames" -gt 0 ] && max_frames=(--max-frames "$frames")

rows=()
run_mode() {  # input, row folder name, mode: one run, its wall/CPU/peak memory and load samples
  local input=$1 row=$2 mode=$3
  local dir="$out/$row/$mode" extra=() sampler
  case $mode in geometric | salient | hgi) extra=("${hgi_args[@]}") ;; esac
  rm -rf "$dir"
  mkdir -p "$dir"
  echo "== $(cat "$out/$row/label.txt"), --loop $mode ($(date -u +%H:%M:%S) UTC)"
  # The binary's source for the tables: the last commit that changed what is compiled (a branch
  # that changes only scripts and docs keeps its base's commit).
  git log -1 --format=%h -- src tests CMakeLists.txt cmake >"$dir/commit.txt" 2>/dev/null || true
  date -u +%FT%TZ >"$dir/start.txt"
  # The 1-minute load average at the start and every minute of the run (the runs share the machine).
  (while :; do echo "$(date -u +%H:%M:%S) $(cut -d' ' -f1-3 /proc/loadavg)" >>"$dir/load.txt"; sleep 60; done) &
  sampler=$!
  if /usr/bin/time -f "%e s wall, %U s user, %S s system, %M KB peak" -o "$dir/cpu_time.txt" \
    nice -n 10 "$hgi" run "$input" --vocabulary "$vocab/orb.hgivoc" --loop "$mode" \
    --out "$dir" "${sequential[@]}" "${max_frames[@]}" "${extra[@]}" "${run_args[@]}" \
    >"$dir/run.log" 2>&1; then
    grep -E "^(ATE|loops|frames)" "$dir/run.log" | sed "s/^/   $mode: /" || true
    case " ${figures[*]} " in
      *" $mode "*) cp "$dir/trajectory_top_view.png" "$docs/images/slam/$row-$mode.png" ;;
    esac
  else
    grep -v -e '^\[' -e 'Run with --help' "$dir/run.log" | tail -n 1 >"$dir/failed.txt"
    echo "   $mode failed: $(cat "$dir/failed.txt")"
  fi
  kill "$sampler" 2>/dev/null || true
  wait "$sampler" 2>/dev/null || true
}

run_row() {  # input, row folder name, row label: one run per mode (TOGETHER=1: all at once)
  local input=$1 row=$2 label=$3 pids=()
  mkdir -p "$out/$row"
  echo "$label" >"$out/$row/label.txt"
  rows+=("$row")
  for mode in "${modes[@]}"; do
    if [ "${SKIP_DONE:-0}" = 1 ] && [ -f "$out/$row/$mode/summary.json" ]; then
      echo "== $label, --loop $mode: kept (SKIP_DONE=1, $out/$row/$mode/summary.json exists)"
      continue
    fi
    if [ "${TOGETHER:-0}" = 1 ]; then
      run_mode "$input" "$row" "$mode" &
      pids+=($!)
    else
      run_mode "$input" "$row" "$mode"
    fi
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
}

for s in "${seqs[@]}"; do
  if [ -n "${KITTI:-}" ]; then
    run_row "$KITTI/sequences/$s" "kitti-$s" "KITTI $s"
    continue
  fi
  render="$renders/k$s"
  only=()
  if [ "$frames" -gt 0 ]; then
    render="$renders/k$s-f$frames"
    only=(--frames "$frames")
  fi
  if [ ! -f "$render/poses/$s.txt" ]; then
    nice -n 10 "$hgi" sim --poses "$data/kitti/poses/$s.txt" --times "$data/kitti/times/$s.txt" \
      --calib "$data/kitti/calib/$s.txt" --seed 1 --out "$render" "${only[@]}"
  fi
  label="$s (render)"
  [ "$s" = 08 ] && label="08 (render; revisits in the opposite direction)"
  run_row "$render/sequences/$s" "render-$s" "$label"
done
for e in ${EUROC:-}; do run_row "$e" "euroc-$(basename "$e")" "EuRoC $(basename "$e")"; done
for t in ${TUM:-}; do run_row "$t" "tum-$(basename "$t")" "TUM $(basename "$t")"; done

python3 scripts/slam_tables.py "$out" --rows "${rows[*]}" --modes "${modes[*]}" \
  --out "$docs/SLAM_TABLES.md" \
  --header "<!-- written by scripts/reproduce_slam.sh on $(date -u +%F) (SEQS=\"${seqs[*]}\" MODES=\"${modes[*]}\" FRAMES=$frames); do not edit by hand -->"
echo "wrote $docs/SLAM_TABLES.md"

#!/usr/bin/env bash
# Tracking-thread CPU time of two hgi_slam binaries on the same frames, started together so
# that both see the same load (timings on a shared machine are only comparable side by side).
#
#   bash scripts/tracking_time_pair.sh RENDER SEQ BIN_A BIN_B [FRAMES] [FACTOR]
#
# RENDER: a KITTI-layout folder (RENDER/sequences/SEQ with calib.txt); FRAMES: first N frames
# (default 300); FACTOR: System.imageUpsample (default 0, automatic). Outputs go to
# ${OUT:-/tmp/tracking-pair}/{a,b}; prints each run's tracking and ORB medians, keyframes and
# ATE, whether the two KITTI trajectories are byte-identical, and the load average.
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,10p "$0"; exit 2; }
render=$1 seq=$2 bin_a=$3 bin_b=$4 frames=${5:-300} factor=${6:-0}
out=${OUT:-/tmp/tracking-pair}
vocab=${VOCAB:-/tmp/final/vocab/orb.hgivoc}
calib="$render/sequences/$seq/calib.txt"
[ -f "$calib" ] || { echo "error: no $calib" >&2; exit 2; }
mkdir -p "$out"
read -r fx cx cy < <(awk '/^P0/{print $2, $4, $8}' "$calib")
settings="$out/settings.yaml"
printf '%%YAML:1.0\nCamera.fx: %s\nCamera.fy: %s\nCamera.cx: %s\nCamera.cy: %s\nCamera.fps: 10.0\nSystem.imageUpsample: %s\n' \
  "$fx" "$fx" "$cx" "$cy" "$factor" >"$settings"
for side in a b; do
  bin=$bin_a
  [ $side = b ] && bin=$bin_b
  "$bin" run "$render/sequences/$seq" --settings "$settings" --vocabulary "$vocab" --loop none \
    --sequential --max-frames "$frames" --out "$out/$side" >"$out/$side.log" 2>&1 &
done
wait
for side in a b; do
  python3 - "$out/$side" <<'PY'
import json, sys
run = sys.argv[1]
t = json.load(open(f"{run}/timing.json"))
s = json.load(open(f"{run}/summary.json"))
track, orb = t["tracking_thread_cpu_per_frame"], t["orb_extraction_cpu_per_frame"]
print(f"{run}: tracking median {track['median_ms']:.2f} ms, mean {track['mean_ms']:.2f} ms; "
      f"ORB median {orb['median_ms']:.2f} ms; keyframes {s['keyframes']}; "
      f"tracked {s['frames_tracked']}; ATE {s['ate']['rmse_percent_of_length']:.4f}%")
PY
done
if cmp -s "$out/a/trajectory_kitti.txt" "$out/b/trajectory_kitti.txt"; then
  echo "trajectories byte-identical"
else
  echo "trajectories differ"
fi
uptime

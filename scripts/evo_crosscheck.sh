#!/usr/bin/env bash
# Checks `hgi_slam eval ate|rpe` against scripts/evo_numpy.py (numpy, evo's definitions) on a
# perturbed KITTI 07 ground truth, and prints both numbers and their relative difference.
#   HGI_DATA=../shared/data bash scripts/evo_crosscheck.sh [OUT_DIR]
# Needs a built hgi_slam and python3 with numpy (Debian: apt-get install python3-numpy).
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${BUILD_DIR:-build}/src/hgi_slam"
kitti="${HGI_DATA:?set HGI_DATA to the shared data folder}/kitti"
out="${1:-$(mktemp -d)}"
mkdir -p "$out"
python=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c "import numpy" 2>/dev/null; then python=$candidate; break; fi
done
"$python" -c "import numpy" 2>/dev/null || { echo "error: python3 with numpy needed" >&2; exit 2; }

est="$out/07_perturbed.tum"
gt=(--gt-times "$kitti/times/07.txt")
"$exe" eval perturb "$kitti/poses/07.txt" "$est" --times "$kitti/times/07.txt" --seed 7 \
  --frame-scale 0.5 --frame-rotation-deg 30 --frame-translation 10 -5 3 >/dev/null
"$python" scripts/evo_numpy.py "$est" "$kitti/poses/07.txt" "$kitti/times/07.txt" >"$out/numpy.json"

run() {
  local name=$1
  shift
  "$exe" eval "$@" "$est" "$kitti/poses/07.txt" "${gt[@]}" --json "$out/$name.json" >/dev/null
}
run ape_sim3_trans ate --align sim3
run ape_sim3_rot ate --align sim3 --relation rot
run ape_sim3_full ate --align sim3 --relation full
run ape_se3_trans ate --align se3
run ape_se3_rot ate --align se3 --relation rot
run ape_se3_full ate --align se3 --relation full
run rpe_f1_trans rpe --align sim3 --delta 1
run rpe_f10_rot rpe --align sim3 --delta 10 --relation rot
run rpe_f10_all_full rpe --align sim3 --delta 10 --all-pairs --relation full
run rpe_m100_trans rpe --align sim3 --delta 100 --unit m
run rpe_m50_all_trans rpe --align sim3 --delta 50 --unit m --all-pairs
run rpe_m100_ref_trans rpe --align sim3 --delta 100 --unit m --pairs-from-reference

"$python" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
reference = json.load(open(f'{out}/numpy.json'))
print('| configuration | pairs | rmse (hgi_slam) | rmse (numpy evo) | max rel. diff, all stats |')
print('| --- | ---: | ---: | ---: | ---: |')
worst = 0.0
for name, ref in reference.items():
    ours = json.load(open(f'{out}/{name}.json'))['statistics']
    rel = max(abs(ours[k] - ref[k]) / abs(ref[k]) for k in ref if k != 'count' and ref[k] != 0)
    worst = max(worst, rel)
    if ours['count'] != ref['count']:
        print(f"| {name} | pair counts differ: {ours['count']} vs {ref['count']} | | | |")
        worst = float('inf')
    print(f"| {name} | {ours['count']} | {ours['rmse']:.6f} | {ref['rmse']:.6f} | {rel:.1e} |")
print(f'\nworst relative difference: {worst:.1e}')
PY

#!/usr/bin/env python3
"""Verification statistics of a run's loop candidates (hgi_slam run ... writes
loop_candidates.csv): every similarity that passed Sim(3) verification with its projected
matches, correction and covisible-keyframe matches, true or false by ground truth, and how the
covisible-keyframe check (LoopClosing.covisibleMinMatches / covisibleMinKeyFrames) would have
decided on each for a grid of thresholds, and the bound on the correction's rotation
(LoopClosing.maxCorrectionRotation) likewise.

usage: loop_candidates_report.py RUN_DIR [RUN_DIR ...] [--false-m 10] [--min-projected 80]

The candidates are those of the runs as they ran (a loop rejected by a stricter rule would
have changed the map after it), so the grid is an estimate for the later candidates."""
import argparse
import csv
import os


def load(run_dir):
    with open(os.path.join(run_dir, "loop_candidates.csv")) as f:
        return [dict(r, run=os.path.basename(os.path.normpath(run_dir))) for r in csv.DictReader(f)]


def rotation_table(verified, a):
    """True kept / false kept by a bound on the correction's rotation, among the candidates with
    the projected matches: the bound alone, and together with the correction-size check."""
    counted = [r for r in verified if int(r["projected_matches"]) >= a.min_projected]
    bounds = [2, 3, 5, 7.5, 10, 15, 20, 30, 45, 0]
    print(f"\nrotation bound (LoopClosing.maxCorrectionRotation, degrees; 0 = off) on the {len(counted)} "
          f"candidates with {a.min_projected} projected matches or more: true kept / false kept")
    print("| bound | " + " | ".join(f"{b:g}" for b in bounds) + " |")
    print("| --- |" + " --- |" * len(bounds))
    for label, size_check in (("alone", False), ("with the correction-size check", True)):
        cells = []
        for b in bounds:
            kept = [r for r in counted if (b <= 0 or float(r["rotation_deg"]) <= b)
                    and (not size_check or a.max_correction <= 0 or r["_ratio"] <= a.max_correction)]
            cells.append(f"{sum(not r['_false'] for r in kept)}/{sum(r['_false'] for r in kept)}")
        print(f"| {label} | " + " | ".join(cells) + " |")
    true_rot = [float(r["rotation_deg"]) for r in verified if not r["_false"]]
    false_rot = [float(r["rotation_deg"]) for r in counted if r["_false"]]
    if true_rot:
        print(f"true candidates' rotation: {min(true_rot):.1f}-{max(true_rot):.1f} degrees ({len(true_rot)})")
    if false_rot:
        print(f"false candidates' rotation ({a.min_projected} projected or more): "
              f"{min(false_rot):.1f}-{max(false_rot):.1f} degrees ({len(false_rot)})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--false-m", type=float, default=10.0, help="ground-truth distance of a false pair")
    ap.add_argument("--min-projected", type=int, default=80, help="LoopClosing.minProjectedMatches")
    ap.add_argument("--max-correction", type=float, default=0.3, help="LoopClosing.maxCorrectionPerTravel")
    a = ap.parse_args()
    rows = [r for d in a.runs for r in load(d)]
    verified = [r for r in rows if int(r["projected_matches"]) >= 0]
    print(f"{len(rows)} candidates, {len(verified)} with a verified similarity")
    print("| run | query frame | matched frame | GT m | | inliers | projected | corr/path | scale | rot deg | covisible matches (by covisibility weight) | outcome |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in verified:
        d = float(r["ground_truth_distance_m"]) if r["ground_truth_distance_m"] else float("nan")
        path = float(r["keyframe_path"])
        ratio = float(r["correction_moved"]) / path if path > 0 else float("inf")
        r["_false"] = d > a.false_m
        r["_ratio"] = ratio
        r["_gated"] = int(r["projected_matches"]) >= a.min_projected and (a.max_correction <= 0 or ratio <= a.max_correction)
        r["_cov"] = [int(x) for x in r["covisible_matches"].split(";") if x]
        print(f"| {r['run']} | {r['query_frame']} | {r['matched_frame']} | {d:.1f} | {'FALSE' if r['_false'] else 'true'} | "
              f"{r['sim3_inliers']} | {r['projected_matches']} | {ratio:.3f} | {float(r['scale']):.3f} | "
              f"{float(r['rotation_deg']):.2f} | {' '.join(map(str, r['_cov']))} | {r['outcome']} |")
    print("\nprojected-match acceptance (LoopClosing.minProjectedMatches) with the correction-size check: true kept / false kept")
    print("| min projected | " + " | ".join(str(t) for t in range(40, 130, 10)) + " |")
    print("| --- |" + " --- |" * 9)
    cells = []
    for t in range(40, 130, 10):
        kept = [r for r in verified if int(r["projected_matches"]) >= t and r["_ratio"] <= (a.max_correction if a.max_correction > 0 else float("inf"))]
        cells.append(f"{sum(not r['_false'] for r in kept)}/{sum(r['_false'] for r in kept)}")
    print("| | " + " | ".join(cells) + " |")
    rotation_table(verified, a)
    gated = [r for r in verified if r["_gated"]]
    n_true = sum(not r["_false"] for r in gated)
    n_false = sum(r["_false"] for r in gated)
    print(f"\npassing ORB-SLAM2's checks and the correction-size check: {n_true} true, {n_false} false")
    print("covisible check (at least K of the query's covisible keyframes with at least M matches): true kept / false kept")
    ks = [1, 2, 3, 4, 5]
    print("| M \\ K | " + " | ".join(str(k) for k in ks) + " |")
    print("| --- |" + " --- |" * len(ks))
    for m in [10, 15, 20, 25, 30, 40, 50, 60]:
        cells = []
        for k in ks:
            kept = [r for r in gated if sum(n >= m for n in r["_cov"]) >= k]
            cells.append(f"{sum(not r['_false'] for r in kept)}/{sum(r['_false'] for r in kept)}")
        print(f"| {m} | " + " | ".join(cells) + " |")
    if n_false:
        print("\nfalse candidates, the covisible keyframe counts:")
        for r in gated:
            if r["_false"]:
                print(f"  {r['run']} {r['query_frame']} -> {r['matched_frame']}: {r['_cov']}")
    worst_true = sorted((sorted(r["_cov"], reverse=True) + [0] * 10)[:5] for r in gated if not r["_false"])
    print("true candidates, their 1st-5th best covisible counts, weakest first (5):")
    for c in worst_true[:5]:
        print("  ", c)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Offline sweep of stricter verification and consistency checks over `hgi_slam loops` runs
made with the loosest ones (docs/LOOPS.md, fifth round): each query's reported candidate is
kept when its ORB inliers, SuperPoint-set inliers and fused score reach the thresholds and
the candidates of the `k` queries ending with it chain (consistency.h); pooled and
per-run TP / FP for each row. Exact for the ORB threshold of the run, an approximation for
the others (a stricter check can report another candidate).

    python3 scripts/loop_check_sweep.py [--threshold 0.644] [--gap 30] [--bold ORB,GEO,K] \\
        [--rows "ORB,GEO,K[,M] ..."] [--label LABEL] NAME=POSES.txt:RUN/hgi/queries.csv ...

The runs need `--verify-features both` (the `geometric_inliers` column of queries.csv) and
`--skip-closed 0`. Ground truth as scripts/loop_misses.py (6 m, more than 50 frames, 30 m).

When the run wrote candidates.csv beside queries.csv (every verified candidate), each row
re-chooses the reported candidate as the detector does with `--most-inliers 1`: the one with
the most ORB inliers among the verified candidates that reach the row's inlier counts (the
first on a tie), so that a stricter check reports the candidate it would have reported (still
an approximation where the loose run skipped a candidate's RANSAC because it could not beat
the one chosen so far).
"""
import argparse
import csv
import os

import kitti_poses


def load(poses, queries, min_gap=50, min_travel=30.0, radius=6.0):
    pos = kitti_poses.positions(poses)
    is_pair = kitti_poses.loop_pair_rule(pos, min_gap, min_travel, radius)

    cells = {}  # frames by ground cell of the radius, for the "has a loop" test
    for j, p in enumerate(pos):
        cells.setdefault((int(p[0] // radius), int(p[2] // radius)), []).append(j)

    def has_loop(i):
        gx, gz = int(pos[i][0] // radius), int(pos[i][2] // radius)
        return any(j < i and is_pair(i, j) for dx in (-1, 0, 1) for dz in (-1, 0, 1)
                   for j in cells.get((gx + dx, gz + dz), []))

    checks = {}  # query frame -> its verified candidates, in the order verified
    candidates = os.path.join(os.path.dirname(queries), "candidates.csv")
    if os.path.exists(candidates):
        for c in csv.DictReader(open(candidates)):
            m = int(c["match_frame"])
            checks.setdefault(int(c["query_frame"]), []).append(dict(
                m=m, s=float(c["score"]), inliers=int(c["inliers"]),
                geometric=int(c["geometric_inliers"]), passed=c["passed"] == "1"))
    rows = []
    for r in csv.DictReader(open(queries)):
        i, m = int(r["query_frame"]), int(r["match_frame"])
        row = dict(m=m, eligible=r["eligible"] == "1", s=float(r["score"]),
                   inliers=int(r["inliers"]), geometric=int(r["geometric_inliers"]),
                   true=m >= 0 and is_pair(i, m), loop=has_loop(i), checks=None)
        if checks or os.path.exists(candidates):
            row["checks"] = [dict(c, true=is_pair(i, c["m"])) for c in checks.get(i, []) if c["passed"]]
        rows.append(row)
    return rows


def reported(r, orb_min, geometric_min):
    """The query's reported candidate under the row's inlier counts, or None."""
    if r["checks"] is None:
        ok = r["eligible"] and r["inliers"] >= orb_min and r["geometric"] >= geometric_min
        return r if ok else None
    best = None
    for c in r["checks"]:
        if c["inliers"] >= orb_min and c["geometric"] >= geometric_min and (
                best is None or c["inliers"] > best["inliers"]):
            best = c
    return best


def evaluate(rows, orb_min, geometric_min, k, gap, threshold, misses=0):
    tp = fp = chain = missed = 0
    last = -1
    for r in rows:
        c = reported(r, orb_min, geometric_min)
        m = c["m"] if c is not None else -1
        if m < 0:
            # consistency.h: up to `misses` queries in a row without a verified candidate
            # keep the chain (they do not lengthen it)
            missed += 1
            if missed > misses:
                chain = 0
            continue
        if chain > 0 and abs(m - last) <= gap:
            chain += 1
        else:
            chain = 1
        missed = 0
        last = m
        if chain >= k and c["s"] > threshold:
            tp, fp = tp + c["true"], fp + (not c["true"])
    return tp, fp, sum(r["loop"] for r in rows)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--threshold", type=float, default=0.644)  # loop_settings.h
    parser.add_argument("--gap", type=int, default=30)
    parser.add_argument("--label", default="")
    parser.add_argument("--bold", default="")
    parser.add_argument("--rows", default="20,8,1 40,8,1 60,8,1 20,12,1 20,15,1 20,20,1 20,8,2 "
                        "20,8,3 20,10,3 30,10,3 40,10,3 30,10,2 50,12,2 30,10,4",
                        help="space-separated ORB,GEO,K[,M] rows (M: queries without a verified "
                        "candidate a chain survives, consistency.h; 0 when left out)")
    parser.add_argument("runs", nargs="+")
    args = parser.parse_args()
    names, runs = [], []
    for spec in args.runs:
        name, rest = spec.split("=", 1)
        poses, queries = rest.split(":", 1)
        names.append(name)
        runs.append(load(poses, queries))
    print("| ORB features | ORB inliers | SuperPoint-set inliers | consecutive queries | pooled TP / FP "
          "| pooled P / R | lowest P of a render | TP/FP per render (" + ", ".join(names) + ") |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for row in args.rows.split():
        values = [int(x) for x in row.split(",")]
        orb_min, geometric_min, k = values[:3]
        misses = values[3] if len(values) > 3 else 0
        per = [evaluate(r, orb_min, geometric_min, k, args.gap, args.threshold, misses) for r in runs]
        tp, fp, pos = (sum(p[n] for p in per) for n in range(3))
        lowest = min((a / (a + b) if a + b else 1.0) for a, b, _ in per)
        mark = "**" if row == args.bold else ""
        print(f"| {mark}{args.label}{mark} | {orb_min} | {geometric_min} | {k}"
              + (f" ({misses} missed)" if misses else "") + f" | {tp} / {fp} | "
              f"{100 * tp / max(tp + fp, 1):.1f} / {100 * tp / max(pos, 1):.1f} | {100 * lowest:.1f} | "
              + ", ".join(f"{a}/{b}" for a, b, _ in per) + " |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Which stage lost each ground-truth loop query of an `hgi_slam loops` run.

    python3 scripts/loop_misses.py POSES.txt RUN/MODE/queries.csv [--window 17] [-v]

POSES.txt is the KITTI pose file of the sequence (one 3x4 matrix a line, one line a frame).
The ground truth is DESIGN.md section 5 (6 m, more than 50 frames, at least 30 m of travel).
Each query that has a loop is put in one class, from the stored frames and the accepted
loops the run wrote (the temporal window counts stored frames, as the detectors do):

  TP                                     a loop accepted with a true match
  no true frame stored (storage/window)  no stored frame outside the window is a true match
  true frames all closed (gating)        every true stored frame was matched earlier
  true best, failed verification         the reported candidate is true, no candidate passed
  true, verified, not consistent         the reported candidate is true and has the inliers
                                         (--min-inliers, --min-geometric-inliers) but the
                                         queries before it did not chain (consistency.h)
  true, verified, below threshold        the reported candidate is true and passed
  false best, verified (ranking)         a false candidate passed and was reported
  none of top N verified                 the reported candidate is false, none passed

With --candidates RUN/MODE/candidates.csv (every verified candidate of every query, which
`hgi_slam loops` writes) the queries lost at the verification are split by whether a true
candidate was among the verified ones, "true in top N, failed verification (SP | ORB)" with
the stage that rejected the best true one (the SuperPoint set's inliers, or the ORB set's),
or "no true candidate in top N"; -v then shows the true candidates' SuperPoint-set inliers,
ORB matches and ORB inliers.

With -v every loop query is listed; false positives are always listed.
"""
import argparse
import collections
import csv

import kitti_poses
import math


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("poses")
    parser.add_argument("queries")
    parser.add_argument("--window", type=int, default=17)
    parser.add_argument("--radius", type=float, default=6.0)
    parser.add_argument("--min-gap", type=int, default=50)
    parser.add_argument("--min-travel", type=float, default=30.0)
    parser.add_argument("--min-inliers", type=int, default=30)
    parser.add_argument("--min-geometric-inliers", type=int, default=10)
    parser.add_argument("--candidates", help="candidates.csv of the same run")
    parser.add_argument("-v", action="store_true")
    args = parser.parse_args()

    checks = collections.defaultdict(list)  # query frame -> its verified candidates
    if args.candidates:
        for c in csv.DictReader(open(args.candidates)):
            checks[int(c["query_frame"])].append(c)

    positions = kitti_poses.positions(args.poses)
    is_pair = kitti_poses.loop_pair_rule(positions, args.min_gap, args.min_travel, args.radius)

    stored, closed = [], set()
    classes = collections.Counter()
    false_positives = 0
    for r in csv.DictReader(open(args.queries)):
        i, m = int(r["query_frame"]), int(r["match_frame"])
        accepted, eligible = r["accepted"] == "1", r["eligible"] == "1"
        distance = math.dist(positions[i], positions[m]) if m >= 0 else -1
        if accepted and not is_pair(i, m):
            false_positives += 1
            print(f"FP q{i} m{m} {distance:.1f} m s={float(r['score']):.4f} inliers={r['inliers']}")
        if any(is_pair(i, j) for j in range(0, max(0, i - args.min_gap))):
            candidates = stored[:max(0, len(stored) - args.window)]
            true_stored = [j for j in candidates if is_pair(i, j)]
            if accepted and is_pair(i, m):
                c = "TP"
            elif not true_stored:
                c = "no true frame stored (storage/window)"
            elif all(j in closed for j in true_stored):
                c = "true frames all closed (gating)"
            elif m >= 0 and is_pair(i, m):
                inliers = int(r["inliers"])
                geometric = int(r.get("geometric_inliers", "-1") or -1)
                verified = inliers >= args.min_inliers and (
                    geometric < 0 or geometric >= args.min_geometric_inliers)
                c = ("true, verified, below threshold" if eligible else
                     "true, verified, not consistent" if verified else
                     "true best, failed verification")
            else:
                c = "false best, verified (ranking)" if eligible else "none of top N verified"
            detail = ""
            if args.candidates and c in ("none of top N verified", "true best, failed verification",
                                         "false best, verified (ranking)"):
                true_checks = [x for x in checks[i] if is_pair(i, int(x["match_frame"]))]
                if not true_checks:
                    c = "no true candidate in top N" if c != "false best, verified (ranking)" else c
                else:
                    best = max(true_checks, key=lambda x: (int(x["geometric_inliers"]), int(x["inliers"])))
                    if c != "false best, verified (ranking)":
                        sp_failed = int(best["geometric_inliers"]) < args.min_geometric_inliers
                        c = "true in top N, failed verification (" + ("SP" if sp_failed else "ORB") + ")"
                    detail = " true: " + " ".join(
                        f"m{x['match_frame']}#{x['rank']}:sp{x['geometric_inliers']}/orb{x['matches']}m{x['inliers']}i"
                        for x in true_checks)
            classes[c] += 1
            if args.v:
                print(f"q{i} m{m} {distance:.1f} m s={float(r['score']):.4f} inliers={r['inliers']} "
                      f"verified={r['verified_candidates']} | {c}{detail}")
        if accepted:
            closed.add(m)
        if r["stored"] == "1":
            stored.append(i)
    print(f"TP {classes['TP']} FP {false_positives} of {sum(classes.values())} loop queries:",
          ", ".join(f"{k} {v}" for k, v in classes.most_common() if k != "TP"))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Which stage of loop detection drops a revisit: for every loop query whose frame revisits an
earlier place (the ground-truth rule of kitti_poses.loop_pair_rule), the furthest stage any true
keyframe (a pair by that rule) reached in the ORB source (the run's loop_queries.csv, written
with `LoopClosing.recordQueries: 1`) and, when it reached verification, what verification made of
it (loop_candidates.csv).

usage: loop_queries_report.py POSES.txt RUN_DIR [--from-frame F] [--radius 6]

Source stages, worst first: not_sharing (no true keyframe shares a word), covisible (excluded as
the query's neighbour), few_common_words, below_min_score, low_group_score, grouped (in a kept
group it does not represent), inconsistent (a group's representative, not yet consistent over
three queries), consistent (handed to verification)."""
import argparse
import collections
import csv
import os

from kitti_poses import loop_pair_rule, positions

STAGES = ["not_sharing", "covisible", "few_common_words", "below_min_score", "low_group_score",
          "grouped", "inconsistent", "consistent"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("poses")
    ap.add_argument("run_dir")
    ap.add_argument("--from-frame", type=int, default=0, help="only queries from this frame on")
    ap.add_argument("--radius", type=float, default=6.0)
    a = ap.parse_args()
    pos = positions(a.poses)
    is_pair = loop_pair_rule(pos, radius=a.radius)
    by_query = collections.defaultdict(list)
    with open(os.path.join(a.run_dir, "loop_queries.csv")) as f:
        for r in csv.DictReader(f):
            by_query[int(r["query_frame"])].append(r)
    candidates = collections.defaultdict(list)
    path = os.path.join(a.run_dir, "loop_candidates.csv")
    if os.path.exists(path):
        with open(path) as f:
            for r in csv.DictReader(f):
                candidates[int(r["query_frame"])].append(r)
    # Keyframes of the map, from the records: a revisit query needs one true keyframe to exist.
    keyframe_frames = {int(r["frame"]) for rows in by_query.values() for r in rows}
    counts = collections.Counter()
    print("| query frame | true keyframes in map | best stage | its frame | shared / most | score / bar "
          "| verification (true candidates: frame bow[+cov] outcome) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for q in sorted(by_query):
        if q < a.from_frame:
            continue
        true_kfs = [f for f in keyframe_frames if f < q and is_pair(q, f)]
        if not true_kfs:
            continue
        best, best_row = 0, None
        for r in by_query[q]:
            f = int(r["frame"])
            if not is_pair(q, f):
                continue
            s = STAGES.index(r["stage"])
            if s > best or (s == best and best_row and float(r["score"]) > float(best_row["score"])):
                best, best_row = s, r
        counts[STAGES[best]] += 1
        ver = []
        for c in candidates.get(q, []):
            m = int(c["matched_frame"])
            tag = "T" if is_pair(q, m) else ("near" if c["ground_truth_distance_m"] and
                                             float(c["ground_truth_distance_m"]) <= 10 else "F")
            cov = f"+{c['bow_matches_covisibles']}" if c.get("bow_matches_covisibles") else ""
            ver.append(f"{m}{tag} {c['bow_matches']}{cov} {c['outcome']}")
        if best_row:
            print(f"| {q} | {len(true_kfs)} | {STAGES[best]} | {best_row['frame']} | "
                  f"{best_row['shared_words']} / {best_row['most_shared']} | "
                  f"{float(best_row['score']):.4f} / {float(best_row['min_score']):.4f} | {'; '.join(ver)} |")
        else:
            print(f"| {q} | {len(true_kfs)} | not_sharing | | | | {'; '.join(ver)} |")
    print("\nrevisit queries by the furthest stage a true keyframe reached:")
    for s in STAGES:
        if counts[s]:
            print(f"  {s}: {counts[s]}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The low-texture counts of loop closing (LoopClosing.lowTexture.*) replayed on runs' records.

Reads loop_candidates.csv and loop_confirmations.csv of `hgi_slam run` output folders and
  - tabulates, per ground-truth class (true <= --true-m, look-alike > --false-m), each count as a
    fraction of the keyframe's map points: verification's projected matches over the query's
    points, the confirmation's optimised inliers and reprojected matches over the next keyframe's
    points, and the fused matches at the correction;
  - lists every record whose count check would decide differently under --fractions B than
    under --fractions A (the same run is then not the same run under B; none listed: it is).

  python3 scripts/low_texture_replay.py RUN [RUN ...] [--a 0.4,0.15,0.3,0.4] [--b 0.4,0.15,0.35,0.4]
  python3 scripts/low_texture_replay.py --histogram RUN [RUN ...]   # the projected fractions

--histogram counts each verification candidate once over all the runs given (the same pair
with the same counts in several runs of one render is one candidate).

Fractions are projected,optimised,reprojected,min_scale; 0 leaves a count absolute.
"""
import argparse
import csv
import math
import os
import sys

# ORB-SLAM3's absolute counts, our defaults (closing_settings.h).
PROJECTED, OPTIMISED, REPROJECTED = 80, 50, 100


def threshold(absolute, fraction, points, min_scale):
    """LowTextureSettings::Threshold."""
    if fraction <= 0:
        return absolute
    floor = math.ceil(min_scale * absolute)
    return min(max(math.ceil(fraction * points), floor), absolute)


def parse_fractions(text):
    values = [float(v) for v in text.split(",")]
    if len(values) != 4:
        raise argparse.ArgumentTypeError("need projected,optimised,reprojected,min_scale")
    return values


def read(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def distance(row):
    try:
        return float(row["ground_truth_distance_m"])
    except (KeyError, ValueError):
        return None


def checks(row, kind, fr):
    """(name, count, threshold) for each count check the record went through."""
    p, o, r, s = fr
    out = []
    if kind == "candidate":
        n = int(row["projected_matches"])
        if n > 0:
            out.append(("projected", n, threshold(PROJECTED, p, int(row["query_points"]), s)))
    else:
        pts = int(row["keyframe_points"])
        if int(row["optimised"]) >= 0:
            out.append(("optimised", int(row["optimised"]), threshold(OPTIMISED, o, pts, s)))
        if int(row["reprojected"]) >= 0:
            out.append(("reprojected", int(row["reprojected"]), threshold(REPROJECTED, r, pts, s)))
        if int(row.get("fused", -1)) >= 0:
            out.append(("fused", int(row["fused"]), threshold(PROJECTED, p, pts, s)))
    return out


def histogram(args):
    seen = set()
    counts = {"true": [], "look-alike": []}
    for run in args.runs:
        for row in read(os.path.join(run, "loop_candidates.csv")):
            d = distance(row)
            n, points = int(row["projected_matches"]), int(row["query_points"])
            key = (row["query_frame"], row["matched_frame"], n, points)
            if d is None or n <= 0 or points <= 0 or key in seen:
                continue
            seen.add(key)
            if d <= args.true_m:
                counts["true"].append(n / points)
            elif d > args.false_m:
                counts["look-alike"].append(n / points)
    edges = [0, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.8, math.inf]
    print("| projected / query points | " +
          " | ".join(f"{a:g}-{b:g}" if b != math.inf else f"{a:g}+" for a, b in zip(edges, edges[1:])) + " |")
    print("| --- " * len(edges) + "|")
    for cls in ("true", "look-alike"):
        v = counts[cls]
        print(f"| {cls} ({len(v)}) | " +
              " | ".join(str(sum(a <= x < b for x in v)) for a, b in zip(edges, edges[1:])) + " |")
    if counts["look-alike"]:
        print(f"largest look-alike: {max(counts['look-alike']):.3f}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--a", type=parse_fractions, default=[0.4, 0.15, 0.3, 0.4])
    ap.add_argument("--b", type=parse_fractions, default=[0.4, 0.15, 0.35, 0.4])
    ap.add_argument("--true-m", type=float, default=10.0)
    ap.add_argument("--false-m", type=float, default=20.0)
    ap.add_argument("--histogram", action="store_true",
                    help="only the table of projected matches over the query's points")
    args = ap.parse_args()
    if args.histogram:
        return histogram(args)

    fractions = {}  # (check, class) -> list of (fraction, count, points, run, pair)
    differ = []
    for run in args.runs:
        name = os.path.basename(os.path.normpath(run))
        rows = [("candidate", r) for r in read(os.path.join(run, "loop_candidates.csv"))]
        confirmations = read(os.path.join(run, "loop_confirmations.csv"))
        if confirmations and "keyframe_points" not in confirmations[0]:
            print(f"{run}: loop_confirmations.csv has no keyframe_points (an older run); "
                  "its confirmations are skipped", file=sys.stderr)
            confirmations = []
        rows += [("confirmation", r) for r in confirmations]
        for kind, row in rows:
            d = distance(row)
            cls = None if d is None else ("true" if d <= args.true_m else
                                          "look-alike" if d > args.false_m else None)
            points = int(row["query_points"] if kind == "candidate" else row["keyframe_points"])
            frame = row["query_frame"] if kind == "candidate" else row["frame"]
            pair = f"{frame}->{row['matched_frame']}"
            a, b = checks(row, kind, args.a), checks(row, kind, args.b)
            for (check, n, ta), (_, _, tb) in zip(a, b):
                if cls and points > 0:
                    fractions.setdefault((check, cls), []).append((n / points, n, points, name, pair))
                if (n >= ta) != (n >= tb):
                    differ.append(f"{name} {kind} {pair}: {check} {n}, needs {ta} under A, {tb} under B")

    for check in ("projected", "optimised", "reprojected", "fused"):
        for cls in ("look-alike", "true"):
            v = sorted(fractions.get((check, cls), []))
            if not v:
                continue
            top = v[-1] if cls == "look-alike" else v[0]
            which = "largest" if cls == "look-alike" else "smallest"
            print(f"{check:11s} {cls:10s} {len(v):5d} records, fraction {v[0][0]:.3f}-{v[-1][0]:.3f}; "
                  f"{which}: {top[1]} of {top[2]} points ({top[3]} {top[4]})")
    for cls in ("look-alike", "true"):
        under = sorted(x for x in fractions.get(("optimised", cls), []) if x[1] < OPTIMISED)
        if under:
            print(f"{cls} confirmations under {OPTIMISED} optimised inliers:",
                  ", ".join(f"{n}/{p} = {f:.3f} ({r} {q})" for f, n, p, r, q in under))
    print(f"\nA {args.a} against B {args.b}: {len(differ)} count checks decide differently")
    for line in differ:
        print("  " + line)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Checks the loops a `hgi_slam run --loop ...` accepted against the ground truth.

Usage: loop_closing_report.py POSES.txt RUN_DIR [--radius 6] [--min-gap 50] [--min-travel 30]
                              [--false-distance 10] [--merge-gap 10]

Revisits come from the KITTI poses by the rule of docs/DESIGN section 5 (a frame i revisits
when some j < i - min_gap with at least min_travel metres driven between lies within radius);
runs of revisiting frames (gaps up to merge_gap frames) form revisit segments. A segment is
closed when an accepted loop's query frame lies in it. An accepted loop is false when the
ground-truth distance of its two frames exceeds false_distance metres. Prints one line per
segment and loop, then a summary line; writes RUN_DIR/loop_report.json.
"""
import argparse
import csv
import json
import math
import os
from kitti_poses import positions as read_positions


def revisit_frames(p, radius, min_gap, min_travel):
    travel = [0.0]
    for i in range(1, len(p)):
        travel.append(travel[-1] + math.dist(p[i], p[i - 1]))
    # Grid on x-z so the search stays near-linear.
    cell = radius
    grid = {}
    revisits = []
    for i in range(len(p)):
        j_max = i - min_gap - 1
        if j_max >= 0:
            key = (math.floor(p[j_max][0] / cell), math.floor(p[j_max][2] / cell))
            grid.setdefault(key, []).append(j_max)
        cx, cz = math.floor(p[i][0] / cell), math.floor(p[i][2] / cell)
        hit = False
        for dx in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for j in grid.get((cx + dx, cz + dz), ()):
                    if travel[i] - travel[j] >= min_travel and math.dist(p[i], p[j]) <= radius:
                        hit = True
                        break
                if hit:
                    break
            if hit:
                break
        if hit:
            revisits.append(i)
    return revisits


def segments(frames, merge_gap):
    out = []
    for f in frames:
        if out and f - out[-1][1] <= merge_gap:
            out[-1][1] = f
        else:
            out.append([f, f])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("poses")
    ap.add_argument("run_dir")
    ap.add_argument("--radius", type=float, default=6.0)
    ap.add_argument("--min-gap", type=int, default=50)
    ap.add_argument("--min-travel", type=float, default=30.0)
    ap.add_argument("--false-distance", type=float, default=10.0)
    ap.add_argument("--merge-gap", type=int, default=10)
    a = ap.parse_args()
    p = read_positions(a.poses)
    segs = segments(revisit_frames(p, a.radius, a.min_gap, a.min_travel), a.merge_gap)
    loops = []
    path = os.path.join(a.run_dir, "loops.csv")
    if os.path.exists(path):
        with open(path) as f:
            for r in csv.DictReader(f):
                q, m = int(r["query_frame"]), int(r["matched_frame"])
                loops.append({"query_frame": q, "matched_frame": m,
                              "distance_m": math.dist(p[q], p[m]),
                              "sim3_inliers": int(r["sim3_inliers"]),
                              "projected_matches": int(r["projected_matches"]),
                              "scale": float(r["scale"]),
                              "correction_ms": float(r["correction_ms"]),
                              "essential_graph_ms": float(r["essential_graph_ms"])})
    closed = 0
    seg_out = []
    for s, e in segs:
        hits = [l for l in loops if s <= l["query_frame"] <= e and l["distance_m"] <= a.false_distance]
        closed += bool(hits)
        seg_out.append({"first": s, "last": e, "loops": len(hits)})
        print(f"revisit frames {s}-{e} ({e - s + 1}): {len(hits)} loop(s)" +
              (f", first at frame {hits[0]['query_frame']}" if hits else "  <-- not closed"))
    false = [l for l in loops if l["distance_m"] > a.false_distance]
    for l in loops:
        tag = "FALSE" if l["distance_m"] > a.false_distance else "true"
        print(f"loop {l['query_frame']} -> {l['matched_frame']}: {l['distance_m']:.1f} m ({tag}), "
              f"{l['sim3_inliers']} inliers, {l['projected_matches']} projected, scale {l['scale']:.3f}, "
              f"correction {l['correction_ms']:.0f} ms + essential graph {l['essential_graph_ms']:.0f} ms")
    print(f"summary: {closed} of {len(segs)} revisit segments closed, {len(loops)} loops accepted, "
          f"{len(false)} false (> {a.false_distance} m)")
    if not os.path.isdir(a.run_dir):
        return
    with open(os.path.join(a.run_dir, "loop_report.json"), "w") as f:
        json.dump({"segments": seg_out, "loops": loops, "segments_closed": closed,
                   "segments_total": len(segs), "false_loops": len(false)}, f, indent=2)


if __name__ == "__main__":
    main()

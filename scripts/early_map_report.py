#!/usr/bin/env python3
"""How the map's first keyframes are built: per keyframe of the final map up to a frame, its
keypoints, the good map points it holds and their share (the run's keyframe_points.csv), and the
frame the map was created at with the initialiser's figures (tracking.csv).

usage: early_map_report.py RUN_DIR... [--to-frame 60]"""
import argparse
import csv
import os


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument("--to-frame", type=int, default=60, help="keyframes up to this frame")
    a = ap.parse_args()
    for run in a.run_dirs:
        created = ""
        with open(os.path.join(run, "tracking.csv")) as f:
            for r in csv.DictReader(f):
                if r["method"] == "initialization":
                    created = f"map created at frame {r['frame']}: {r['status']}"
                    break
        rows = []
        with open(os.path.join(run, "keyframe_points.csv")) as f:
            for r in csv.DictReader(f):
                if int(r["frame"]) <= a.to_frame:
                    rows.append(r)
        print(f"{os.path.basename(os.path.normpath(run))}: {created}")
        print("| keyframe frame | keypoints | map points | share |")
        print("| --- | --- | --- | --- |")
        for r in rows:
            k, p = int(r["keypoints"]), int(r["map_points"])
            print(f"| {r['frame']} | {k} | {p} | {p / k:.2f} |" if k else f"| {r['frame']} | 0 | {p} | |")
        print()


if __name__ == "__main__":
    main()

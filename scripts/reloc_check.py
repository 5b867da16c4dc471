#!/usr/bin/env python3
"""Relocalisations of a `hgi_slam run` judged by ground truth, and acceptance rules tried offline.

usage: reloc_check.py RUN_DIR POSES.txt [--trials 2,5,10] [--ratios 0.5] [--pnp 30] [--list]

Reads RUN_DIR/relocalisations.csv (every candidate tried for every lost frame) and
RUN_DIR/tracking.csv. A relocalisation is false when the frame's true position is more than
10 m from the true position of the keyframe it relocalised against (docs/SLAM.md). For each
accepted relocalisation it gives that distance, the distance to the nearest keyframe made
before it (over 10 m: the place was never mapped), the PnP inlier ratio and how many frames were
tracked from it on; then how many true and false ones each rule would keep: a PnP inlier ratio
(inliers / BoW matches), a PnP inlier minimum and a trial of N frames (kept when tracked N frames in a row, the
relocalised frame included; exact for N up to ORB-SLAM2's mMaxFrames, when the run blocked
keyframes after a relocalisation).
"""
import argparse
import csv
import math
import os

from kitti_poses import positions as read_positions

FALSE_DISTANCE_M = 10.0
ACCEPTED = {"accepted", "trusted", "withdrawn", "lost_in_local_map"}


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("poses")
    ap.add_argument("--trials", default="1,2,3,5,10")
    ap.add_argument("--ratios", default="0.5")
    ap.add_argument("--pnp", default="30", help="PnP inlier minimums to try")
    ap.add_argument("--list", action="store_true", help="one line per accepted relocalisation")
    a = ap.parse_args()
    gt = read_positions(a.poses)
    with open(os.path.join(a.run, "tracking.csv")) as f:
        tracking = list(csv.DictReader(f))
    ok = [r["state"] == "OK" for r in tracking]
    keyframe_frames = [int(r["frame"]) for r in tracking if r["keyframe"] == "1"]
    with open(os.path.join(a.run, "relocalisations.csv")) as f:
        attempts = list(csv.DictReader(f))
    tried_frames = len({r["frame"] for r in attempts})
    relocs = []
    for r in attempts:
        if r["outcome"] not in ACCEPTED:
            continue
        frame, kf_frame = int(r["frame"]), int(r["keyframe_frame"])
        d = dist(gt[frame], gt[kf_frame])
        earlier = [k for k in keyframe_frames if k < frame]
        nearest = min((dist(gt[frame], gt[k]) for k in earlier), default=float("inf"))
        run = 0  # frames tracked from the relocalised one on
        # Withdrawn trial frames are LOST in tracking.csv: count them back from the outcome.
        i = frame
        while i < len(tracking) and (ok[i] or tracking[i]["method"].endswith("(withdrawn)")):
            run += 1
            i += 1
        bow = int(r["bow_matches"])
        ratio = int(r["pnp_inliers"]) / bow if bow else 0.0
        relocs.append(dict(frame=frame, kf_frame=kf_frame, d=d, nearest=nearest, run=run,
                           ratio=ratio, bow=bow, pnp=int(r["pnp_inliers"]),
                           final=int(r["final_inliers"]), local=int(r["local_map_inliers"]),
                           outcome=r["outcome"], false=d > FALSE_DISTANCE_M))
    n_false = sum(r["false"] for r in relocs)
    print(f"{a.run}: {tried_frames} frames tried to relocalise, {len(relocs)} relocalisations "
          f"accepted by the relocaliser: {len(relocs) - n_false} true, {n_false} false "
          f"(> {FALSE_DISTANCE_M:g} m from the candidate's frame by ground truth); "
          f"{sum(r['nearest'] > FALSE_DISTANCE_M for r in relocs)} in never-mapped places")
    outcomes = {}
    for r in relocs:
        key = (r["outcome"], "false" if r["false"] else "true")
        outcomes[key] = outcomes.get(key, 0) + 1
    print("outcomes:", ", ".join(f"{o} {t}: {n}" for (o, t), n in sorted(outcomes.items())))
    if a.list:
        print("frame,keyframe_frame,gt_distance_m,nearest_keyframe_m,bow,pnp,ratio,final,"
              "local_map,frames_tracked,outcome,verdict")
        for r in relocs:
            print(f"{r['frame']},{r['kf_frame']},{r['d']:.1f},{r['nearest']:.1f},{r['bow']},"
                  f"{r['pnp']},{r['ratio']:.2f},{r['final']},{r['local']},{r['run']},"
                  f"{r['outcome']},{'FALSE' if r['false'] else 'true'}")
    for q in [float(x) for x in a.ratios.split(",") if x]:
        kept = [r for r in relocs if r["ratio"] >= q]
        print(f"PnP inlier ratio >= {q:g}: keeps {sum(not r['false'] for r in kept)} true, "
              f"{sum(r['false'] for r in kept)} false")
    for m in [int(x) for x in a.pnp.split(",") if x]:
        kept = [r for r in relocs if r["pnp"] >= m]
        print(f"PnP inliers >= {m}: keeps {sum(not r['false'] for r in kept)} true, "
              f"{sum(r['false'] for r in kept)} false")
    for n in [int(x) for x in a.trials.split(",") if x]:
        kept = [r for r in relocs if r["run"] >= n]
        print(f"trial {n} frames: keeps {sum(not r['false'] for r in kept)} true, "
              f"{sum(r['false'] for r in kept)} false")


if __name__ == "__main__":
    main()

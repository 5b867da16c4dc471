#!/usr/bin/env python3
"""Compares the loops of an orb run and an hgi run of `hgi_slam run` on one sequence, loop by
loop, and tells for each revisit why a mode missed it (stdlib only).

    python3 scripts/slam_loop_compare.py ORB_RUN HGI_RUN POSES [--window FRAMES]

ORB_RUN, HGI_RUN: --out folders (loops.csv; the hgi run also hgi_frames.csv, hgi_matches.csv);
POSES: the ground truth (KITTI poses, one line per frame). For every loop either run accepted,
it prints the other run's loop at the same revisit (query frames within --window), and for the
hgi run: the HGI frames near the query with their accepted matches (ground-truth distance of the
match, so a true revisit shows), whether a stored HGI frame lies near the matched frame, and
which keyframe queries took those matches up (mapped keyframe, candidates handed on). Then every
true HGI match (ground truth under 10 m, more than --min-gap frames back) grouped by revisit.
Last, per run: the ground-truth revisits (frames within 10 m of a frame more than --min-gap
back) with how many of their frames, and of the frames they revisit, were tracked (a revisit of
an unmapped place cannot be closed), and the relocalisations farther than 10 m by ground truth
from every earlier keyframe (the map held no keyframe of that place: a likely wrong place)
(tracking.csv).
"""
import argparse
import csv
import math
import os
import sys
from kitti_poses import positions

FALSE_LOOP_M = 10.0  # the tables' false-loop distance


def rows(path):
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def dist(gt, a, b):
    if a >= len(gt) or b >= len(gt):
        return float("nan")
    return math.dist(gt[a], gt[b])


def near(items, key, frame, window):
    return [r for r in items if abs(int(r[key]) - frame) <= window]


def tracking(run):
    """frame -> (tracked, keyframe, relocalised) from the run's tracking.csv."""
    return {int(r["frame"]): (r["state"] == "OK", r["keyframe"] == "1", r["relocalized"] == "1")
            for r in rows(os.path.join(run, "tracking.csv"))}


def gt_revisits(gt, min_gap, step=3):
    """Runs of frames within FALSE_LOOP_M of a frame more than min_gap back: [first, last,
    revisited frames]; earlier frames sampled every `step` frames (speed)."""
    groups = []
    for q in range(len(gt)):
        old = [(math.dist(gt[i], gt[q]), i) for i in range(0, q - min_gap, step)]
        if not old or min(old)[0] >= FALSE_LOOP_M:
            continue
        m = min(old)[1]
        if groups and q - groups[-1][1] <= 5:
            groups[-1][1] = q
            groups[-1][2].append(m)
        else:
            groups.append([q, q, [m]])
    return groups


def describe_tracking(name, run, gt, revisits):
    t = tracking(run)
    if not t:
        return ["%s run: no tracking.csv" % name]
    ok = lambda f: t.get(f, (False,))[0]
    lines = ["%s run: %d of %d frames tracked" % (name, sum(1 for f in t if ok(f)), len(t))]
    for first, last, old in revisits:
        lines.append("  ground-truth revisit %d-%d -> %d-%d: %d of %d frames tracked, %d of %d "
                     "nearest earlier frames tracked" % (
                         first, last, old[0], old[-1], sum(1 for f in range(first, last + 1)
                                                           if ok(f)),
                         last - first + 1, sum(1 for m in old if ok(m)), len(old)))
    keyframes, wrong, relocs = [], [], 0
    for f in sorted(t):
        if t[f][2]:
            relocs += 1
            d, k = min((math.dist(gt[k], gt[f]), k) for k in keyframes) if keyframes else (
                float("inf"), -1)
            if d > FALSE_LOOP_M:
                wrong.append("%d (%.0f m from keyframe frame %d)" % (f, d, k))
        if t[f][1]:
            keyframes.append(f)
    lines.append("  %d relocalisations, %d more than %.0f m from every earlier keyframe%s" % (
        relocs, len(wrong), FALSE_LOOP_M, (": " + ", ".join(wrong[:8]) +
                                           (", ..." if len(wrong) > 8 else "")) if wrong else ""))
    return lines


def describe_hgi(frame, gt, hgi_frames, matches, window, min_gap):
    lines = []
    acc = [r for r in near(hgi_frames, "hgi_frame", frame, window) if r["accepted"] == "1"]
    stored_near = len([r for r in near(hgi_frames, "hgi_frame", frame, window)
                       if r["stored"] == "1"])
    lines.append("  HGI frames within %d frames of %d: %d processed, %d stored, %d accepted" % (
        window, frame, len(near(hgi_frames, "hgi_frame", frame, window)), stored_near, len(acc)))
    for r in acc:
        f, m = int(r["hgi_frame"]), int(r["match_frame"])
        d = dist(gt, f, m)
        kind = ("revisit" if d < FALSE_LOOP_M and f - m > min_gap else
                "recent" if f - m <= min_gap else "wrong place")
        lines.append("    HGI frame %d -> %d (score %.3f, %.1f m by ground truth: %s)" % (
            f, m, float(r["score"]), d, kind))
    for h in near(matches, "query_frame", frame, 2 * window):
        lines.append("    keyframe %s (frame %s) took HGI %s -> %s: %s" % (
            h["query_keyframe"], h["query_frame"], h["hgi_frame"], h["match_frame"],
            "mapped to keyframe %s (frame %s), %s candidates handed on" % (
                h["mapped_keyframe"], h["mapped_frame"], h["candidates"])
            if h["mapped"] == "1" else "no keyframe near the matched frame"))
    return lines


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("orb")
    p.add_argument("hgi")
    p.add_argument("poses")
    p.add_argument("--window", type=int, default=15, help="frames around a query (1.5 s at 10 Hz)")
    p.add_argument("--min-gap", type=int, default=300, help="frames back for a revisit")
    a = p.parse_args(argv)
    gt = positions(a.poses)
    orb_loops = rows(os.path.join(a.orb, "loops.csv"))
    hgi_loops = rows(os.path.join(a.hgi, "loops.csv"))
    hgi_frames = rows(os.path.join(a.hgi, "hgi_frames.csv"))
    matches = rows(os.path.join(a.hgi, "hgi_matches.csv"))
    if not hgi_frames:
        print("note: %s has no hgi_frames.csv (a run before the diagnostic)" % a.hgi)

    def fmt(l):
        q, m = int(l["query_frame"]), int(l["matched_frame"])
        return "%d -> %d (%.1f m by ground truth, %s, %s Sim3 inliers, %s projected)" % (
            q, m, dist(gt, q, m), l["source"], l["sim3_inliers"], l["projected_matches"])

    print("orb loops: %d, hgi loops: %d" % (len(orb_loops), len(hgi_loops)))
    seen = []
    for name, own, other in (("orb", orb_loops, hgi_loops), ("hgi", hgi_loops, orb_loops)):
        for l in own:
            q = int(l["query_frame"])
            if any(abs(q - s) <= 5 * a.window for s in seen):
                continue
            seen.append(q)
            twin = near(other, "query_frame", q, 5 * a.window)
            print("\n%s loop %s" % (name, fmt(l)))
            for t in twin:
                print("  %s loop %s" % ("hgi" if name == "orb" else "orb", fmt(t)))
            if not twin:
                print("  the %s run closed no loop at this revisit" % ("hgi" if name == "orb" else "orb"))
            m = int(l["matched_frame"])
            stored = [r for r in near(hgi_frames, "hgi_frame", m, a.window) if r["stored"] == "1"]
            print("  HGI frames stored within %d frames of the matched frame %d: %s" % (
                a.window, m, " ".join(r["hgi_frame"] for r in stored) or "none"))
            for line in describe_hgi(q, gt, hgi_frames, matches, a.window, a.min_gap):
                print(line)

    revisits = [r for r in hgi_frames if r["accepted"] == "1"
                and int(r["hgi_frame"]) - int(r["match_frame"]) > a.min_gap
                and dist(gt, int(r["hgi_frame"]), int(r["match_frame"])) < FALSE_LOOP_M]
    wrong = [r for r in hgi_frames if r["accepted"] == "1"
             and dist(gt, int(r["hgi_frame"]), int(r["match_frame"])) >= FALSE_LOOP_M]
    accepted = [r for r in hgi_frames if r["accepted"] == "1"]
    print("\nHGI detector: %d HGI frames, %d accepted matches: %d true revisits (> %d frames "
          "back, < %.0f m), %d at a wrong place (>= %.0f m), the rest recent frames" % (
              len(hgi_frames), len(accepted), len(revisits), a.min_gap, FALSE_LOOP_M, len(wrong),
              FALSE_LOOP_M))
    taken = {h["hgi_frame"]: h for h in matches}
    groups = []
    for r in revisits:
        f = int(r["hgi_frame"])
        if groups and f - groups[-1][-1] <= 5 * a.window:
            groups[-1].append(f)
        else:
            groups.append([f])
    for g in groups:
        hs = [taken.get(str(f)) for f in g]
        mapped = [h for h in hs if h and h["mapped"] == "1"]
        cands = sum(int(h["candidates"]) for h in mapped)
        closed = near(hgi_loops, "query_frame", g[0], 5 * a.window + (g[-1] - g[0]))
        print("  revisit at HGI frames %d-%d: %d true matches, %d taken up by a keyframe query, "
              "%d mapped, %d candidates handed on; hgi loop there: %s" % (
                  g[0], g[-1], len(g), len([h for h in hs if h]), len(mapped), cands,
                  "; ".join(fmt(l) for l in closed) or "none (rejected by verification or "
                  "never handed on)"))
    print()
    revisits = gt_revisits(gt, a.min_gap)
    for name, run in (("orb", a.orb), ("hgi", a.hgi)):
        for line in describe_tracking(name, run, gt, revisits):
            print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

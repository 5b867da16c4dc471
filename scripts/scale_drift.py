#!/usr/bin/env python3
"""Local scale drift of a `hgi_slam run` output folder on a KITTI-layout input.

Prints, per window of W frames (default 50), the estimated distance travelled over the window
divided by the ground-truth distance, relative to the first window, and the log-linear trend
as the scale change per 100 frames. Reads trajectory_kitti.txt and ground_truth_kitti.txt.

usage: scripts/scale_drift.py RUN_DIR [W]
"""
import math
import sys
from kitti_poses import positions


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    run, window = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 50
    est = positions(run + "/trajectory_kitti.txt")
    gt = positions(run + "/ground_truth_kitti.txt")
    n = min(len(est), len(gt))
    ratios = []
    for s in range(0, n - window, window):
        travelled = math.dist(gt[s], gt[s + window])
        if travelled > 1e-6:
            ratios.append((s, math.dist(est[s], est[s + window]) / travelled))
    if len(ratios) < 2 or ratios[0][1] <= 0:
        sys.exit("scale_drift: fewer than two windows with motion")
    r0 = ratios[0][1]
    print(" ".join("%.3f" % (r / r0) for _, r in ratios))
    xs = [s for s, r in ratios if r > 0]
    ys = [math.log(r / r0) for _, r in ratios if r > 0]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    print("scale change per 100 frames: %+.2f%%" % (100 * (math.exp(100 * slope) - 1)))


if __name__ == "__main__":
    main()

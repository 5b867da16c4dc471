"""Reading KITTI-format pose files (12 numbers per line, a 3x4 [R|t] row-major), shared by the
report scripts."""

import math


def positions(path):
    """The camera positions (x, y, z) of a KITTI pose file, one per 12-number line."""
    out = []
    with open(path) as f:
        for line in f:
            v = [float(x) for x in line.split()]
            if len(v) == 12:
                out.append((v[3], v[7], v[11]))
    return out


def loop_pair_rule(pos, min_gap=50, min_travel=30.0, radius=6.0):
    """The loop ground truth of docs/LOOPS.md over camera positions: is_pair(i, j) is true when
    frame i revisits frame j (more than min_gap frames and at least min_travel metres driven
    after it, within radius metres of it)."""
    travel = [0.0]
    for i in range(1, len(pos)):
        travel.append(travel[-1] + math.dist(pos[i], pos[i - 1]))

    def is_pair(i, j):
        return (i - j > min_gap and travel[i] - travel[j] >= min_travel
                and math.dist(pos[i], pos[j]) <= radius)

    return is_pair

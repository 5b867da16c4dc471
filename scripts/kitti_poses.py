"""Reading KITTI-format pose files (12 numbers per line, a 3x4 [R|t] row-major), shared by the
report scripts."""


def positions(path):
    """The camera positions (x, y, z) of a KITTI pose file, one per 12-number line."""
    out = []
    with open(path) as f:
        for line in f:
            v = [float(x) for x in line.split()]
            if len(v) == 12:
                out.append((v[3], v[7], v[11]))
    return out

#!/usr/bin/env python3
"""Reference numbers for `hgi_slam eval ate|rpe`, computed with numpy from evo's definitions.

An independent re-implementation (not evo's code) of evo's sync.associate_trajectories,
geometry.umeyama_alignment, metrics.APE / metrics.RPE and filters.filter_pairs_by_index /
filter_pairs_by_path, used by scripts/evo_crosscheck.sh. KITTI rotations are used as stored,
as evo does. Prints a JSON object of statistics per configuration.

Usage: evo_numpy.py ESTIMATE_TUM GROUND_TRUTH_KITTI GROUND_TRUTH_TIMES
"""
import json
import sys

import numpy as np


def read_tum(path):
    rows = np.array([[float(v) for v in line.split()] for line in open(path)
                     if line.strip() and not line.startswith('#')])
    poses = []
    for r in rows:
        x, y, z, w = r[4:8] / np.linalg.norm(r[4:8])
        rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = rot, r[1:4]
        poses.append(pose)
    return rows[:, 0], poses


def read_kitti(path, times_path):
    poses = []
    for line in open(path):
        pose = np.eye(4)
        pose[:3, :] = np.array([float(v) for v in line.split()]).reshape(3, 4)
        poses.append(pose)
    return np.array([float(t) for t in open(times_path) if t.strip()]), poses


def associate(t_ref, t_est, max_diff=0.01):
    """Each stamp of the shorter list takes the nearest of the longer one (first on a tie)."""
    est_longer = len(t_est) > len(t_ref)
    short, long_ = (t_ref, t_est) if est_longer else (t_est, t_ref)
    ids_short, ids_long = [], []
    for i, stamp in enumerate(short):
        diffs = np.abs(long_ - stamp)
        k = int(np.argmin(diffs))
        if diffs[k] <= max_diff:
            ids_short.append(i)
            ids_long.append(k)
    return (ids_short, ids_long) if est_longer else (ids_long, ids_short)


def umeyama(x, y, with_scale):
    m, n = x.shape
    mean_x, mean_y = x.mean(axis=1), y.mean(axis=1)
    sigma_x = np.linalg.norm(x - mean_x[:, None]) ** 2 / n
    cov = (y - mean_y[:, None]) @ (x - mean_x[:, None]).T / n
    u, d, v = np.linalg.svd(cov)
    s = np.eye(m)
    if np.linalg.det(u) * np.linalg.det(v) < 0:
        s[m - 1, m - 1] = -1
    r = u @ s @ v
    c = np.trace(np.diag(d) @ s) / sigma_x if with_scale else 1.0
    return r, mean_y - c * r @ mean_x, c


def inverse(pose):
    out = np.eye(4)
    out[:3, :3] = pose[:3, :3].T
    out[:3, 3] = -pose[:3, :3].T @ pose[:3, 3]
    return out


def angle_deg(rot):
    sin = np.linalg.norm([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]]) / 2
    return float(np.degrees(np.arctan2(sin, (np.trace(rot) - 1) / 2)))


def pose_error(err, relation):
    if relation == 'trans':
        return np.linalg.norm(err[:3, 3])
    if relation == 'rot':
        return angle_deg(err[:3, :3])
    return np.linalg.norm(err - np.eye(4))


def statistics(errors):
    e = np.array(errors)
    return {'rmse': float(np.sqrt(np.mean(e ** 2))), 'mean': float(np.mean(e)),
            'median': float(np.median(e)), 'std': float(np.std(e)), 'min': float(np.min(e)),
            'max': float(np.max(e)), 'sse': float(np.sum(e ** 2)), 'count': int(e.size)}


def pairs_by_index(n, delta, all_pairs):
    if all_pairs:
        return [(i, i + delta) for i in range(n) if i + delta < n]
    ids = list(range(0, n, delta))
    return list(zip(ids, ids[1:]))


def pairs_by_path(poses, delta, tol, all_pairs):
    pos = np.array([p[:3, 3] for p in poses])
    if all_pairs:
        dist = np.concatenate(([0], np.cumsum(np.linalg.norm(pos[:-1] - pos[1:], axis=1))))
        pairs = []
        for i in range(dist.size - 1):
            ahead = dist[i + 1:] - dist[i]
            k = int(np.argmin(np.abs(ahead - delta)))
            if abs(ahead[k] - delta) <= tol:
                pairs.append((i, k + i + 1))
        return pairs
    ids, path = [], 0.0
    for i in range(len(pos)):
        path += np.linalg.norm(pos[i] - pos[i - 1]) if i else 0.0
        if path >= delta:
            ids.append(i)
            path = 0.0
    return list(zip(ids, ids[1:]))


def main(est_path, gt_path, times_path):
    t_est, est = read_tum(est_path)
    t_ref, ref = read_kitti(gt_path, times_path)
    ids_ref, ids_est = associate(t_ref, t_est)
    ref = [ref[i] for i in ids_ref]
    est = [est[i] for i in ids_est]

    def aligned(mode):
        x = np.array([p[:3, 3] for p in est]).T
        y = np.array([q[:3, 3] for q in ref]).T
        r, t, c = umeyama(x, y, mode == 'sim3')
        out = []
        for p in est:
            q = p.copy()
            q[:3, :3] = r @ p[:3, :3]
            q[:3, 3] = c * r @ p[:3, 3] + t
            out.append(q)
        return out

    result = {}
    for mode in ('sim3', 'se3'):
        a = aligned(mode)
        result[f'ape_{mode}_trans'] = statistics(
            [np.linalg.norm(q[:3, 3] - p[:3, 3]) for q, p in zip(ref, a)])
        for relation in ('rot', 'full'):
            result[f'ape_{mode}_{relation}'] = statistics(
                [pose_error(inverse(p) @ q, relation) for q, p in zip(ref, a)])
    a = aligned('sim3')

    def rpe(pairs, relation):
        return statistics([pose_error(inverse(inverse(ref[i]) @ ref[j]) @ (inverse(a[i]) @ a[j]),
                                      relation) for i, j in pairs])

    result['rpe_f1_trans'] = rpe(pairs_by_index(len(ref), 1, False), 'trans')
    result['rpe_f10_rot'] = rpe(pairs_by_index(len(ref), 10, False), 'rot')
    result['rpe_f10_all_full'] = rpe(pairs_by_index(len(ref), 10, True), 'full')
    result['rpe_m100_trans'] = rpe(pairs_by_path(a, 100, 10, False), 'trans')
    result['rpe_m50_all_trans'] = rpe(pairs_by_path(a, 50, 5, True), 'trans')
    result['rpe_m100_ref_trans'] = rpe(pairs_by_path(ref, 100, 10, False), 'trans')
    json.dump(result, sys.stdout, indent=1)


if __name__ == '__main__':
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])

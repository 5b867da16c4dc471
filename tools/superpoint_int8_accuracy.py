#!/usr/bin/python3
"""int8 SuperPoint TorchScript against float on a set of images, in Python.

The metric of BM_Int8Accuracy (bench/superpoint_engine_bench.cc) with a copy of hgi-slam's
post-processing (src/hgi/feature/superpoint_postprocess.cc: softmax, threshold 0.015, box
NMS 4, border 4, top 1000; descriptors L2-normalised per cell, sampled bilinearly, normalised
again): the share of float keypoints with an int8 keypoint within 1 working pixel, at the same
pixel, and the mean cosine of the descriptors sampled at the float keypoints. For comparing
int8 files on image sets the bench has no option for (it gives the same figures on its sets).

  /usr/bin/python3 tools/superpoint_int8_accuracy.py --float build/models/superpoint_v1_float.pt \\
      --int8 build/models/superpoint_v1_int8.pt --images IMAGES... [--widths 320 416 512 616]

Needs python3-torch and python3-opencv (Debian bookworm: torch 1.13).
"""

import argparse
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from export_superpoint_torch import CELL, ENGINE, read_gray, to_input  # noqa: E402

# src/hgi/feature/superpoint_postprocess.h defaults.
CONFIDENCE_THRESHOLD = 0.015
NMS_RADIUS = 4
BORDER = 4
MAX_KEYPOINTS = 1000


def heatmap(semi):
    """Softmax over the 65 channels, dustbin dropped, cells to pixels."""
    s = semi[0]
    e = np.exp(s - s.max(0, keepdims=True))
    p = (e / e.sum(0, keepdims=True))[:CELL * CELL]
    _, hc, wc = p.shape
    return p.reshape(CELL, CELL, hc, wc).transpose(2, 0, 3, 1).reshape(hc * CELL, wc * CELL)


def keypoints(h):
    """Greedy box NMS in decreasing confidence, row-major order breaking ties."""
    ys, xs = np.nonzero(h >= CONFIDENCE_THRESHOLD)
    order = np.argsort(-h[ys, xs], kind="stable")
    suppressed = np.zeros(h.shape, bool)
    out, (rows, cols), r = [], h.shape, NMS_RADIUS
    for i in order:
        y, x = ys[i], xs[i]
        if suppressed[y, x]:
            continue
        suppressed[max(0, y - r):y + r + 1, max(0, x - r):x + r + 1] = True
        if BORDER <= x < cols - BORDER and BORDER <= y < rows - BORDER:
            out.append((x, y))
            if len(out) >= MAX_KEYPOINTS:
                break
    return np.array(out, np.float32).reshape(-1, 2)


def descriptors(desc, kp):
    d = desc[0]
    _, hc, wc = d.shape
    d = d / np.maximum(np.linalg.norm(d, axis=0, keepdims=True), 1e-12)
    half = (CELL - 1) / 2.0
    u = np.clip((kp[:, 0] - half) / CELL, 0, wc - 1)
    v = np.clip((kp[:, 1] - half) / CELL, 0, hc - 1)
    u0, v0 = np.minimum(u.astype(int), wc - 1), np.minimum(v.astype(int), hc - 1)
    u1, v1 = np.minimum(u0 + 1, wc - 1), np.minimum(v0 + 1, hc - 1)
    fu, fv = u - u0, v - v0
    o = (d[:, v0, u0] * (1 - fu) * (1 - fv) + d[:, v0, u1] * fu * (1 - fv) +
         d[:, v1, u0] * (1 - fu) * fv + d[:, v1, u1] * fu * fv)
    return o / np.maximum(np.linalg.norm(o, axis=0, keepdims=True), 1e-12)


def features(model, gray, width):
    with torch.no_grad():
        semi, desc = model(to_input(gray, width))
    return keypoints(heatmap(semi.numpy())), desc.numpy()


def agreement(float_model, int8_model, grays, width):
    within = same = cosine = reference = int8_count = 0
    for gray in grays:
        kf, df = features(float_model, gray, width)
        kq, dq = features(int8_model, gray, width)
        int8_count += len(kq)
        if len(kf) and len(kq):
            dist = np.sqrt(((kf[:, None, :] - kq[None, :, :]) ** 2).sum(-1)).min(1)
            within += int((dist <= 1.0).sum())
            same += int((dist < 0.5).sum())
        cosine += float((descriptors(df, kf) * descriptors(dq, kf)).sum())
        reference += len(kf)
    n = max(1, reference)
    return {"within_1px": within / n, "same_px": same / n, "desc_cosine": cosine / n,
            "kp_float": reference / len(grays), "kp_int8": int8_count / len(grays)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--float", required=True, dest="float_pt", help="superpoint_v1_float.pt")
    ap.add_argument("--int8", required=True, nargs="+", help="int8 TorchScript file(s)")
    ap.add_argument("--images", required=True, nargs="+", help="gray or colour images")
    ap.add_argument("--widths", type=int, nargs="+", default=[320, 416, 512, 616])
    args = ap.parse_args()
    torch.backends.quantized.engine = ENGINE
    torch.set_num_threads(1)
    grays = [read_gray(p) for p in args.images]
    float_model = torch.jit.load(args.float_pt)
    print("| int8 file | width | keypoints float / int8 | same pixel | within 1 px | cosine |")
    print("| --- | --- | --- | --- | --- | --- |")
    for path in args.int8:
        int8_model = torch.jit.load(path)
        for width in args.widths:
            a = agreement(float_model, int8_model, grays, width)
            print(f"| {path} | {width} | {a['kp_float']:.1f} / {a['kp_int8']:.1f} | "
                  f"{a['same_px']:.3f} | {a['within_1px']:.3f} | {a['desc_cosine']:.4f} |",
                  flush=True)


if __name__ == "__main__":
    main()

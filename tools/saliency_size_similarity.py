#!/usr/bin/env python3
"""Compares saliency maps of the attention-centre model at smaller input sizes with the
original 640x480 letterbox, on the images given, and times one forward pass per size.

Each map is made as hgi-slam makes it (src/hgi/feature/saliency_model.cc): the 8-bit gray
image as RGB in [0,1], resized in float into the letterbox rectangle of a zero canvas, the
output cropped to that rectangle, resized to the image size and min-max normalised. Per size
it prints the median over the images of
  - Pearson r of the map against the 640x480 map,
  - the distance in image pixels between the two maps' peaks,
  - the overlap (intersection over union) of the top 5% pixels of the two maps,
and the median time of a cv2.dnn forward pass with 1 and 2 threads.

    /usr/bin/python3 tools/saliency_size_similarity.py --reference ORIGINAL.onnx \
        --models A.onnx B.onnx ... --images IMG...
A model's input size is read from the file (resize_saliency_onnx.py writes it there).
"""

import argparse
import os
import time

import cv2
import numpy as np
import onnx

# Share of the pixels taken as "the salient region" for the overlap figure.
TOP_SHARE = 0.05
TIMING_REPEATS = 7


def model_size(path):
    dims = onnx.load(path).graph.input[0].type.tensor_type.shape.dim
    return dims[3].dim_value, dims[2].dim_value  # width, height


def letterbox_rect(image_wh, input_wh):
    iw, ih = image_wh
    w_in, h_in = input_wh
    scale = min(w_in / iw, h_in / ih)
    w = min(max(int(round(iw * scale)), 1), w_in)
    h = min(max(int(round(ih * scale)), 1), h_in)
    return (w_in - w) // 2, (h_in - h) // 2, w, h


def saliency(net, input_wh, gray, shift=0):
    """`shift` px moves the image down inside the canvas (a noise floor: same model, same
    padding, another placement)."""
    rgb = cv2.cvtColor(gray, cv2.COLOR_GRAY2RGB).astype(np.float32) / 255.0
    x, y, w, h = letterbox_rect((gray.shape[1], gray.shape[0]), input_wh)
    y = min(y + shift, input_wh[1] - h)
    canvas = np.zeros((input_wh[1], input_wh[0], 3), np.float32)
    canvas[y:y + h, x:x + w] = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_LINEAR)
    net.setInput(cv2.dnn.blobFromImage(canvas))
    out = net.forward()[0, 0]
    if out.shape != (input_wh[1], input_wh[0]):
        out = cv2.resize(out, input_wh, interpolation=cv2.INTER_LINEAR)
    full = cv2.resize(out[y:y + h, x:x + w], (gray.shape[1], gray.shape[0]),
                      interpolation=cv2.INTER_LINEAR)
    lo, hi = float(full.min()), float(full.max())
    return (full - lo) / (hi - lo) if hi > lo else np.zeros_like(full)


def top_mask(m):
    return m >= np.quantile(m, 1.0 - TOP_SHARE)


def compare(ref, m):
    r = float(np.corrcoef(ref.ravel(), m.ravel())[0, 1])
    pr = np.unravel_index(np.argmax(ref), ref.shape)
    pm = np.unravel_index(np.argmax(m), m.shape)
    peak = float(np.hypot(pr[0] - pm[0], pr[1] - pm[1]))
    a, b = top_mask(ref), top_mask(m)
    iou = float(np.logical_and(a, b).sum() / max(np.logical_or(a, b).sum(), 1))
    return r, peak, iou


def forward_ms(net, input_wh, threads):
    cv2.setNumThreads(threads)
    blob = np.random.default_rng(0).random((1, 3, input_wh[1], input_wh[0]), dtype=np.float32)
    net.setInput(blob)
    net.forward()  # warm-up
    times = []
    for _ in range(TIMING_REPEATS):
        net.setInput(blob)
        t = time.perf_counter()
        net.forward()
        times.append((time.perf_counter() - t) * 1e3)
    return float(np.median(times))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reference", required=True)
    p.add_argument("--models", nargs="+", required=True)
    p.add_argument("--images", nargs="+", required=True)
    p.add_argument("--no-timing", action="store_true")
    p.add_argument("--shift", type=int, default=0,
                   help="also compare the reference with the image moved down by this many px")
    args = p.parse_args()
    grays = [cv2.imread(f, cv2.IMREAD_GRAYSCALE) for f in args.images]
    for f, g in zip(args.images, grays):
        if g is None:
            raise SystemExit(f"error: {f}: not an image")
    ref_wh = model_size(args.reference)
    ref_net = cv2.dnn.readNetFromONNX(args.reference)
    cv2.setNumThreads(2)
    refs = [saliency(ref_net, ref_wh, g) for g in grays]
    sizes = {g.shape[::-1] for g in grays}
    print(f"{len(grays)} images, sizes {sorted(sizes)}; figures: median (min for r) over images")
    print("| model input | Pearson r median (min) | peak distance px median | top-5% IoU median | "
          "forward ms 1 thread | forward ms 2 threads |")
    print("| --- | --- | --- | --- | --- | --- |")
    if args.shift:
        stats = np.array([compare(ref, saliency(ref_net, ref_wh, g, args.shift))
                          for ref, g in zip(refs, grays)])
        print(f"| {ref_wh[0]}x{ref_wh[1]} moved down {args.shift} px | {np.median(stats[:, 0]):.3f} "
              f"({stats[:, 0].min():.3f}) | {np.median(stats[:, 1]):.1f} | "
              f"{np.median(stats[:, 2]):.2f} | | |", flush=True)
    for path in [args.reference] + args.models:
        wh = model_size(path)
        net = cv2.dnn.readNetFromONNX(path)
        cv2.setNumThreads(2)
        stats = np.array([compare(ref, saliency(net, wh, g)) for ref, g in zip(refs, grays)])
        t1 = t2 = float("nan")
        if not args.no_timing:
            t1 = forward_ms(net, wh, 1)
            t2 = forward_ms(net, wh, 2)
        print(f"| {wh[0]}x{wh[1]} ({os.path.basename(path)}) | {np.median(stats[:, 0]):.3f} "
              f"({stats[:, 0].min():.3f}) | {np.median(stats[:, 1]):.1f} | "
              f"{np.median(stats[:, 2]):.2f} | {t1:.1f} | {t2:.1f} |", flush=True)


if __name__ == "__main__":
    main()

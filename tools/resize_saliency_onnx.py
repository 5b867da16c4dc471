#!/usr/bin/env python3
"""Rewrites the attention-centre saliency ONNX (fixed input 1x3x480x640) for another input size.

The network is fully convolutional except for constants that encode the input size: the graph
input shape, the Reshape shapes of the GroupNorm blocks ([1,8,(C/8)*h,w] and back [1,C,h,w],
h and w the feature map size at that stride) and the last Resize ("tile"), which broadcasts the
map's maximum [1,1,1,1] to [1,1,480,640] with scales that are the output size itself. The
decoder's other Resize nodes use relative scales (8, 16, 32) and need no change. Every
rewritten constant is checked: a Reshape keeps its element count at the new size (from ONNX
shape inference), and the file is written only when cv2.dnn

  (a) gives the same output as the original at the original size (max |d| < 1e-5), and
  (b) runs the new file at H x W with an output of shape [1,1,H,W].

    /usr/bin/python3 tools/resize_saliency_onnx.py --onnx IN --height H --width W --out OUT

Needs python3-onnx, python3-numpy and python3-opencv (Debian packages).
"""

import argparse
import copy
import os
import sys
import tempfile

import cv2
import numpy as np
import onnx
from onnx import numpy_helper, shape_inference

# The deepest feature map of the MobileNetV3 backbone is at stride 32.
STRIDE = 32
# (a): the rewritten graph at the original size must reproduce the original.
SAME_SIZE_TOLERANCE = 1e-5


def input_hw(model):
    dims = model.graph.input[0].type.tensor_type.shape.dim
    if len(dims) != 4 or dims[0].dim_value != 1 or dims[1].dim_value != 3:
        raise ValueError("input is not [1,3,H,W]")
    return dims[2].dim_value, dims[3].dim_value


def inferred_shapes(model):
    inferred = shape_inference.infer_shapes(model)
    shapes = {}
    for v in list(inferred.graph.value_info) + list(inferred.graph.input) + list(inferred.graph.output):
        shapes[v.name] = [d.dim_value for d in v.type.tensor_type.shape.dim]
    return shapes


def scaled(value, factor_num, factor_den, what):
    if (value * factor_num) % factor_den:
        raise ValueError(f"{what}: {value} * {factor_num}/{factor_den} is not an integer")
    return value * factor_num // factor_den


def resize_model(model, height, width):
    """Returns a copy of `model` for input [1,3,height,width] and a log of what changed."""
    h0, w0 = input_hw(model)
    out = copy.deepcopy(model)
    graph = out.graph
    graph.input[0].type.tensor_type.shape.dim[2].dim_value = height
    graph.input[0].type.tensor_type.shape.dim[3].dim_value = width
    init = {t.name: t for t in graph.initializer}
    users = {}
    for node in graph.node:
        for name in node.input:
            users.setdefault(name, []).append(node)
    shapes0 = inferred_shapes(model)
    log = []

    def set_initializer(name, array):
        if len(users.get(name, [])) != 1:
            raise ValueError(f"initializer {name} is shared; cannot rewrite it for one node")
        init[name].CopyFrom(numpy_helper.from_array(array.astype(numpy_helper.to_array(init[name]).dtype), name))

    for node in graph.node:
        if node.op_type == "Reshape":
            shape_name = node.input[1]
            if shape_name not in init:
                raise ValueError(f"Reshape {node.name}: shape is not a constant")
            old = numpy_helper.to_array(init[shape_name]).astype(np.int64)
            if old.size != 4 or old[0] != 1:
                raise ValueError(f"Reshape {node.name}: unexpected shape {old.tolist()}")
            # Both GroupNorm reshapes keep the row axis (2, h or (C/8)*h) and the column axis
            # (3, w): they scale with the input height and width.
            new = old.copy()
            new[2] = scaled(old[2], height, h0, f"Reshape {node.name} rows")
            new[3] = scaled(old[3], width, w0, f"Reshape {node.name} columns")
            src = shapes0.get(node.input[0])
            if src is None or int(np.prod(src)) != int(np.prod(old)):
                raise ValueError(f"Reshape {node.name}: cannot confirm the shape {old.tolist()}")
            set_initializer(shape_name, new)
            log.append(f"{node.name}: {old.tolist()} -> {new.tolist()}")
        elif node.op_type == "Resize":
            if len(node.input) > 3 and node.input[3]:
                raise ValueError(f"Resize {node.name}: sizes input not handled")
            scales = numpy_helper.to_array(init[node.input[2]])
            src = shapes0[node.input[0]]
            dst = shapes0[node.output[0]]
            if src[2:] == [1, 1] and dst[2:] == [h0, w0]:
                # Broadcast of a [1,1,1,1] value to the output size: the scales are the size.
                new = np.array([1, 1, height, width], dtype=scales.dtype)
                set_initializer(node.input[2], new)
                log.append(f"{node.name}: scales {scales.tolist()} -> {new.tolist()}")
            elif not all(s * f == d for s, f, d in zip(src, scales.tolist(), dst)):
                raise ValueError(f"Resize {node.name}: scales {scales.tolist()} do not map {src} to {dst}")
    # Stale value_info would pin the old sizes.
    del graph.value_info[:]
    for o in graph.output:
        for axis, dim in ((2, height), (3, width)):
            if len(o.type.tensor_type.shape.dim) == 4:
                o.type.tensor_type.shape.dim[axis].dim_value = dim
    onnx.checker.check_model(out)
    shapes = inferred_shapes(out)
    for node in out.graph.node:
        if node.op_type == "Reshape":
            src, dst = shapes.get(node.input[0]), shapes.get(node.output[0])
            if src is None or dst is None or int(np.prod(src)) != int(np.prod(dst)):
                raise ValueError(f"Reshape {node.name}: {src} -> {dst} at {height}x{width}")
    return out, log


def run_dnn(model, blob):
    net = cv2.dnn.readNetFromONNX(write_temp(model))
    net.setInput(blob)
    return net.forward()


_temp_files = []


def write_temp(model):
    f = tempfile.NamedTemporaryFile(suffix=".onnx", delete=False)
    f.write(model.SerializeToString())
    f.close()
    _temp_files.append(f.name)
    return f.name


def check(original, height, width):
    """Raises when the rewrite is not the same network (a) or does not run at H x W (b)."""
    h0, w0 = input_hw(original)
    rng = np.random.default_rng(0)
    blob = rng.random((1, 3, h0, w0), dtype=np.float32)
    same, _ = resize_model(original, h0, w0)
    a = run_dnn(original, blob)
    b = run_dnn(same, blob)
    diff = float(np.max(np.abs(a - b)))
    print(f"check (a) at {w0}x{h0}: max |d| = {diff:.3g} against the original")
    if not diff < SAME_SIZE_TOLERANCE:
        raise ValueError(f"(a) failed: max |d| {diff} at the original size")
    resized, _ = resize_model(original, height, width)
    out = run_dnn(resized, rng.random((1, 3, height, width), dtype=np.float32))
    print(f"check (b) at {width}x{height}: output shape {list(out.shape)}")
    if list(out.shape) != [1, 1, height, width] or not np.all(np.isfinite(out)):
        raise ValueError(f"(b) failed: output {list(out.shape)} at {width}x{height}")
    return resized


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--onnx", required=True, help="the 480x640 attention-centre saliency ONNX")
    p.add_argument("--height", type=int, required=True)
    p.add_argument("--width", type=int, required=True)
    p.add_argument("--out", required=True, help="file to write")
    args = p.parse_args()
    if args.height <= 0 or args.width <= 0 or args.height % STRIDE or args.width % STRIDE:
        print(f"error: --height and --width must be positive multiples of {STRIDE}", file=sys.stderr)
        return 2
    try:
        original = onnx.load(args.onnx)
        resized = check(original, args.height, args.width)
        _, log = resize_model(original, args.height, args.width)
    except (ValueError, OSError, cv2.error, onnx.checker.ValidationError) as e:
        print(f"error: {args.onnx}: {e}", file=sys.stderr)
        return 2
    finally:
        for name in _temp_files:
            os.unlink(name)
    print(f"rewrote {len(log)} constants for {args.width}x{args.height}")
    onnx.save(resized, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""SuperPoint v1 as TorchScript for hgi-slam's libtorch backend: float and int8.

Rebuilds Magic Leap's SuperPoint network in PyTorch, loads the weights from the ONNX file's
initializers (the shared superpoint_v1.onnx), checks the float network against OpenCV dnn on
the same file, and writes two TorchScript files:

  superpoint_v1_float.pt   the float network
  superpoint_v1_int8.pt    statically quantised (torch.ao.quantization, oneDNN engine):
                           int8 weights per output channel, uint8 activations (8 bits, no
                           reduced range) whose ranges come from calibration images, then
                           quantisation-aware fine-tuning of the weights against the float
                           network on the same images (--finetune-steps 0: post-training only);
                           every layer int8 unless --float-layers says otherwise

plus superpoint_v1_torch.json describing how they were made. Both take gray/255 as float
[1,1,H,W] (H, W multiples of 8) and return (semi [1,65,H/8,W/8], desc [1,256,H/8,W/8]), the
contract of the ONNX file. Calibrate on the project's own training renders and on real frames
that are not used to measure accuracy, never on an evaluation sequence (see docs/FEATURES.md).

  /usr/bin/python3 tools/export_superpoint_torch.py --onnx ../shared/models/superpoint_v1.onnx \
      --out build/models --calibration /tmp/int8/calib/*.png

Needs python3-torch, python3-onnx and python3-opencv (Debian bookworm: torch 1.13).
"""

import argparse
import copy
import hashlib
import json
import os
import random
import sys

import cv2
import numpy as np
import onnx
import onnx.numpy_helper
import torch
from torch import nn
import torch.ao.quantization as tq

ENCODER = [("conv1a", 1, 64), ("conv1b", 64, 64), ("conv2a", 64, 64), ("conv2b", 64, 64),
           ("conv3a", 64, 128), ("conv3b", 128, 128), ("conv4a", 128, 128),
           ("conv4b", 128, 128)]
CELL = 8  # the encoder downsamples by 8 (three 2x2 max pools)
# The oneDNN quantised engine: VNNI int8 kernels on x86 (the C++ backend sets the same one).
ENGINE = "onednn"
# Measured (docs/BENCHMARKS.md): keeping conv1a or the heads float buys no accuracy here and
# costs 20-100 ms, because this libtorch's float path for them is slow; so all int8.
DEFAULT_FLOAT_LAYERS = []
EQUALISE_EVERY = 3  # every third calibration image gives the equalisation ranges
PERCENTILE_SAMPLES = 200_000  # values per tensor the percentile observer looks at
# Quantisation-aware fine-tuning (finetune): measured in docs/BENCHMARKS.md, "int8 accuracy".
FINETUNE = argparse.Namespace(steps=150, lr=1e-5, batch=4, crop=[96, 192], desc_weight=10.0,
                              seed=0)


class SuperPoint(nn.Module):
    """SuperPoint v1 (DeTone et al. 2018): VGG-style encoder, detector and descriptor heads."""

    def __init__(self):
        super().__init__()
        for name, cin, cout in ENCODER:
            setattr(self, name, nn.Conv2d(cin, cout, 3, padding=1))
        self.relu = nn.ReLU()
        self.pool = nn.MaxPool2d(2, 2)
        self.convPa = nn.Conv2d(128, 256, 3, padding=1)
        self.convPb = nn.Conv2d(256, 65, 1)
        self.convDa = nn.Conv2d(128, 256, 3, padding=1)
        self.convDb = nn.Conv2d(256, 256, 1)

    def forward(self, x):
        x = self.relu(self.conv1b(self.relu(self.conv1a(x))))
        x = self.pool(x)
        x = self.relu(self.conv2b(self.relu(self.conv2a(x))))
        x = self.pool(x)
        x = self.relu(self.conv3b(self.relu(self.conv3a(x))))
        x = self.pool(x)
        x = self.relu(self.conv4b(self.relu(self.conv4a(x))))
        semi = self.convPb(self.relu(self.convPa(x)))
        desc = self.convDb(self.relu(self.convDa(x)))
        return semi, desc


# Convolution pairs (producer, consumers) with only ReLU or 2x2 max pooling between them: both
# commute with a positive per-channel scale, so the producer's output channel i can be scaled
# by s_i and the consumers' input channel i by 1/s_i without changing the float network.
EQUALISED_PAIRS = [("conv1a", ["conv1b"]), ("conv1b", ["conv2a"]), ("conv2a", ["conv2b"]),
                   ("conv2b", ["conv3a"]), ("conv3a", ["conv3b"]), ("conv3b", ["conv4a"]),
                   ("conv4a", ["conv4b"]), ("conv4b", ["convPa", "convDa"]),
                   ("convPa", ["convPb"]), ("convDa", ["convDb"])]
EQUALISE_MAX_SCALE = 32.0  # bound on s_i, so that nearly dead channels are not blown up


def relu_outputs(model, x):
    """The output of each producer of EQUALISED_PAIRS after its ReLU."""
    m, out = model, {}
    for name, _, _ in ENCODER:
        if name in ("conv2a", "conv3a", "conv4a"):
            x = m.pool(x)
        x = m.relu(getattr(m, name)(x))
        out[name] = x
    out["convPa"] = m.relu(m.convPa(x))
    out["convDa"] = m.relu(m.convDa(x))
    return out


def equalise(model, images, alpha):
    """Cross-layer range equalisation (after Nagel et al., "Data-free quantization", 2019),
    with activation ranges from `images`: s_i = (max_j r_j / r_i)^alpha. Per-tensor uint8
    activations then spend their levels on every channel, not only the widest one."""
    ranges = {}
    with torch.no_grad():
        for x in images:
            for name, a in relu_outputs(model, x).items():
                r = a.amax(dim=(0, 2, 3))
                ranges[name] = torch.maximum(ranges[name], r) if name in ranges else r
        for producer, consumers in EQUALISED_PAIRS:
            r = ranges[producer]
            s = (r.max() / r.clamp(min=float(r.max()) / EQUALISE_MAX_SCALE)) ** alpha
            conv = getattr(model, producer)
            conv.weight.mul_(s[:, None, None, None])
            conv.bias.mul_(s)
            for c in consumers:
                getattr(model, c).weight.div_(s[None, :, None, None])


def load_onnx_weights(model, onnx_path):
    graph = onnx.load(onnx_path).graph
    weights = {t.name: torch.from_numpy(onnx.numpy_helper.to_array(t).copy())
               for t in graph.initializer}
    state = model.state_dict()
    missing = [k for k in state if k not in weights]
    if missing:
        sys.exit(f"{onnx_path}: not a SuperPoint v1 file (missing {', '.join(missing[:4])})")
    for k in state:
        if tuple(weights[k].shape) != tuple(state[k].shape):
            sys.exit(f"{onnx_path}: {k} has shape {tuple(weights[k].shape)}, "
                     f"expected {tuple(state[k].shape)}")
    model.load_state_dict({k: weights[k] for k in state})


def working_size(shape, width):
    """SuperPointWorkingSize of src/hgi/feature/superpoint.cc: width a multiple of 8, the
    height keeps the aspect ratio, rounded to a multiple of 8."""
    h, w = shape
    width = max(CELL, width // CELL * CELL)
    height = max(CELL, int(round(width * h / w / CELL)) * CELL)
    return width, height


def read_gray(path):
    gray = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if gray is None:
        sys.exit(f"{path}: not an image OpenCV can read")
    return gray


def to_input(gray, width):
    w, h = working_size(gray.shape, width)
    resized = cv2.resize(gray, (w, h), interpolation=cv2.INTER_AREA)
    return torch.from_numpy(resized.astype(np.float32) / 255.0)[None, None]


def check_against_dnn(model, onnx_path, gray, width):
    """Max |difference| of semi and desc between this network and OpenCV dnn on the ONNX."""
    x = to_input(gray, width)
    net = cv2.dnn.readNetFromONNX(onnx_path)
    net.setInput(x.numpy())
    semi_dnn, desc_dnn = net.forward(["semi", "desc"])
    with torch.no_grad():
        semi, desc = model(x)
    return (float(np.abs(semi.numpy() - semi_dnn).max()),
            float(np.abs(desc.numpy() - desc_dnn).max()), float(np.abs(desc_dnn).max()))


def percentile_observer(percentile):
    """An activation observer whose range is [0, the given percentile of the values seen]
    (per calibration batch, averaged): clips the rare large activations that a min/max range
    spends most of the 256 levels on."""

    class PercentileObserver(tq.MovingAverageMinMaxObserver):
        def forward(self, x_orig):
            if x_orig.numel() == 0:
                return x_orig
            x = x_orig.detach().float().flatten()
            if x.numel() > PERCENTILE_SAMPLES:  # a random subset estimates the percentile
                x = x[torch.randint(x.numel(), (PERCENTILE_SAMPLES,))]
            x, _ = torch.sort(x)
            k = int(round((x.numel() - 1) * percentile / 100.0))
            lo, hi = x[x.numel() - 1 - k], x[k]
            super().forward(torch.stack([lo, hi]))  # updates the moving min/max
            return x_orig

    return PercentileObserver.with_args(averaging_constant=0.1, reduce_range=False)


def qconfig_for(observer, percentile):
    weights = tq.PerChannelMinMaxObserver.with_args(dtype=torch.qint8,
                                                    qscheme=torch.per_channel_symmetric)
    if observer == "histogram":
        act = tq.HistogramObserver.with_args(reduce_range=False)
    elif observer == "minmax":
        act = tq.MinMaxObserver.with_args(reduce_range=False)
    elif observer == "percentile":
        act = percentile_observer(percentile)
    else:
        sys.exit(f"unknown observer {observer}")
    return tq.QConfig(activation=act, weight=weights)


class CalibratingFakeQuantize(tq.FakeQuantize):
    """FakeQuantize that, while fake quantisation is off, only feeds its observer: the
    histogram observer's range search then runs once after calibration (settle), not at every
    calibration image."""

    def forward(self, X):
        if self.fake_quant_enabled[0] == 0:
            if self.observer_enabled[0] == 1:
                self.activation_post_process(X.detach())
            return X
        return super().forward(X)

    def settle(self):
        scale, zero_point = self.calculate_qparams()
        self.scale.resize_(scale.shape).copy_(scale)
        self.zero_point.resize_(zero_point.shape).copy_(zero_point)


def fake_quant_qconfig(observer, percentile):
    """qconfig_for as fake quantisation: the same activation observer and weight scheme, the
    weight range following the weights as they are fine-tuned."""
    act = qconfig_for(observer, percentile).activation
    weights = tq.FakeQuantize.with_args(
        observer=tq.MovingAveragePerChannelMinMaxObserver, averaging_constant=1.0,
        quant_min=-128, quant_max=127, dtype=torch.qint8, qscheme=torch.per_channel_symmetric,
        ch_axis=0)
    return tq.QConfig(activation=CalibratingFakeQuantize.with_args(
        observer=act, quant_min=0, quant_max=255, dtype=torch.quint8), weight=weights)


def random_crop(x, height, width, rng):
    """A crop of at most height x width at a cell-aligned position."""
    h, w = x.shape[2:]
    ch, cw = min(height, h) // CELL * CELL, min(width, w) // CELL * CELL
    y0 = rng.randrange((h - ch) // CELL + 1) * CELL
    x0 = rng.randrange((w - cw) // CELL + 1) * CELL
    return x[:, :, y0:y0 + ch, x0:x0 + cw]


def finetune(model, teacher, images, widths, ft):
    """Quantisation-aware fine-tuning by distillation: the fake-quantised network's weights
    and biases follow the float network's outputs on random crops of the calibration images
    (logit MSE of semi plus ft.desc_weight x (1 - cosine) of desc), so that they absorb the
    rounding of the activations, which no range choice removes (docs/BENCHMARKS.md)."""
    rng = random.Random(ft.seed)
    torch.manual_seed(ft.seed)
    grays = [read_gray(p) for p in images]
    opt = torch.optim.Adam(model.parameters(), lr=ft.lr)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(opt, ft.steps)
    for step in range(ft.steps):
        loss_sum = 0.0
        opt.zero_grad()
        for _ in range(ft.batch):
            x = random_crop(to_input(rng.choice(grays), rng.choice(widths)), ft.crop[0],
                            ft.crop[1], rng)
            with torch.no_grad():
                semi_f, desc_f = teacher(x)
            semi_q, desc_q = model(x)
            loss = (torch.mean((semi_q - semi_f) ** 2) + ft.desc_weight *
                    (1 - torch.nn.functional.cosine_similarity(desc_q, desc_f, dim=1).mean()))
            (loss / ft.batch).backward()
            loss_sum += float(loss)
        opt.step()
        schedule.step()
        if step % 25 == 0 or step == ft.steps - 1:
            print(f"fine-tuning step {step + 1}/{ft.steps}: loss {loss_sum / ft.batch:.4f}",
                  flush=True)


def quantise(float_model, calibration, widths, float_layers, observer, percentile, alpha, ft):
    """FX graph mode static quantisation (conv+relu fused, quantise/dequantise nodes inserted
    around the layers kept float), after range equalisation: post-training when ft.steps is 0,
    else calibrated the same way and then fine-tuned (finetune)."""
    from torch.ao.quantization.quantize_fx import convert_fx, prepare_fx, prepare_qat_fx

    torch.backends.quantized.engine = ENGINE
    model = copy.deepcopy(float_model).eval()
    if alpha > 0:
        equalise(model, [to_input(read_gray(p), widths[i % len(widths)])
                         for i, p in enumerate(calibration[::EQUALISE_EVERY])], alpha)
    qconfig = fake_quant_qconfig(observer, percentile) if ft.steps else \
        qconfig_for(observer, percentile)
    mapping = tq.QConfigMapping().set_global(qconfig)
    for name in float_layers:
        mapping.set_module_name(name, None)
    example = (to_input(read_gray(calibration[0]), widths[0]),)
    if ft.steps:
        model = prepare_qat_fx(model.train(), mapping, example)
        fake_quants = [m for m in model.modules() if isinstance(m, tq.FakeQuantize)]
        for m in fake_quants:
            m.disable_fake_quant()  # calibration sees float activations, as post-training
    else:
        model = prepare_fx(model, mapping, example)
    with torch.no_grad():
        for i, path in enumerate(calibration):
            model(to_input(read_gray(path), widths[i % len(widths)]))
    if ft.steps:
        for m in fake_quants:
            if isinstance(m, CalibratingFakeQuantize):
                m.settle()
                m.disable_observer()  # activation ranges stay the calibrated ones
            m.enable_fake_quant()
        input_fq = model.activation_post_process_0  # the network input: gray/255 exactly
        input_fq.scale.fill_(1.0 / 255.0)
        input_fq.zero_point.fill_(0)
        finetune(model, float_model, calibration + ft.images, widths, ft)
        model.eval()
    quantised = convert_fx(model)
    # gray/255 is exactly representable with scale 1/255: no calibration error at the input.
    if hasattr(quantised, "conv1a_input_scale_0"):
        quantised.conv1a_input_scale_0 = torch.tensor(1.0 / 255.0)
        quantised.conv1a_input_zero_point_0 = torch.tensor(0)
    return quantised


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--onnx", required=True, help="SuperPoint v1 ONNX (the shared file)")
    ap.add_argument("--out", required=True, help="folder for the .pt files (not the repo)")
    ap.add_argument("--calibration", nargs="+", required=True,
                    help="gray or colour images for the int8 calibration")
    ap.add_argument("--widths", type=int, nargs="+", default=[320, 416, 512, 616],
                    help="working widths the calibration images are run at, in turn")
    ap.add_argument("--observer", default="histogram", choices=["histogram", "minmax",
                                                                 "percentile"],
                    help="activation range estimate (histogram: L2-optimal, PyTorch's default)")
    ap.add_argument("--percentile", type=float, default=99.99,
                    help="with --observer percentile: the clipping percentile")
    ap.add_argument("--float-layers", nargs="*", default=DEFAULT_FLOAT_LAYERS,
                    help="layers kept float (default: %(default)s; the first convolution has "
                    "one input channel and the heads' last 1x1 convolutions give the outputs)")
    ap.add_argument("--equalise", type=float, default=0.5, metavar="ALPHA",
                    help="cross-layer range equalisation strength, 0 = off (default 0.5: "
                    "1.0 measured worse)")
    ap.add_argument("--finetune-steps", type=int, default=FINETUNE.steps,
                    help="quantisation-aware fine-tuning steps against the float network on "
                    "the calibration images, 0 = post-training quantisation only "
                    "(default %(default)s)")
    ap.add_argument("--finetune-lr", type=float, default=FINETUNE.lr,
                    help="Adam learning rate, cosine decay (default %(default)s)")
    ap.add_argument("--finetune-batch", type=int, default=FINETUNE.batch,
                    help="crops per step (default %(default)s)")
    ap.add_argument("--finetune-crop", type=int, nargs=2, default=FINETUNE.crop,
                    metavar=("H", "W"), help="crop size, working pixels (default %(default)s)")
    ap.add_argument("--finetune-images", nargs="*", default=[],
                    help="more images for the fine-tuning only (it always uses the "
                    "calibration images)")
    ap.add_argument("--finetune-seed", type=int, default=FINETUNE.seed,
                    help="seed of the crops and their order (default %(default)s)")
    ap.add_argument("--finetune-desc-weight", type=float, default=FINETUNE.desc_weight,
                    help="weight of the descriptor term (default %(default)s)")
    ap.add_argument("--check-image", help="image for the float check against OpenCV dnn "
                    "(default: the first calibration image)")
    args = ap.parse_args()

    os.makedirs(args.out, exist_ok=True)
    model = SuperPoint()
    load_onnx_weights(model, args.onnx)
    model.eval()

    check = read_gray(args.check_image or args.calibration[0])
    d_semi, d_desc, desc_max = check_against_dnn(model, args.onnx, check, 512)
    print(f"float vs OpenCV dnn at width 512: max |semi diff| {d_semi:.2e}, "
          f"max |desc diff| {d_desc:.2e} (|desc| up to {desc_max:.0f})")
    if d_semi > 1e-2 or d_desc > 1e-2 * desc_max:
        sys.exit("the PyTorch network does not reproduce the ONNX file; not writing")

    float_path = os.path.join(args.out, "superpoint_v1_float.pt")
    torch.jit.script(model).save(float_path)

    ft = argparse.Namespace(steps=args.finetune_steps, lr=args.finetune_lr,
                            batch=args.finetune_batch, crop=args.finetune_crop,
                            desc_weight=args.finetune_desc_weight, seed=args.finetune_seed,
                            images=[os.path.abspath(p) for p in args.finetune_images])
    qmodel = quantise(model, args.calibration, args.widths, args.float_layers, args.observer,
                      args.percentile, args.equalise, ft)
    int8_path = os.path.join(args.out, "superpoint_v1_int8.pt")
    scripted = torch.jit.script(qmodel)
    with torch.no_grad():
        scripted(to_input(check, 512))  # fails here, not in C++, if a layer cannot run
    scripted.save(int8_path)

    info = {
        "onnx": os.path.abspath(args.onnx), "onnx_sha256": sha256(args.onnx),
        "torch": torch.__version__, "engine": ENGINE,
        "observer": args.observer,
        "percentile": args.percentile if args.observer == "percentile" else None,
        "float_layers": args.float_layers,
        "equalise_alpha": args.equalise,
        "finetune": vars(ft),
        "weights": "int8 per output channel, symmetric",
        "calibration_images": [os.path.abspath(p) for p in args.calibration],
        "calibration_widths": args.widths,
        "float_check_vs_dnn": {"semi_max_abs": d_semi, "desc_max_abs": d_desc},
    }
    with open(os.path.join(args.out, "superpoint_v1_torch.json"), "w") as f:
        json.dump(info, f, indent=1)
    print(f"wrote {float_path} and {int8_path} ({len(args.calibration)} calibration images, "
          f"{args.observer} observer, float layers: {', '.join(info['float_layers']) or 'none'})")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Export a SALGAN generator from a PyTorch port to the saliency ONNX contract of hgi-slam.

SALGAN (Pan et al., "SalGAN: Visual Saliency Prediction with Generative Adversarial Networks",
2017) was published for Lasagne; PyTorch ports differ in module layout, channel order and mean.
This script therefore takes the generator either as a TorchScript file or as a Python class
plus a state dict, and bakes the port's own preprocessing into the exported graph, so that the
file meets the contract hgi-slam reads for every saliency model:

  input  "image":    float32 [1, 3, H, W], RGB in [0, 1], no mean or std
  output "saliency": float32 [1, 1, h, w], higher = more salient (any range; min-max scaled)

SALGAN was trained on 256x192 (W x H) images resized without keeping the aspect ratio, so run
it with these settings (the script prints them):

  HGI.Saliency.model: salgan.onnx
  HGI.Saliency.inputWidth: 256
  HGI.Saliency.inputHeight: 192
  HGI.Saliency.resize: stretch

Usage (a TorchScript generator, BGR input with the VGG means in 0..255, as the original):
  python3 tools/export_salgan_onnx.py --torchscript gen.pt --channels bgr --scale 255 \
      --mean 103.939 116.779 123.68 salgan.onnx
Usage (a class and its weights):
  python3 tools/export_salgan_onnx.py --module my_port.model:Generator --weights gen.pth salgan.onnx
Add --sigmoid when the port's generator returns logits. Needs: torch.
"""
import argparse
import importlib

import torch


class Contract(torch.nn.Module):
    """RGB [0,1] in, one-channel map out, with the port's preprocessing inside."""

    def __init__(self, generator, channels, scale, mean, std, sigmoid):
        super().__init__()
        self.generator = generator
        self.bgr = channels == "bgr"
        self.scale = scale
        self.register_buffer("mean", torch.tensor(mean, dtype=torch.float32).view(1, 3, 1, 1))
        self.register_buffer("std", torch.tensor(std, dtype=torch.float32).view(1, 3, 1, 1))
        self.sigmoid = sigmoid

    def forward(self, image):
        x = image[:, [2, 1, 0]] if self.bgr else image
        x = (x * self.scale - self.mean) / self.std
        out = self.generator(x)
        if isinstance(out, (tuple, list)):
            out = out[0]
        if out.dim() == 3:
            out = out.unsqueeze(1)
        if self.sigmoid:
            out = torch.sigmoid(out)
        return out[:, :1]


def load_generator(args):
    if args.torchscript:
        return torch.jit.load(args.torchscript, map_location="cpu")
    module_name, class_name = args.module.split(":")
    generator = getattr(importlib.import_module(module_name), class_name)()
    state = torch.load(args.weights, map_location="cpu")
    if isinstance(state, dict) and "state_dict" in state:
        state = state["state_dict"]
    generator.load_state_dict(state)
    return generator


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--torchscript", help="generator saved with torch.jit.save")
    source.add_argument("--module", help="module.path:ClassName of the port's generator (needs --weights)")
    parser.add_argument("--weights", help="state dict for --module")
    parser.add_argument("--channels", choices=["rgb", "bgr"], default="bgr", help="channel order the port expects")
    parser.add_argument("--scale", type=float, default=255.0, help="multiplies the [0,1] input first")
    parser.add_argument("--mean", type=float, nargs=3, default=[103.939, 116.779, 123.68],
                        help="subtracted per channel after scaling, in the port's channel order")
    parser.add_argument("--std", type=float, nargs=3, default=[1.0, 1.0, 1.0], help="divides after the mean")
    parser.add_argument("--sigmoid", action="store_true", help="apply a sigmoid to the generator output")
    parser.add_argument("--width", type=int, default=256, help="input width (SALGAN: 256)")
    parser.add_argument("--height", type=int, default=192, help="input height (SALGAN: 192)")
    parser.add_argument("--opset", type=int, default=11, help="ONNX opset (OpenCV 4.6 reads 11)")
    parser.add_argument("output", help="ONNX file to write")
    args = parser.parse_args()
    if args.module and not args.weights:
        parser.error("--module needs --weights")

    model = Contract(load_generator(args), args.channels, args.scale, args.mean, args.std, args.sigmoid).eval()
    dummy = torch.rand(1, 3, args.height, args.width)
    with torch.no_grad():
        out = model(dummy)
    if out.dim() != 4 or out.shape[1] != 1:
        raise SystemExit(f"the generator returns {tuple(out.shape)}, not a one-channel map")
    torch.onnx.export(model, dummy, args.output, opset_version=args.opset, input_names=["image"],
                      output_names=["saliency"])
    print(f"wrote {args.output}: input (1, 3, {args.height}, {args.width}) RGB [0,1], output {tuple(out.shape)}")
    print("settings for hgi-slam:")
    print(f"  HGI.Saliency.model: {args.output}")
    print(f"  HGI.Saliency.inputWidth: {args.width}")
    print(f"  HGI.Saliency.inputHeight: {args.height}")
    print("  HGI.Saliency.resize: stretch")


if __name__ == "__main__":
    main()

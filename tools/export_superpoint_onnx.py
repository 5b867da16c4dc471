#!/usr/bin/env python3
"""Export Magic Leap's SuperPoint v1 weights (superpoint_v1.pth) to the ONNX file hgi-slam reads.

The weights come from https://github.com/magicleap/SuperPointPretrainedNetwork and are licensed
for non-commercial research only: keep the .pth and the exported .onnx out of this repository.

Output contract (the same as the shared superpoint_v1.onnx, see docs/FEATURES.md):
  input  "input": float32 [1, 1, H, W], gray / 255, H and W dynamic multiples of 8
  output "semi":  float32 [1, 65, H/8, W/8], logits (channel 64 is the dustbin)
  output "desc":  float32 [1, 256, H/8, W/8], raw (hgi-slam normalises them itself)

Usage:
  python3 tools/export_superpoint_onnx.py superpoint_v1.pth superpoint_v1.onnx
  hgi_slam features IMAGE --out /tmp/f --superpoint superpoint_v1.onnx
Needs: torch (and onnx for the check at the end, optional).
"""
import argparse

import torch


class SuperPointNet(torch.nn.Module):
    """SuperPoint v1 as in demo_superpoint.py, without the descriptor normalisation."""

    def __init__(self):
        super().__init__()
        self.relu = torch.nn.ReLU(inplace=True)
        self.pool = torch.nn.MaxPool2d(kernel_size=2, stride=2)
        c1, c2, c3, c4, c5, d1 = 64, 64, 128, 128, 256, 256

        def conv3(cin, cout):
            return torch.nn.Conv2d(cin, cout, kernel_size=3, stride=1, padding=1)

        self.conv1a, self.conv1b = conv3(1, c1), conv3(c1, c1)
        self.conv2a, self.conv2b = conv3(c1, c2), conv3(c2, c2)
        self.conv3a, self.conv3b = conv3(c2, c3), conv3(c3, c3)
        self.conv4a, self.conv4b = conv3(c3, c4), conv3(c4, c4)
        self.convPa = conv3(c4, c5)
        self.convPb = torch.nn.Conv2d(c5, 65, kernel_size=1, stride=1, padding=0)
        self.convDa = conv3(c4, c5)
        self.convDb = torch.nn.Conv2d(c5, d1, kernel_size=1, stride=1, padding=0)

    def forward(self, x):
        for a, b in ((self.conv1a, self.conv1b), (self.conv2a, self.conv2b), (self.conv3a, self.conv3b)):
            x = self.pool(self.relu(b(self.relu(a(x)))))
        x = self.relu(self.conv4b(self.relu(self.conv4a(x))))
        semi = self.convPb(self.relu(self.convPa(x)))
        desc = self.convDb(self.relu(self.convDa(x)))
        return semi, desc


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("weights", help="superpoint_v1.pth (Magic Leap state dict)")
    parser.add_argument("output", help="ONNX file to write")
    parser.add_argument("--opset", type=int, default=11, help="ONNX opset (OpenCV 4.6 reads 11)")
    args = parser.parse_args()

    net = SuperPointNet()
    net.load_state_dict(torch.load(args.weights, map_location="cpu"))
    net.eval()
    dummy = torch.zeros(1, 1, 480, 640)
    torch.onnx.export(net, dummy, args.output, opset_version=args.opset, input_names=["input"],
                      output_names=["semi", "desc"],
                      dynamic_axes={"input": {2: "H", 3: "W"}, "semi": {2: "Hc", 3: "Wc"}, "desc": {2: "Hc", 3: "Wc"}})
    try:
        import onnx
        onnx.checker.check_model(onnx.load(args.output))
    except ImportError:
        pass
    with torch.no_grad():
        semi, desc = net(dummy)
    print(f"wrote {args.output}: semi {tuple(semi.shape)}, desc {tuple(desc.shape)} for a 480x640 input")


if __name__ == "__main__":
    main()

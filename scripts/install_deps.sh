#!/usr/bin/env bash
# Installs the Debian bookworm packages hgi-slam builds with. Idempotent: quiet and fast when
# everything is already there.
set -euo pipefail
packages=(cmake ninja-build ccache g++ pkg-config libopencv-dev libopencv-contrib-dev libeigen3-dev
          libceres-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libspdlog-dev
          libfmt-dev nlohmann-json3-dev)
# libtorch for the int8 SuperPoint backend (optional in the build; measured: 51 MB download,
# 376 MB installed, under a minute). HGI_TORCH=0 skips it; HGI_TORCH_TOOLS=1 adds what
# tools/export_superpoint_torch.py needs to write the TorchScript files.
if [ "${HGI_TORCH:-1}" != "0" ]; then packages+=(libtorch-dev); fi
# python3-onnx and python3-opencv write the resized saliency copies (tools/make_saliency_models.sh).
packages+=(python3-onnx python3-opencv)
if [ "${HGI_TORCH_TOOLS:-0}" = "1" ]; then packages+=(python3-torch); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Installs the Debian bookworm packages hgi-slam builds with. Idempotent: quiet and fast when
# everything is already there.
set -euo pipefail
packages=(cmake ninja-build ccache g++ pkg-config libopencv-dev libopencv-contrib-dev libeigen3-dev
          libceres-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libspdlog-dev
          libfmt-dev nlohmann-json3-dev)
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

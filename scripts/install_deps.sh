#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds and runs with. Idempotent: packages that are
# already installed are skipped, so the README's commands can call it every time.
set -euo pipefail
packages=(
  build-essential cmake
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  libhdf5-dev libopenblas-dev libopenblas0-pthread libtorch-dev libhypre-dev
  python3 python3-numpy python3-matplotlib python3-h5py python3-torch
)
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
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

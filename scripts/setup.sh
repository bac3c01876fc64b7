#!/usr/bin/env bash
# Installs the Debian packages the testbed builds against. A quick no-op when they are present.
# Usage: scripts/setup.sh [EXTRA_PACKAGE ...]   (as root, or with sudo available)
#   EXTRA_PACKAGE: more packages to ensure in the same way (scripts/fuzz.sh passes clang-14 and its runtime).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev libboost-dev
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev
  libsuitesparse-dev libopenblas0-pthread
  libosmesa6-dev libegl-dev libgl-dev
  libcli11-dev nlohmann-json3-dev libhwy-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpng-dev
  libcgal-demo
  python3-matplotlib python3-numpy python3-scipy
  pybind11-dev python3-pybind11 python3-dev python3-pytest
  slurm-wlm munge
)
PACKAGES+=("$@")

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"

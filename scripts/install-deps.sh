#!/usr/bin/env bash
# Installs every Debian 12 package Pyrograph needs to build, test, fuzz, profile and run.
# Does nothing (and needs no network) when they are all installed already.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev
  libtbb-dev nlohmann-json3-dev
  libopenvdb-dev libopenvdb-tools libboost-iostreams-dev zlib1g-dev
  libgl-dev libegl-dev libglx-dev libgl1-mesa-dri
  xvfb xauth
  clang-14 libclang-rt-14-dev llvm-14 ccache jq valgrind linux-perf python3
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

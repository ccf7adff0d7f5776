#!/usr/bin/env bash
# Installs every Debian 12 package mock3d needs to build, test and run headless.
# Idempotent: packages already present are skipped; apt is only touched when something is missing.
# `--fuzz` adds clang and its libFuzzer runtime for `make fuzz` (docs/reliability.md).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git
  # the six packages of the design card
  libeigen3-dev libopencv-dev libopenimageio-dev openimageio-tools libglfw3-dev libimgui-dev libceres-dev
  # OpenGL / EGL (Mesa's llvmpipe stands in for a GPU) and a virtual display for window tests
  libglm-dev glslang-tools libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri mesa-utils xvfb xauth x11-utils
  # the studio's window tests: real X input and reading the window back
  xdotool x11-apps
  # the studio's interface font (DejaVu Sans; Dear ImGui's built-in bitmap font without it)
  fonts-dejavu-core
  # support libraries
  nlohmann-json3-dev libcli11-dev libassimp-dev libfftw3-dev libzip-dev libpugixml-dev zlib1g-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
)
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES+=(clang libclang-rt-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "mock3d: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "mock3d: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "mock3d: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

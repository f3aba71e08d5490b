#!/usr/bin/env bash
# Installs the Debian 12 packages handseg needs to build, test and benchmark. Run as root.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  ca-certificates cmake ninja-build g++ clang libclang-rt-14-dev make pkg-config \
  libopencv-dev libeigen3-dev libfftw3-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libopenni2-dev libfreenect-dev libfreenect-bin \
  pybind11-dev python3-dev python3-numpy python3-opencv python3-pytest python3-sklearn python3-pandas \
  ros-core-dev libroscpp-dev libsensor-msgs-dev libmessage-filters-dev libnodeletlib-dev libnodeletlib-tools >/dev/null
echo "dependencies installed"

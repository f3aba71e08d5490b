#!/usr/bin/env bash
# Installs the Debian 12 packages handseg needs. Run as root (or it uses sudo).
#   bash scripts/install-dependencies.sh          everything the tests build and run: the library,
#                                                 tool, tests, benchmarks, fuzzing, the camera
#                                                 components, the Python module and the ROS node
#   bash scripts/install-dependencies.sh --core   the library and the tool only (the main job)
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
core=(ca-certificates cmake ninja-build g++ make pkg-config libopencv-dev libeigen3-dev
      libfftw3-dev)
all=(clang clang-format libclang-rt-14-dev libgtest-dev libgmock-dev libbenchmark-dev
     libopenni2-dev libfreenect-dev libfreenect-bin
     pybind11-dev python3-dev python3-numpy python3-opencv python3-pytest python3-sklearn
     python3-pandas
     ros-core-dev libroscpp-dev libsensor-msgs-dev libmessage-filters-dev libnodeletlib-dev
     libnodeletlib-tools)
packages=("${core[@]}")
[ "${1:-}" = "--core" ] || packages+=("${all[@]}")
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
echo "dependencies installed"

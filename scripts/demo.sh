#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, and write images a person can
# look at under handseg-demo/. Usage: bash scripts/demo.sh [OUT_FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-handseg-demo}
bash scripts/install-dependencies.sh --core
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)" --target handseg_cli   # the tool (and handseg-images)
# The default model on real Kinect frames too, where the project's shared recordings are.
real=()
if [ -d ../shared/data/ntu ]; then
  bash scripts/ntu-dataset.sh ../shared/data/ntu "$out/real-data" >/dev/null
  real=(--real "$out/real-data")
fi
./build/release/tools/handseg/handseg demo --out "$out" "${real[@]}"

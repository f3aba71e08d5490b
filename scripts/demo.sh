#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, and write images a person can
# look at under handseg-demo/. Usage: bash scripts/demo.sh [OUT_FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-handseg-demo}
bash scripts/install-dependencies.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "$(nproc)"
./build/release/tools/handseg/handseg demo --out "$out"

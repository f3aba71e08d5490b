#!/usr/bin/env bash
# The future-work features (§6.1, examples/custom_features.cpp) on real frames: models of the
# 229 features with and without them, trained alike on the NTU frames of every person but the
# held-out ones plus generated scenes (scripts/held-out-split.sh), scored on the held-out people
# at each model's chosen threshold; also the new features' importance ranks.
# docs/custom-features.md.
# Usage: bash scripts/custom-features-real.sh [NTU_FOLDER] [WORK] [HELD_OUT...]
#   (defaults ../shared/data/ntu, /tmp/handseg-custom-features, P06 P07).
# About 4 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/held-out-arguments.sh /tmp/handseg-custom-features "$@"
example=build/release/examples/custom_features
[ -x "$example" ] || { echo "$example: build the project first (scripts/test.sh)" >&2; exit 1; }
rm -rf "$work"
bash scripts/held-out-split.sh "$ntu" "$work" "${held[@]}"
"$example" "$work/out" "$work/train" "$work/test"

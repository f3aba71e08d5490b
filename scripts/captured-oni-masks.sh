#!/usr/bin/env bash
# The three typing frames of Captured.oni after its reference as a data set with hand masks, for
# `handseg evaluate MODEL OUT` (docs/default-model.md, "Hands at a keyboard"): the recording's
# frames through `handseg capture`, then scripts/captured-oni-masks.py's masks in place of the
# labels made from the reference. Needs python3 with OpenCV (python3-opencv).
# Usage: bash scripts/captured-oni-masks.sh [ONI] [OUT]
#   (defaults ../shared/data/oni/Captured.oni and /tmp/handseg-captured; OUT is replaced)
set -euo pipefail
cd "$(dirname "$0")/.."
oni=${1:-../shared/data/oni/Captured.oni}
out=${2:-/tmp/handseg-captured}
handseg=build/release/tools/handseg/handseg
[ -f "$oni" ] || { echo "$oni: no such recording" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
"$handseg" capture --oni "$oni" --out "$out/captured" --quiet
/usr/bin/env python3 scripts/captured-oni-masks.py "$out/captured"

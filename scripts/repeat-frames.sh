#!/usr/bin/env bash
# A session whose every frame comes N times in a row (links, nothing copied): what a camera at
# 30 fps shows of a hand that moves little, for `handseg live --folder` on frames that are one
# per gesture (docs/performance.md, "Early exit at a risk").
# Usage: bash scripts/repeat-frames.sh SESSION OUT [N]   (N default 10; OUT is replaced)
set -euo pipefail
session=${1:?usage: repeat-frames.sh SESSION OUT [N]}
out=${2:?usage: repeat-frames.sh SESSION OUT [N]}
times=${3:-10}
[ -d "$session/frames" ] || { echo "$session: no frames/ folder (docs/dataset.md)" >&2; exit 1; }
[ "$times" -ge 1 ] 2>/dev/null || { echo "N must be 1 or more, not '$times'" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out/frames"
[ -f "$session/camera.yml" ] && cp "$session/camera.yml" "$out/"
frames=$(cd "$session/frames" && pwd -P)
for file in "$frames"/*; do
  name=$(basename "$file")
  id=${name%_*}     # 000012 or G01_03
  kind=${name##*_}  # color.png, depth.png, mask.png
  for ((k = 0; k < times; ++k)); do
    ln -s "$file" "$out/frames/${id}_r$(printf %03d "$k")_$kind"
  done
done
echo "$out: $(find "$out/frames" -name '*_depth.png' | wc -l) frames"

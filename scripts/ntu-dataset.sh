#!/usr/bin/env bash
# Makes a handseg data set of the NTU Kinect hand gesture frames (640x480 color JPEG, depth PNG
# in mm registered to it): one session per person, the frames linked, camera.yml with the
# generic Kinect v1 focal length the frames were registered with, no reference frame.
# Usage: bash scripts/ntu-dataset.sh NTU_FOLDER OUT   (e.g. ../shared/data/ntu data/ntu)
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 NTU_FOLDER OUT" >&2; exit 2; }
src=$(cd "$1" && pwd)
out=$2
shopt -s nullglob
colors=("$src"/P??_G??_??_color.jpg)
[ ${#colors[@]} -gt 0 ] || { echo "$src: no P??_G??_??_color.jpg frames" >&2; exit 1; }
for color in "${colors[@]}"; do
  name=$(basename "$color" _color.jpg)   # P01_G01_01
  person=${name%%_*}
  id=${name#*_}                          # G01_01: gesture and variation
  depth="$src/${name}_depth.png"
  [ -f "$depth" ] || { echo "$depth: missing (the frame has a color image)" >&2; exit 1; }
  session="$out/$person"
  mkdir -p "$session/frames"
  if [ ! -f "$session/camera.yml" ]; then
    printf '%%YAML:1.0\n---\nfx: 529.\nfy: 526.\ncx: -1.\ncy: -1.\ndepth_unit_mm: 1.\n' \
      >"$session/camera.yml"
  fi
  ln -sf "$color" "$session/frames/${id}_color.jpg"
  ln -sf "$depth" "$session/frames/${id}_depth.png"
done
echo "wrote $(ls -d "$out"/P?? | wc -l) sessions of ${#colors[@]} frames to $out"

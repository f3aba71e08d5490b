#!/usr/bin/env bash
# The real-frame comparison's data: the NTU Kinect frames of every person (labelled with
# `handseg label --nearest`), each person a session; WORK/train links every person but the
# held-out ones plus 15 generated person, 15 generated mixed and 8 generated desk sessions (the
# default model's recipe, docs/default-model.md), WORK/test the held-out people.
# Usage: bash scripts/held-out-split.sh NTU_FOLDER WORK HELD_OUT...
set -euo pipefail
cd "$(dirname "$0")/.."
ntu=$1 work=$2
shift 2
held=("$@")
handseg=build/release/tools/handseg/handseg
[ -x "$handseg" ] || { echo "$handseg: build the project first (scripts/test.sh)" >&2; exit 1; }
mkdir -p "$work/train" "$work/test"
bash scripts/ntu-dataset.sh "$ntu" "$work/ntu" >/dev/null
"$handseg" label "$work/ntu" --nearest --write-masks --quiet >/dev/null
"$handseg" generate "$work/people" --family person --sessions 15 --frames 4 --seed 11 --quiet
"$handseg" generate "$work/desks" --family mixed --sessions 15 --frames 4 --seed 21 --quiet
"$handseg" generate "$work/typists" --family desk --sessions 8 --frames 4 --seed 31 --quiet
for s in "$work"/ntu/*/; do
  name=$(basename "$s") target=train
  for h in "${held[@]}"; do [ "$name" = "$h" ] && target=test; done
  ln -s "$(cd "$s" && pwd)" "$work/$target/$name"
done
for s in "$work"/people/*/ "$work"/desks/*/ "$work"/typists/*/; do
  ln -s "$(cd "$s" && pwd)" "$work/train/$(basename "$(dirname "$s")")_$(basename "$s")"
done

#!/usr/bin/env bash
# Rebuilds models/default.model (docs/default-model.md) from the real NTU Kinect frames: one
# session per person, labelled with `handseg label --nearest`, plus generated scenes of people,
# of ego-centric desks and of people typing at a desk, plus the sessions of MASKED, a data set of
# other real recordings with hand masks (default ../shared/data/cerd, skipped when absent);
# the threshold is the one with the best mean F1 over two kinds of real scene: the NTU people,
# held out one at a time (leave-one-person-out; the generated and MASKED sessions join every
# fold's training), and MASKED's scenes, held out together (a model of the NTU and generated
# sessions scores them; scripts/threshold-over-scene-types.sh); the final forest is trained on
# all of it.
# Usage: bash scripts/train-default-model.sh [NTU_FOLDER] [WORK]
# (defaults ../shared/data/ntu and /tmp/handseg-default-model). About an hour on 2 cores: nine
# cross-validation trainings and the final one, 4-6 minutes each with the no-depth forest and
# the copies.
# OPTIONS (default "--features both --missing-depth 8000 --no-depth-forest --color-constancy
# shades-of-gray --smooth-colors 3 --augment 1 --augment-changes
# geometric,misregistration,depth-noise,edge-holes,min-range") and MODEL (default
# models/default.model) make another model the same way: OPTIONS="--features subset:150
# --no-depth-subset 60 --trees 30 --missing-depth 8000 --no-depth-forest --color-constancy
# shades-of-gray --smooth-colors 3 --augment 1 --augment-changes
# geometric,misregistration,depth-noise,edge-holes,min-range" MODEL=models/realtime.model (with
# THRESHOLD=21: docs/default-model.md), or with other copies (docs/augmentation.md).
# THRESHOLD=T skips the cross-validation and trains the final model at T votes.
set -euo pipefail
cd "$(dirname "$0")/.."
ntu=${1:-../shared/data/ntu}
work=${2:-/tmp/handseg-default-model}
masked=${MASKED:-../shared/data/cerd}
handseg=build/release/tools/handseg/handseg
default_options="--features both --missing-depth 8000 --no-depth-forest"
default_options+=" --color-constancy shades-of-gray --smooth-colors 3"
default_options+=" --augment 1 --augment-changes"
default_options+=" geometric,misregistration,depth-noise,edge-holes,min-range"
read -r -a options <<<"${OPTIONS:-$default_options}"
model=${MODEL:-models/default.model}
if [ ! -x "$handseg" ]; then
  echo "$handseg: build the project first (cmake --preset release, or scripts/test.sh)" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
bash scripts/ntu-dataset.sh "$ntu" "$work/ntu"
"$handseg" label "$work/ntu" --nearest --write-masks --quiet
"$handseg" generate "$work/people" --family person --sessions 30 --frames 4 --seed 11 --quiet
"$handseg" generate "$work/desks" --family mixed --sessions 30 --frames 4 --seed 21 --quiet
"$handseg" generate "$work/typists" --family desk --sessions 15 --frames 4 --seed 31 --quiet
mkdir -p "$work/extra"
for s in "$work"/people/*/ "$work"/desks/*/ "$work"/typists/*/; do
  ln -s "$s" "$work/extra/$(basename "$(dirname "$s")")_$(basename "$s")"
done
if [ -d "$masked" ]; then
  for s in "$masked"/*/; do
    [ -f "$s/camera.yml" ] && ln -s "$(cd "$s" && pwd -P)" "$work/extra/masked_$(basename "$s")"
  done
fi
if [ -n "${THRESHOLD:-}" ]; then
  threshold=$THRESHOLD
else
  EXTRA="$work/extra" bash scripts/cross-validate-sessions.sh "$handseg" "$work/ntu" "$work/cv" \
    "${options[@]}" | tee "$work/cross-validation.txt"
  types=(ntu="$work/cv")
  if [ -d "$masked" ]; then  # MASKED's scene type held out: a model of the NTU and generated ones
    name=$(basename "$masked")
    EXTRA="$work/people $work/desks $work/typists" bash scripts/cross-validate-scene-types.sh \
      "$handseg" "$work/scene-types" ntu="$work/ntu" "$name=$masked" -- "${options[@]}" |
      tee -a "$work/cross-validation.txt"
    types+=("$name=$work/scene-types/$name")
  fi
  bash scripts/threshold-over-scene-types.sh "${types[@]}" | tee -a "$work/cross-validation.txt"
  threshold=$(sed -n 's/^best threshold over [0-9]* scene types*: \([0-9]*\) votes.*/\1/p' \
    "$work/cross-validation.txt")
fi
mkdir -p "$work/all"
for s in "$work"/ntu/*/ "$work"/extra/*/; do
  ln -s "$(cd "$s" && pwd -P)" "$work/all/$(basename "$(dirname "$s")")_$(basename "$s")"
done
"$handseg" train "$work/all" "${options[@]}" --threshold "$threshold" --model "$model"
"$handseg" inspect "$model"

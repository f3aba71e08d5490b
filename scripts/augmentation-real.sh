#!/usr/bin/env bash
# Augmented training on real frames (docs/augmentation.md): two models of the default model's
# recipe trained alike on the NTU frames of every person but the held-out ones plus generated
# scenes (scripts/held-out-split.sh), one as the default model is trained and one with OPTIONS
# besides (default "--augment 1"; e.g. "--augment 1 --no-depth-forest"); each scored on the
# held-out people under every perturbation, and on every data set in EXTRA (a space-separated
# list of data-set folders; default ../shared/data/cerd where it is). BASE_OPTIONS go to both.
# Usage: bash scripts/augmentation-real.sh [NTU_FOLDER] [WORK] [HELD_OUT...]
#   (defaults ../shared/data/ntu, /tmp/handseg-augmentation, P06 P07). About 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/held-out-arguments.sh /tmp/handseg-augmentation "$@"
handseg=build/release/tools/handseg/handseg
read -r -a options <<<"${OPTIONS:---augment 1}"
read -r -a base <<<"${BASE_OPTIONS:-}"  # both models' (e.g. "--threshold 46", the default model's)
extra=${EXTRA:-}
[ -n "$extra" ] || { [ -d ../shared/data/cerd ] && extra=../shared/data/cerd; } || true
rm -rf "$work"
bash scripts/held-out-split.sh "$ntu" "$work" "${held[@]}"
"$handseg" train "$work/train" --model "$work/plain.model" ${base[@]+"${base[@]}"} --quiet
"$handseg" train "$work/train" --model "$work/augmented.model" ${base[@]+"${base[@]}"} \
  "${options[@]}" --quiet
for m in plain augmented; do
  echo "== $m model, held-out people ${held[*]} =="
  "$handseg" evaluate "$work/$m.model" "$work/test" --out "$work/eval-$m" --perturb all --quiet |
    sed -n '/^| change/,/^$/p'
  for data in $extra; do
    echo "== $m model, $data =="
    "$handseg" evaluate "$work/$m.model" "$data" --out "$work/eval-$m-$(basename "$data")" \
      --perturb "${PERTURB_EXTRA:-dark,cool,range}" --quiet | sed -n '/^| change/,/^$/p'
  done
done

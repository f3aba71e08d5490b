#!/usr/bin/env bash
# The mask's paths side by side (docs/performance.md): `handseg live` on whole frames (--no-roi),
# exact (--exact) and coarse to fine alternated in one shell, three rounds, then coarse to fine
# with RoI tracking; ms segmenting per frame and the mean F1 against the ground truth, per model
# and source. A model trained without the held-out people (the default model's recipe,
# scripts/held-out-split.sh) is scored on them; the installed default and realtime models on the
# same folders (they saw those people: their F1 compares the paths, not the models) and on
# generated scenes.
# MODELS (default "held-out default realtime") picks the rows' models.
# Usage: bash scripts/fast-path-figures.sh [NTU_FOLDER] [WORK] [HELD_OUT...]
#   (defaults ../shared/data/ntu, /tmp/handseg-fast-path, P06 P07). About 20 minutes on 2 cores
#   the first time (the held-out model's training), a few minutes after (WORK is kept).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/held-out-arguments.sh /tmp/handseg-fast-path "$@"
handseg=build/release/tools/handseg/handseg
if [ ! -f "$work/held-out.model" ]; then
  rm -rf "$work"
  bash scripts/held-out-split.sh "$ntu" "$work" "${held[@]}"
  "$handseg" train "$work/train" --model "$work/held-out.model" --features both --quiet
fi
grep -m1 "model name" /proc/cpuinfo
# One line: "ms F1" of a live run.
measure() {
  "$handseg" live "$@" --no-display --out "$work/live" --threads 2 --quiet 2>&1 |
    awk '/ms segmenting per frame/ { for (i = 1; i < NF; ++i) if ($(i + 1) == "ms") ms = $i }
         /over the whole frame/ { for (i = 1; i < NF; ++i) if ($(i + 1) == "%") f1 = $i }
         END { printf "%s ms, F1 %s %%", ms, f1 }'
}
sources=()
for p in "${held[@]}"; do sources+=("--folder $work/test/$p"); done
sources+=("--synthetic --synthetic-frames 30")
echo "| model | source | round | exact, whole frame | coarse to fine, whole frame |" \
  "coarse to fine, RoI tracking |"
echo "|---|---|---|---|---|---|"
read -r -a models <<<"${MODELS:-held-out default realtime}"
for model in "${models[@]}"; do
  [ "$model" = held-out ] && model="$work/held-out.model"
  for source in "${sources[@]}"; do
    [ "$model" = "$work/held-out.model" ] && [[ $source == --synthetic* ]] && continue
    read -r -a s <<<"$source"
    for round in 1 2 3; do
      exact=$(measure "$model" "${s[@]}" --no-roi --exact)
      coarse=$(measure "$model" "${s[@]}" --no-roi)
      roi=$(measure "$model" "${s[@]}")
      echo "| $(basename "$model") | ${source##*/} | $round | $exact | $coarse | $roi |"
    done
  done
done

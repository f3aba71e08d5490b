#!/usr/bin/env bash
# Leave-one-session-out cross-validation of handseg's training on a data set whose sessions are
# different people (or cameras, or rooms): for each session a model trained on all the others
# scores it. Prints each held-out session's mean per-image F1 at the fold model's own threshold
# and at the threshold that is best over all folds together, which it prints last (the
# threshold to give `handseg train --threshold` for a model trained on every session).
# Usage: bash scripts/cross-validate-sessions.sh HANDSEG DATASET WORK [train options...]
# With EXTRA=FOLDER, the sessions of that data set (e.g. generated scenes) join every fold's
# training and are never held out.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 HANDSEG DATASET WORK [train options...]" >&2; exit 2; }
handseg=$1 dataset=$(cd "$2" && pwd) work=$3
shift 3
mkdir -p "$work"
sessions=()
for s in "$dataset"/*/; do [ -f "$s/camera.yml" ] && sessions+=("$(basename "$s")"); done
[ ${#sessions[@]} -ge 2 ] ||
  { echo "$dataset: cross-validation needs at least two sessions" >&2; exit 1; }
for held in "${sessions[@]}"; do
  fold="$work/$held"
  rm -rf "$fold" && mkdir -p "$fold/train" "$fold/test"
  for s in "${sessions[@]}"; do
    target=train
    [ "$s" = "$held" ] && target=test
    ln -s "$dataset/$s" "$fold/$target/$s"
  done
  if [ -n "${EXTRA:-}" ]; then
    for s in "$(cd "$EXTRA" && pwd)"/*/; do
      [ -f "$s/camera.yml" ] && ln -s "$s" "$fold/train/extra_$(basename "$s")"
    done
  fi
  "$handseg" train "$fold/train" --model "$fold/model.model" --quiet "$@" >"$fold/train.log" 2>&1
  "$handseg" evaluate "$fold/model.model" "$fold/test" --out "$fold/eval" --quiet \
    >"$fold/evaluate.log" 2>&1
  chosen=$(sed -n 's/^| votes, entire image | \([0-9]*\) | \([0-9.]*\) %.*/\1 \2/p' \
    "$fold/evaluate.log")
  echo "$held: threshold ${chosen% *} (chosen on its training set): mean F1 ${chosen#* } %"
done
# The threshold with the best mean F1 over the folds (the mean of every fold's thresholds.csv).
best=$(awk -F, 'FNR > 1 { s[$1] += $2 }
  END { b = -1; for (k in s) if (b < 0 || s[k] > s[b]) b = k; print b }' \
  "$work"/*/eval/thresholds.csv)
awk -F, -v best="$best" 'FNR > 1 && $1 == best { sum += $2; n += 1 }
  END { printf "best threshold over all folds: %d votes, mean F1 %.1f %%\n", best, 100 * sum / n }
' "$work"/*/eval/thresholds.csv
for held in "${sessions[@]}"; do
  awk -F, -v t="$best" -v held="$held" \
    'FNR > 1 && $1 == t { printf "%s at %d votes: mean F1 %.1f %%\n", held, t, 100 * $2 }' \
    "$work/$held/eval/thresholds.csv"
done

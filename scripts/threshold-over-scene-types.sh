#!/usr/bin/env bash
# The threshold that does best over kinds of scene: each TYPE=FOLDER names the cross-validation
# folds of one kind of real scene (every eval/thresholds.csv below FOLDER is one held-out fold:
# the leave-one-person-out folds of scripts/cross-validate-sessions.sh, a fold of
# scripts/cross-validate-scene-types.sh). A type's F1 at a threshold is the mean of its folds'
# mean per-image F1; the threshold printed last maximises the mean over the types, so that one
# kind of scene with many frames does not choose the threshold for all the others.
# Usage: bash scripts/threshold-over-scene-types.sh TYPE=FOLDER TYPE=FOLDER...
# e.g. bash scripts/threshold-over-scene-types.sh ntu=/tmp/handseg-default-model/cv \
#        counter=/tmp/handseg-default-model/scene-types/counter
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 TYPE=FOLDER..." >&2; exit 2; }
for t in "$@"; do
  folder=${t#*=}
  [ "$folder" != "$t" ] || { echo "$t: expected TYPE=FOLDER" >&2; exit 2; }
  [ -n "$(find "$folder" -path '*/eval/thresholds.csv' 2>/dev/null)" ] ||
    { echo "$folder: no eval/thresholds.csv below it (scene type ${t%%=*})" >&2; exit 1; }
done
for t in "$@"; do
  files=$(find "${t#*=}" -path '*/eval/thresholds.csv' | sort)
  # shellcheck disable=SC2086
  awk -F, -v type="${t%%=*}" 'FNR > 1 { s[$1] += $2; n[$1]++ }
    END { for (k in s) printf "%s,%d,%.6f\n", type, k, s[k] / n[k] }' $files
done | awk -F, '
  { f[$2] = f[$2] + $3; c[$2]++; types[$1] = 1
    per[$2] = per[$2] sprintf(" %s %.1f %%,", $1, 100 * $3) }
  END {
    nt = 0; for (t in types) nt++
    best = -1
    for (k in f)
      if (c[k] == nt && (best < 0 || f[k] > f[best] || (f[k] == f[best] && k + 0 < best + 0)))
        best = k
    if (best < 0) { print "the scene types have no threshold in common" > "/dev/stderr"; exit 1 }
    line = per[best]; sub(/,$/, "", line)
    printf "best threshold over %d scene type%s: %d votes, mean F1 %.1f %% (%s)\n",
           nt, nt == 1 ? "" : "s", best, 100 * f[best] / nt, substr(line, 2)
  }'

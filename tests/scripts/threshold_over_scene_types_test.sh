#!/usr/bin/env bash
# scripts/threshold-over-scene-types.sh picks the threshold with the best mean over the scene
# types, each type the mean of its folds, and refuses a folder without folds.
set -euo pipefail
script=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fold() {  # fold FOLDER F1_AT_0 F1_AT_1 F1_AT_2
  mkdir -p "$1/eval"
  printf 'threshold,mean_f1,pooled_f1\n0,%s,0\n1,%s,0\n2,%s,0\n' "$2" "$3" "$4" \
    >"$1/eval/thresholds.csv"
}
# People: two folds, best at 2 (mean 0.9); the counter: one fold, best at 0.
fold "$work/people/P01" 0.5 0.8 0.9
fold "$work/people/P02" 0.5 0.8 0.9
fold "$work/counter/c" 0.9 0.6 0.1
out=$(bash "$script" people="$work/people")
[ "$out" = "best threshold over 1 scene type: 2 votes, mean F1 90.0 % (people 90.0 %)" ] ||
  { echo "one type: $out" >&2; exit 1; }
out=$(bash "$script" people="$work/people" counter="$work/counter")
# Means over the types: 0 -> 0.7, 1 -> 0.7, 2 -> 0.5; a tie goes to the lower threshold.
expected="best threshold over 2 scene types: 0 votes, mean F1 70.0 %"
expected+=" (people 50.0 %, counter 90.0 %)"
[ "$out" = "$expected" ] ||
  { echo "two types: $out" >&2; exit 1; }
if bash "$script" people="$work/nothing" 2>"$work/err"; then
  echo "a folder without folds was accepted" >&2
  exit 1
fi
grep -q "no eval/thresholds.csv below it" "$work/err" || { cat "$work/err" >&2; exit 1; }
echo "threshold-over-scene-types: as expected"

#!/usr/bin/env bash
# Leave-one-scene-type-out cross-validation: each TYPE=DATASET names the data set of one kind of
# real scene (Kinect frames of seated people, an ego-centric grasp at a counter, ...); for each
# type a model trained on every other type's sessions (plus those of EXTRA, one or more data sets
# separated by spaces, e.g. generated scenes)
# scores that type's frames. It says how a recipe does on a kind of scene it has never seen,
# where leave-one-person-out says how it does on a new person in a kind of scene it knows.
# Prints, per held-out type, the mean per-image F1 at the fold model's threshold (the given
# --threshold, or chosen on its training set) and at the best threshold for the held-out frames.
# Usage: bash scripts/cross-validate-scene-types.sh HANDSEG WORK TYPE=DATASET... \
#          [-- train options...]
# e.g., after scripts/train-default-model.sh (its work folder W=/tmp/handseg-default-model):
#   EXTRA="$W/people $W/desks $W/typists" bash scripts/cross-validate-scene-types.sh \
#     build/release/tools/handseg/handseg /tmp/scene-types ntu=$W/ntu counter=../shared/data/cerd \
#     -- --features both --threshold 47
set -euo pipefail
[ $# -ge 4 ] ||
  { echo "usage: $0 HANDSEG WORK TYPE=DATASET TYPE=DATASET... [-- train options...]" >&2; exit 2; }
handseg=$1 work=$2
shift 2
types=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case $1 in
    *=*) [ -d "${1#*=}" ] ||
           { echo "${1#*=}: no such data set (for scene type ${1%%=*})" >&2; exit 1; }
         types+=("$1") ;;
    *) echo "$1: expected TYPE=DATASET" >&2; exit 2 ;;
  esac
  shift
done
[ $# -gt 0 ] && shift
[ ${#types[@]} -ge 2 ] || { echo "cross-validation needs at least two scene types" >&2; exit 1; }
mkdir -p "$work"
for held in "${types[@]}"; do
  name=${held%%=*}
  fold="$work/$name"
  rm -rf "$fold" && mkdir -p "$fold/train" "$fold/test"
  for t in "${types[@]}"; do
    target=train
    [ "$t" = "$held" ] && target=test
    for s in "$(cd "${t#*=}" && pwd -P)"/*/; do
      [ -f "$s/camera.yml" ] && ln -s "$s" "$fold/$target/${t%%=*}_$(basename "$s")"
    done
  done
  for extra in ${EXTRA:-}; do
    for s in "$(cd "$extra" && pwd -P)"/*/; do
      [ -f "$s/camera.yml" ] &&
        ln -s "$(cd "$s" && pwd -P)" "$fold/train/extra_$(basename "$extra")_$(basename "$s")"
    done
  done
  "$handseg" train "$fold/train" --model "$fold/model.model" --quiet "$@" >"$fold/train.log" 2>&1
  "$handseg" evaluate "$fold/model.model" "$fold/test" --out "$fold/eval" --quiet \
    >"$fold/evaluate.log" 2>&1
  row='^| votes, entire image | \([0-9]*\) | \([0-9.]*\) % | \([0-9.]*\) % | \([0-9]*\) |.*'
  said="$name held out: mean F1 \\2 % at \\1 votes (the fold's), \\3 % at \\4 votes (its best)"
  sed -n "s/$row/$said/p" "$fold/evaluate.log"
done

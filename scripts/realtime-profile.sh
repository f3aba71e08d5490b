#!/usr/bin/env bash
# The real-time profile (§3.3, (3.23)): models on fewer features and fewer trees, each scored on
# real frames of people it was not trained on and timed per whole frame on this machine, so
# that a time budget picks the most accurate one that fits. Trains on the NTU Kinect frames of
# every person but the held-out ones (labelled with `handseg label --nearest`) plus generated
# scenes, as the default model is (docs/default-model.md); writes WORK/profile.csv and
# WORK/profile.png (F1 against ms per frame).
# Usage: bash scripts/realtime-profile.sh [NTU_FOLDER] [WORK] [HELD_OUT...]
#   (defaults ../shared/data/ntu, /tmp/handseg-realtime-profile, P06 P07)
# PROFILES="both:60 subset:60:60 ..." sets the ladder (features:trees, or subset:N:trees);
# BUDGET_MS=40 also names the most accurate profile whose whole frame takes at most 40 ms here.
# About 10 minutes on 2 cores. Time it on a quiet machine: the figures are this machine's.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/held-out-arguments.sh /tmp/handseg-realtime-profile "$@"
handseg=build/release/tools/handseg/handseg
[ -x "$handseg" ] || { echo "$handseg: build the project first (scripts/test.sh)" >&2; exit 1; }
profiles=${PROFILES:-"both:60 subset:100:60 subset:60:60 subset:30:60 subset:60:30 subset:30:20"}
rm -rf "$work"
bash scripts/held-out-split.sh "$ntu" "$work" "${held[@]}"
echo "profile,features,trees,nodes,threshold,mean_f1_percent,ms_per_frame" > "$work/profile.csv"
for p in $profiles; do
  IFS=: read -r kind a b <<<"$p"
  if [ "$kind" = subset ]; then features="subset:$a" trees=$b; else features=$kind trees=$a; fi
  model="$work/$p.model"
  "$handseg" train "$work/train" --features "$features" --trees "$trees" --model "$model" --quiet \
    >"$work/$p.train.log" 2>&1
  "$handseg" evaluate "$model" "$work/test" --out "$work/$p.eval" --quiet \
    >"$work/$p.evaluate.log" 2>&1
  chosen=$(sed -n 's/^| votes, entire image | \([0-9]*\) | \([0-9.]*\) %.*/\1 \2/p' \
    "$work/$p.evaluate.log")
  nodes=$("$handseg" inspect "$model" | sed -n 's/^forest: [0-9]* trees, \([0-9]*\) nodes.*/\1/p')
  echo "$p,$features,$trees,$nodes,${chosen% *},${chosen#* }" >> "$work/scores.csv"
done
# Time after all training, ROUNDS (2) rounds over every model and held-out person, interleaved,
# so that the machine's drift hits every model alike: whole frames (no RoI), reading and writing
# not counted; a model's figure is the median of its runs.
for round in $(seq "${ROUNDS:-2}"); do
  for p in $profiles; do
    for h in "${held[@]}"; do
      t=$("$handseg" live "$work/$p.model" --folder "$work/test/$h" --no-roi --no-display --quiet \
            --out "$work/live" | sed -n 's/.*; \([0-9.]*\) ms segmenting per frame.*/\1/p')
      echo "$p $t" >> "$work/times.txt"
    done
  done
done
while IFS=, read -r p rest; do
  ms=$(awk -v p="$p" '$1 == p { print $2 }' "$work/times.txt" | sort -n |
       awk '{ v[NR] = $1 }
            END { printf "%.0f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }')
  echo "$p,$rest,$ms" | tee -a "$work/profile.csv"
done < "$work/scores.csv"
/usr/bin/python3 - "$work" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)" <<'PLOT'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
work, cpu = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(f"{work}/profile.csv")))
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for r in rows:
    x, y = float(r["ms_per_frame"]), float(r["mean_f1_percent"])
    ax.plot(x, y, "o", color="tab:blue")
    ax.annotate(f'{r["features"]}, {r["trees"]} trees', (x, y), textcoords="offset points",
                xytext=(5, 4), fontsize=8)
ax.set_xlabel(f"ms per whole 640x480 frame, 2 threads ({cpu})")
ax.set_ylabel("mean per-image F1 on held-out people (%)")
ax.set_title("Real-time profile: accuracy against time on real Kinect frames", fontsize=10)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(f"{work}/profile.png", dpi=110)
print(f"wrote {work}/profile.csv and {work}/profile.png")
PLOT
if [ -n "${BUDGET_MS:-}" ]; then
  awk -F, -v budget="$BUDGET_MS" -v work="$work" '
    NR > 1 && $7 <= budget && (best == "" || $6 > f1) { best = $1; f1 = $6; ms = $7 }
    END { if (best == "") print "no profile fits " budget " ms per frame here";
          else printf "within %s ms per frame: %s (F1 %s %%, %s ms): %s/%s.model\n",
                      budget, best, f1, ms, work, best }' "$work/profile.csv"
fi

#pragma once
// The --help texts of the tool.

namespace handseg::cli::usage {

constexpr const char* overview = R"(handseg - segment a hand from RGB-D images with a random forest

Usage: handseg COMMAND [ARGUMENTS] [OPTIONS]

Commands:
)";

constexpr const char* features = R"(Usage: handseg features COLOR DEPTH --pixels X,Y[;X,Y...] [OPTIONS]
       handseg features --list [OPTIONS]

Prints the values of the per-pixel features (docs/features.md) of one RGB-D frame as CSV:
a header "x,y,<feature names>" and one row per pixel. Depth features of a pixel whose own
depth is invalid (<= 10 mm) print as nan. Values print with 9 significant digits, enough to
read back the exact float.

Arguments:
  COLOR                 color image (PNG or JPEG, 8-bit)
  DEPTH                 depth image (16-bit PNG, millimetres, registered to COLOR)

Options:
  --pixels X,Y;X,Y      pixels to print (x = column, y = row)
  --pixels-file FILE    pixels to print, one "x,y" per line
  --features CHOICE     depth | color | both (default) | index list "0-26,81" | names
  --model MODEL         use the feature parameters (Gabor, depth offsets) of a model file
  --depth-seed N        seed of the depth probe pairs (default 2017)
  --depth-distribution  normal35 (default) | normal70 | uniform210
  --list                print index, name, group and parameters of every feature instead
  --out FILE            write the CSV to FILE instead of standard output
)";

constexpr const char* forest = R"(Usage: handseg forest train DATA --labels COLUMN|LABELS.npy --model MODEL [OPTIONS]
       handseg forest predict MODEL DATA --out VOTES
       handseg forest importance MODEL

The random forest of handseg on any table of numbers (docs/forest.md). DATA is a CSV file with
a header of column names, or a NumPy .npy float32/float64 matrix (points x features); labels
are 0 or 1: a CSV column (dropped from the features) or a second .npy vector.

train options:
  --trees N             trees (default 60)
  --depth N             maximum depth (default 20)
  --min-split N         nodes with fewer points become leaves (default 10)
  --mtry N              features tried per node (default floor(sqrt(d)))
  --fraction F          points per tree (default 0.6)
  --replacement         draw each tree's points with replacement (default without)
  --seed N              random seed (default 1)
  --threads N           threads (default: every core)
  --importance          also compute the out-of-bag permutation importance
  --quiet               no progress output

predict writes one vote count (0..trees) per row: VOTES.csv (a "votes" column) or VOTES.npy
(uint8). importance prints each feature's normalised and scaled importance and spread.
)";

constexpr const char* inspect = R"(Usage: handseg inspect MODEL [--top N]

Prints what a model file holds: the features, the forest's size, how it was trained, the
chosen thresholds and the N (default 20) most important features.
)";

constexpr const char* generate = R"(Usage: handseg generate OUT [--sessions N] [--frames M] [--seed S] [OPTIONS]

Writes a data set (docs/dataset.md) of generated ego-centric desk scenes: per session a table
with 3-8 objects (boxes, cylinders, mugs, books; some skin-colored; a printed photo of a hand),
a reference frame without the hand, and M frames with a right hand and forearm entering from
the bottom right (open, pointing, grasping, touching, partly hidden), each with its exact mask.
Depth behaves like a structured-light camera: quantisation that grows with distance, noise, and
invalid pixels in the projector's shadow, on dark surfaces and at depth edges.

Options:
  --sessions N          sessions (default 4)
  --frames M            frames per session (default 10)
  --seed S              seed (default 1): the same seed writes the same files
  --family F            mixed (default) | ec1 (color is the better cue) | ec2 (depth is)
  --size WxH            image size (default 640x480)
  --captures K          depth captures per frame and reference (default 1), for averaging
  --quiet               no progress output
)";

}  // namespace handseg::cli::usage

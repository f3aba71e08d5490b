#pragma once
// The --help texts of the tool.

// The forest and feature options shared by train, demo and experiment.
#define HANDSEG_MODEL_OPTIONS                                                                     \
  "\n"                                                                                            \
  "Model options:\n"                                                                              \
  "  --features F          depth | color | both (default) | subset:N | index or name list\n"      \
  "  --subset N            train on the chosen features, keep the N most important, retrain\n"    \
  "  --roi                 draw the training points inside each image's RoI (§3.4)\n"            \
  "  --post-filter         also choose a threshold for the post-filtered votes (§4.4)\n"         \
  "  --points N            training points per class and image (default 1000)\n"                  \
  "  --ground-truth G      mask (NNNNNN_mask.png, default) | label (NNNNNN_label.png)\n"          \
  "  --threshold-images N  images scored to choose the threshold (default: all)\n"                \
  "  --threshold T         the model's skin threshold, given instead of chosen on the training\n" \
  "                        set (e.g. the best on held-out people: "                               \
  "scripts/cross-validate-sessions.sh)\n"                                                         \
  "  --reference-focal F   the focal length, px, at which the model stores its depth probes\n"    \
  "                        (default 525); each session's are scaled to its camera.yml's\n"        \
  "  --trees N --depth N --min-split N --mtry N --fraction F --replacement --seed N\n"            \
  "                        the forest (defaults: Tab. 3.6: 60, 20, 10, sqrt(d), 0.6, no, 1)\n"    \
  "  --depth-seed N --depth-distribution normal35|normal70|uniform210\n"                          \
  "                        the depth probe pairs\n"                                               \
  "  --missing-depth MM    a depth probe off the image or without depth reads the frame's\n"      \
  "                        maximum depth, or MM when that is more (default 0: the maximum;\n"     \
  "                        e.g. 4000 for frames behind a range filter; docs/features.md)\n"       \
  "  --augment N           also train on N changed copies of each image: light (gain 0.25-2,\n"   \
  "                        gamma), white balance, camera noise, blur, JPEG, depth noise and\n"    \
  "                        holes, misregistration, missing near depth, mirror (default 0;\n"      \
  "                        docs/augmentation.md); training takes about N+1 times as long\n"       \
  "  --augment-seed S      the copies' seed (default 1)\n"                                        \
  "  --augment-changes L   photometric,white-balance,sensor,depth-gaps,low-light,mirror,\n"       \
  "                        geometric (default: photometric,sensor,mirror; white-balance is\n"     \
  "                        part of photometric; sensor is misregistration,depth-noise and\n"      \
  "                        depth-gaps, which is edge-holes,min-range,range-filter; each\n"        \
  "                        also alone)\n"                                                         \
  "  --no-depth-forest     also a forest on the color and texture features alone, which votes\n"  \
  "                        on the pixels without valid depth (too near the camera, sunlight,\n"   \
  "                        dark skin), also where skin that is no hand has lost its depth;\n"     \
  "                        training takes two to four times as long (docs/model-format.md)\n"     \
  "  --no-depth-subset N   the no-depth forest keeps its N most important features (default:\n"   \
  "                        as many as the subset, or all); each costs time per frame\n"           \
  "  --color-constancy C   none (default) | shades-of-gray[=P]: each frame's colors balanced\n"   \
  "                        before its features, in training and whenever the model segments,\n"   \
  "                        so a camera's white balance matters less (P 1-16, default 6;\n"        \
  "                        docs/features.md)\n"                                                   \
  "  --smooth-colors S     whenever the model segments, each frame's colors smoothed by a\n"      \
  "                        Gaussian of sigma S px (0-16; default 0: none) before its features,\n" \
  "                        so a dim room's camera noise matters less; training reads its\n"       \
  "                        frames as recorded (docs/features.md)\n"                               \
  "  --no-depth-registration  a depth model keeps no depth registration: by default it keeps\n"   \
  "                        how far its training frames' depth lay off their color, and moves\n"   \
  "                        a frame's depth further off back into that range before it\n"          \
  "                        segments it (docs/features.md)\n"                                      \
  "  --threads N           threads (default: every core)\n"

namespace handseg::cli::usage {

constexpr const char* overview = R"(handseg - segment a hand from RGB-D images with a random forest

Usage: handseg COMMAND [ARGUMENTS] [OPTIONS]

Commands:
)";

constexpr const char* features =
    R"(Usage: handseg features COLOR DEPTH --pixels X,Y[;X,Y...] [OPTIONS]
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
  --depth-distribution D    normal35 (default) | normal70 | uniform210
  --focal F             the frame's focal length, px: depth probes are scaled to it from the
                        model's reference focal length (525 px without --model); without
                        --focal they apply as stored
  --list                print index, name, group and parameters of every feature instead
  --out FILE            write the CSV to FILE instead of standard output
)";

constexpr const char* forest =
    R"(Usage: handseg forest train DATA --labels COLUMN|LABELS.npy --model MODEL [OPTIONS]
       handseg forest predict MODEL DATA --out VOTES [--probabilities] [--threads N]
       handseg forest importance MODEL

The random forest of handseg on any table of numbers (docs/forest.md). DATA is a CSV file with
a header of column names, or a NumPy .npy float32/float64 matrix (points x features); labels
are 0 or 1: a CSV column (dropped from the features) or a second .npy vector.

train options:
  --labels L            the labels: a CSV column's name, or a .npy vector of 0 and 1
  --model MODEL         the model file to write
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

predict options:
  --out VOTES           votes (or probabilities) to write: .csv or .npy
  --probabilities       the soft votes instead of the vote counts
  --threads N           threads (default: every core)

predict writes one vote count (0..trees) per row: VOTES.csv (a "votes" column) or VOTES.npy
(uint8); a row is class 1 by the thesis's rule with votes > trees / 2. With --probabilities it
writes soft votes instead: per row the mean over the trees of the share of class-1 training
points in the leaf it reaches (0..1; a "probability" column or float32 .npy), the estimate
scikit-learn's predict_proba gives. importance prints each feature's normalised and scaled
importance and spread.
)";

#define HANDSEG_SOURCE_OPTIONS                                                                   \
  "Frame source (exactly one):\n"                                                                \
  "  --device[=URI]        an OpenNI2 camera (Kinect v1, Xtion, Carmine, Orbbec); alone, the "   \
  "first\n"                                                                                      \
  "  --oni FILE            an OpenNI .oni recording, read as fast as it is processed\n"          \
  "  --freenect[=N]        the N-th Kinect v1 (from 1; alone: the first) through libfreenect, "  \
  "without\n"                                                                                    \
  "                        OpenNI2: registered depth; under fakenect (FAKENECT_PATH), its "      \
  "recording\n"                                                                                  \
  "  --synthetic           generated desk scenes (frame 0 without the hand), of --width W "      \
  "--height H\n"                                                                                 \
  "  --synthetic-frames N  frames of --synthetic (30)\n"                                         \
  "  --seed S              the seed of --synthetic's scenes (1)\n"                               \
  "Camera and recording options:\n"                                                              \
  "  --width W --height H --fps F   the camera's mode (640x480 at 30)\n"                         \
  "  --mirror yes|no       mirrored images (no: the true view, whatever the camera's default)\n" \
  "  --recording-mirrored yes|no    override what a recording says about its mirroring\n"        \
  "  --recording-registered yes|no  override what a recording says about depth registration\n"   \
  "  --timeout MS          the longest wait for a frame before it is an error (5000)\n"

constexpr const char* live =
    "Usage: handseg live [MODEL] SOURCE [--out DIR] [--video FILE.avi] [OPTIONS]\n"
    "\n"
    "Without MODEL, the installed default model (trained on real Kinect frames of people,\n"
    "docs/default-model.md); MODEL 'realtime' is the installed one of a third to a half of its\n"
    "time per frame.\n"
    "Segments frames as they come: each frame's votes inside the region of interest around the\n"
    "hand found in the previous frame (the whole frame when there was none), then [votes > T]\n"
    "coarse to fine: a grid of every 8th pixel first, then the pixels near the hand's boundary\n"
    "(docs/performance.md); --exact walks every pixel.\n"
    "Shows a window where there is a display (q or Esc stops); else writes overlays to DIR\n"
    "(handseg-live when neither --out nor --video is given). Prints frames per second; on sources\n"
    "with ground truth (--synthetic, --folder with masks) also the mean F1.\n"
    "\n" HANDSEG_SOURCE_OPTIONS
    "  --folder SESSION      a session folder of the data-set format (docs/dataset.md)\n"
    "  --focal F             --folder's focal length, px, instead of its camera.yml (which it "
    "then\n"
    "                        need not have)\n"
    "Options:\n"
    "  --out DIR             write NNNNNN_overlay.png per frame (hand tinted green, RoI in "
    "orange)\n"
    "  --video FILE.avi      write the overlays as an MJPG video\n"
    "  --frames N            stop after N frames\n"
    "  --threshold T         votes above T are hand (default: the model's chosen threshold)\n"
    "  --post-filter         smooth the votes with the joint bilateral post-filter first\n"
    "  --no-roi              segment every whole frame\n"
    "  --exact               every pixel's votes, not coarse to fine (slower; the same mask but "
    "for\n"
    "                        a few pixels at the hand's boundary)\n"
    "  --exit-risk R         without --exact, each pixel's trees stop once the chance that the\n"
    "                        trees left change its side is below R (0.01; 0: exactly settled)\n"
    "  --full-every N        segment the whole frame every N-th frame to find a lost hand (15; 0 "
    "never)\n"
    "  --lost-after K        the whole frame after K frames whose RoI held no confident hand (1; 0 "
    "never)\n"
    "  --min-hand CM2        a region whose pixels with depth cover less than this is no hand,\n"
    "                        and one smaller at its depth no confident hand: it is not followed,\n"
    "                        the whole frame is searched again (15; 0: every region)\n"
    "  --no-depth-anchor CM2 a model with a no-depth forest: its votes count where they join this\n"
    "                        many cm2 of hand with depth (15; 0: every vote)\n"
    "  --display | --no-display   force the window on or off\n"
    "  --threads N           threads for one frame (0 = all cores)\n"
    "  --quiet               no progress lines\n"
    "\n"
    "Example: handseg live hand.model --oni Captured.oni --out live-overlays\n";

constexpr const char* capture =
    "Usage: handseg capture SOURCE --out SESSION [--every N | --keys] [OPTIONS]\n"
    "\n"
    "Collects a training session as the thesis did (§3.1): first the reference frame, the scene\n"
    "without the hand; then frames with the hand, one per Enter key press (the default for a\n"
    "camera; q and Enter ends) or every N-th frame (the default for recordings and --synthetic:\n"
    "every frame). Writes a session folder (docs/dataset.md) and then labels it from the\n"
    "reference as 'handseg label' does, with review images in SESSION/review.\n"
    "\n" HANDSEG_SOURCE_OPTIONS
    "Options:\n"
    "  --out SESSION         the session folder to create\n"
    "  --every N             take every N-th frame, no key presses\n"
    "  --keys                take a frame per line on standard input, also from recordings\n"
    "  --frames N            stop after N frames with the hand\n"
    "  --reference-captures K    K depth captures of the reference, averaged when labelling (1)\n"
    "  --skip N              drop the first N frames (a camera's exposure settling)\n"
    "  --record FILE.oni     also record both streams to an .oni file (--device or --oni)\n"
    "  --overwrite           write into a folder that already holds a session\n"
    "  --no-label            do not label the frames afterwards\n"
    "  --quiet               no progress lines\n"
    "\n"
    "Example: handseg capture --device --out sessions/desk01 --reference-captures 3\n";

constexpr const char* inspect = R"(Usage: handseg inspect [MODEL] [--top N]

Prints what a model file holds: the features, the forest's size, how it was trained, the
chosen thresholds and the N (default 20) most important features. Without MODEL, the installed
default model (its path first); MODEL 'realtime' is the installed real-time model.

Options:
  --top N               the most important features to list (default 20)
)";

constexpr const char* register_depth =
    R"(Usage: handseg register MODEL DATASET --model OUT [--threads N]

Measures the depth registration of DATASET's frames (how far each frame's depth lies off its
color; docs/features.md) and writes MODEL with it to OUT, its forests unchanged: for a model
trained before models kept one, or with --no-depth-registration. Give the data set the model
was trained on. A frame the model then segments whose depth lies further off is segmented with
its depth moved back into that range. MODEL is a model file or an installed model's name.

Options:
  --model OUT           the file to write the model to
  --threads N           threads (default: every core)
)";

constexpr const char* generate =
    R"(Usage: handseg generate OUT [--sessions N] [--frames M] [--seed S] [OPTIONS]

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
  --family F            mixed (default) | ec1 (color is the better cue) | ec2 (depth is) |
                        person (a person facing the camera, one hand raised, camera artifacts) |
                        desk (a person typing at a desk seen from the front or side, both
                        hands, often nearer than the depth camera measures; camera artifacts)
  --size WxH            image size (default 640x480)
  --focal F             focal length in pixels at that size (default 525 at 640x480, scaled
                        with the width): e.g. a RealSense D435 --size 640x480 --focal 615, an
                        Azure Kinect --size 1280x720 --focal 605
  --captures K          depth captures per frame and reference (default 1), for averaging
  --quiet               no progress output
)";

constexpr const char* train = R"(Usage: handseg train DATASET --model MODEL [OPTIONS]

Trains a segmentation model on every session of DATASET (docs/dataset.md): 1000 skin and
1000 non-skin points per image, their features, a forest with the thesis's parameters, the
out-of-bag importance, and the skin threshold with the best mean F1 on the training set.

Options:
  --model MODEL         the model file to write
  --quiet               no progress output
)" HANDSEG_MODEL_OPTIONS R"(
Example: handseg train data/training --features both --model both.model
)";

constexpr const char* segment =
    R"(Usage: handseg segment [MODEL] INPUTS... --out DIR [--threshold T] [--post-filter]

Segments frames and writes, per frame, NAME_votes.png (the votes map as a color map),
NAME_mask.png (255 skin) and NAME_overlay.png (the hand tinted on the color image).
Without MODEL (a model file), the installed default model (docs/default-model.md); MODEL
'realtime' is the installed real-time model, a third to a half of the default's time per
frame.
INPUTS are data-set or session folders, folders of NAME_color.png|jpg + NAME_depth.png pairs,
or COLOR DEPTH file pairs.

Options:
  --out DIR       the folder to write the images to
  --threshold T   votes > T is skin (default: the model's chosen threshold)
  --post-filter   filter the votes first (joint bilateral, §4.4) and use its threshold
  --no-depth-anchor CM2  a model with a no-depth forest: its votes count where they join
                  this many cm2 of hand with depth (15; 0: every vote)
  --min-hand CM2  a model that reads depth: a region of hand whose pixels with depth cover
                  less than this is no hand (15; 0: every region)
  --focal F       focal length of folder and file inputs, pixels (needed by models that read
                  depth; sessions give theirs in camera.yml; Kinect v1 at 640x480: 525)
  --threads N     threads (default: every core)
  --quiet         no progress output
)";

constexpr const char* evaluate =
    R"(Usage: handseg evaluate MODEL DATASET --out DIR [--roi] [--post-filter] [--perturb LIST]

The threshold evaluation of §4: for every threshold the mean per-image F1 and the pooled F1,
the chosen (the model's) and the optimal F1, precision and recall. Writes thresholds.csv,
images.csv (per image at the chosen threshold), f1.png and importance.png to DIR. MODEL is a
model file or an installed model's name (default, realtime).

With --perturb, also a robustness report: the same scoring with every frame changed the way
other rooms and cameras change it, one change at a time, and the F1 each change costs
(robustness.csv, robustness.png, perturb-NAME/; docs/augmentation.md).

Options:
  --out DIR         the folder to write the tables and plots to
  --roi             score inside each image's RoI (§3.4) instead of the entire image
  --post-filter     also score the post-filtered votes (filtered_*)
  --no-depth-anchor CM2  a model with a no-depth forest: its votes count where they join
                    this many cm2 of hand with depth (15; 0: every vote)
  --min-hand CM2    a model that reads depth: a region of hand whose pixels with depth
                    cover less than this is no hand, at every threshold (15; 0: every region)
  --ground-truth G  mask (default) | label
  --max-images N    score at most N images, spread over the data set
  --perturb LIST    dark, dim, bright, warm, cool, blur, jpeg, depth-noise, shift, holes,
                    range (comma-separated), or all
  --as-registered   a model with a depth registration: each frame's depth as it comes, even
                    where it lies further off the color than in the model's training frames
  --threads N       threads (default: every core)
  --quiet           no progress output
)";

constexpr const char* label =
    R"(Usage: handseg label SESSION|DATASET [--nearest] [--average] [--write-masks]

Ground truth from each session's reference frame (§3.1): pixels at least 9.9 mm in front of
the reference, the blob nearest and largest by inverse-depth area, and blobs of >= 50 px within
50 px of it. Writes NNNNNN_label.png per frame (0 invalid, 128 hand, 255 other) and a review
image per frame in SESSION/review/; flags frames whose nearest blob is not the largest or whose
hand area jumps. Where a frame already has NNNNNN_mask.png (e.g. generated scenes) it prints
the agreement with it.

Options:
  --average        average the depth of several captures (reference_depth_K.png,
                   NNNNNN_depth_K.png) over valid measurements first
  --write-masks    write NNNNNN_mask.png instead (for recordings without masks)
  --no-review      no review images
  --difference MM --min-area PX --max-distance PX   the rule's parameters
  --nearest        no reference frame: the hand is the object nearest the camera (people
                   facing it, gesture recordings): the valid pixels within --band of the
                   nearest depth and within --radius in 3-D of the nearest pixels' centre,
                   their connected blob. Weaker labels (docs/labeling.md).
  --band MM --radius M   --nearest's parameters (100 mm, 0.11 m)
  --quiet          no progress output
)";

constexpr const char* experiment = R"(Usage: handseg experiment DATASET --out DIR [OPTIONS]

The thesis's experiments (chapter 4) on any data set: its sessions are split into training and
verification; forests on depth, color, both and the most important subset of features are
trained on the entire image (EI) and on the RoI, evaluated on the entire image and inside the
RoI, with and without the post-filter; then the forest-size study of §3.3.2. Writes
DIR/report.md with tables shaped like Tab. 4.1, 4.2, 4.4 and 4.5, the plots, and whether each of
the thesis's findings holds on this data.

Options:
  --verify-fraction F   sessions for verification (default 0.25)
  --subset-size N       features in the subset (default 60)
  --extreme DATASET     also score the RoI models on a data set of extreme cases (Tab. 4.4)
  --out DIR             the folder to write the report to
  --quiet               no progress output
)" HANDSEG_MODEL_OPTIONS;

constexpr const char* demo = R"(Usage: handseg demo [--out DIR] [OPTIONS]

The main job in one command: generates a small training and verification set of desk scenes,
trains forests on depth, color and both feature types, chooses their thresholds on the
training set, scores them on the verification set, and writes DIR/report.md with tables, plots
and an image grid of verification frames (default DIR: handseg-demo). A few minutes on 2 cores.

Options:
  --out DIR      the report's folder (default handseg-demo)
  --sessions N   sessions (default 8, a quarter of them for verification)
  --frames M     frames per session (default 6)
  --size WxH     image size (default 320x240)
  --seed S       seed of the scenes (default 7)
  --trees N      trees per forest (default 60)
  --threads N    threads (default: every core)
  --real DATASET  also show the installed default model on 8 real frames of this data set
                 (sessions with camera.yml; scripts/ntu-dataset.sh makes one of the NTU frames)
  --family F     the scenes' family, as 'handseg generate --family' (default mixed)
  --captures K   depth captures per frame, as 'handseg generate --captures' (default 1)
  --quiet        no progress output

)" HANDSEG_MODEL_OPTIONS;

}  // namespace handseg::cli::usage

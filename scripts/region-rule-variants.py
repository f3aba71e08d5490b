#!/usr/bin/env python3
"""The region rule (docs/model-format.md, SegmentRequest::min_hand_cm2) against two variants: per
session, the mean per-image F1 over the whole frame without the rule, with it, with a smaller
least hand, and with hysteresis (a pixel of [votes > t] kept when its 8-connected region of
[votes > t - k] holds the least hand's surface with depth). Every column comes from the
segmenter's own votes: with the rule they are lowered to the level at which a pixel's region is
kept, so [ruled votes > t - k] is the kept regions of [votes > t - k]. The rule's column gives
what `handseg evaluate MODEL SESSION` gives. --warm changes every frame as `--perturb warm` does
(red x1.15, blue x0.8), where a hand that breaks into small regions loses the most.
Needs the Python module (PYTHONPATH=build/release/python) and python3-opencv.
Usage: region-rule-variants.py MODEL SESSION... [--warm] [--least 5,10] [--below 2,4,8]
  e.g. PYTHONPATH=build/release/python python3 scripts/region-rule-variants.py realtime \\
       /tmp/handseg-captured/captured ../shared/data/cerd/pour_water_01 --warm"""

import argparse
import glob
import os
import re
import sys

import cv2
import numpy as np

try:
    import handseg
except ImportError:
    sys.exit("region-rule-variants.py: no handseg Python module; build it (HANDSEG_WITH_PYTHON=ON) "
             "and give PYTHONPATH=build/release/python")

INVALID, HAND = 0, 128  # the data set's masks: 0 not scored, 128 skin, 255 not skin


def focal_lengths(session):
    camera = os.path.join(session, "camera.yml")
    if not os.path.isfile(camera):
        sys.exit(f"{session}: no camera.yml; give sessions of a data set (docs/dataset.md)")
    fs = cv2.FileStorage(camera, cv2.FILE_STORAGE_READ)
    fx = fs.getNode("fx").real()
    fy = fs.getNode("fy").real() if not fs.getNode("fy").empty() else fx
    return fx, fy


def f1(pred, mask):
    """§4 (4.2) over the scored pixels; a frame without a hand scores 1 when nothing is marked."""
    scored, truth = mask != INVALID, mask == HAND
    marked = pred & scored
    if not truth.any():
        return 1.0 if not marked.any() else 0.0
    tp = np.count_nonzero(marked & truth)
    fp = np.count_nonzero(marked & ~truth)
    fn = np.count_nonzero(~marked & truth)
    return 2.0 * tp / (2 * tp + fp + fn)


def frames(session):
    for color_path in sorted(glob.glob(os.path.join(session, "frames", "*_color.*"))):
        stem = re.sub(r"_color\.[A-Za-z]+$", "", color_path)
        if os.path.exists(stem + "_mask.png"):
            yield color_path, stem + "_depth.png", stem + "_mask.png"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("model")
    parser.add_argument("sessions", nargs="+")
    parser.add_argument("--warm", action="store_true")
    parser.add_argument("--least", default="5,10", help="smaller least hands, cm²")
    parser.add_argument("--below", default="2,4,8", help="hysteresis levels, votes below t")
    args = parser.parse_args()
    try:
        model = handseg.load_model(args.model)
    except handseg.Error as error:
        sys.exit(f"region-rule-variants.py: {error}")
    segmenter = handseg.Segmenter(model)
    t = model.threshold
    least = [float(c) for c in args.least.split(",") if c]
    below = [int(k) for k in args.below.split(",") if k]
    columns = ["no rule", "the rule"] + [f"{c:g} cm²" for c in least] + [f"t - {k}" for k in below]
    print(f"{args.model}: threshold {t}{', warm light' if args.warm else ''}")
    print("| session | frames | " + " | ".join(columns) + " |")
    print("|---|---|" + "---|" * len(columns))
    for session in args.sessions:
        fx, fy = focal_lengths(session)
        scores = []
        for color_path, depth_path, mask_path in frames(session):
            color = cv2.imread(color_path, cv2.IMREAD_COLOR)
            if args.warm:
                gains = np.array([0.8, 1.0, 1.15])  # BGR
                color = np.clip(np.rint(color * gains), 0, 255).astype(np.uint8)
            depth = cv2.imread(depth_path, cv2.IMREAD_UNCHANGED)
            mask = cv2.imread(mask_path, cv2.IMREAD_GRAYSCALE)
            frame = handseg.Frame(color, depth, fx=fx, fy=fy, color_order="bgr")
            every = segmenter.votes(frame, min_hand_cm2=0)
            ruled = segmenter.votes(frame)  # the library's least hand
            hand = every > t
            row = [f1(hand, mask), f1(ruled > t, mask)]
            row += [f1(segmenter.votes(frame, min_hand_cm2=c) > t, mask) for c in least]
            row += [f1(hand & (ruled > t - k), mask) for k in below]
            scores.append(row)
        if not scores:
            sys.exit(f"{session}: no frame with a NAME_mask.png under frames/ to score")
        means = 100.0 * np.mean(scores, axis=0)
        name = os.path.basename(os.path.normpath(session))
        print(f"| {name} | {len(scores)} | " + " | ".join(f"{m:.1f} %" for m in means) + " |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Hand masks for the frames of Captured.oni (docs/default-model.md, "Hands at a keyboard"):
skin-colored pixels (YCrCb: Cr 138-178, Cb 80-128, Y > 60) inside two boxes around the typing
hands, opened 3x3 and closed 5x5; a band of 3 px on each side of every boundary is left out
(mask 0), the rest is non-skin (255). Made for the measurement: weaker than drawn masks.
Usage: captured-oni-masks.py SESSION   (writes SESSION/frames/NNNNNN_mask.png)"""

import glob
import os
import sys

import cv2
import numpy as np

# The boxes (x0, y0, x1, y1; x1 and y1 excluded) around the hands in the recording.
HAND_BOXES = [(115, 252, 218, 300), (145, 295, 245, 385)]


def mask_of(color):
    y, cr, cb = cv2.split(cv2.cvtColor(color, cv2.COLOR_BGR2YCrCb))
    skin = (cr >= 138) & (cr <= 178) & (cb >= 80) & (cb <= 128) & (y > 60)
    skin = skin.astype(np.uint8)
    boxes = np.zeros_like(skin)
    for x0, y0, x1, y1 in HAND_BOXES:
        boxes[y0:y1, x0:x1] = 1
    skin = (skin & boxes) * 255
    skin = cv2.morphologyEx(skin, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    skin = cv2.morphologyEx(skin, cv2.MORPH_CLOSE, np.ones((5, 5), np.uint8))
    k = np.ones((7, 7), np.uint8)
    band = cv2.dilate(skin, k) & ~cv2.erode(skin, k)
    mask = np.full(skin.shape, 255, np.uint8)
    mask[skin > 0] = 128
    mask[band > 0] = 0
    return mask


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: captured-oni-masks.py SESSION")
    frames = sorted(glob.glob(os.path.join(sys.argv[1], "frames", "*_color.png")))
    if not frames:
        sys.exit(sys.argv[1] + ": no frames/NNNNNN_color.png (docs/dataset.md)")
    for path in frames:
        color = cv2.imread(path)
        if color is None:
            sys.exit(path + ": not a readable image")
        out = path[: -len("_color.png")] + "_mask.png"
        temporary = out + ".tmp.png"
        cv2.imwrite(temporary, mask_of(color))
        os.replace(temporary, out)
    print(f"wrote {len(frames)} masks to {os.path.join(sys.argv[1], 'frames')}")


if __name__ == "__main__":
    main()

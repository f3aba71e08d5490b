#pragma once
// Regions of interest around the hand (§3.4): the thesis's two-step scheme on a labelled mask.
// At run time HandTracker (hand_tracker.hpp) puts the same scheme on the segmented hand.

#include <opencv2/core.hpp>

#include <optional>

namespace handseg {

enum class Handedness { Right, Left };

struct RoiParameters {
  double half_side_m = 0.1;  // the RoI is 0.2 m x 0.2 m: incircle radius 0.1 m
  Handedness hand = Handedness::Right;
};

struct Roi {
  cv::Rect rect;         // clipped to the image
  cv::Point2d centre;    // the hand's centroid estimate (column, row)
  double radius_px = 0;  // r = r_RoI f / mean skin depth
};

/// The thesis's RoI of a mask (128 = skin) with its depth: step 1 on every skin pixel, step 2 on
/// the skin pixels inside the rectangle from the image origin to centroid + r, step 3 the square
/// of side 2 r_2 moved up / left to take in the top-most and left-most skin pixel. For a left
/// hand the scheme is mirrored. No skin pixel with valid depth: no RoI.
std::optional<Roi> roi_from_mask(const cv::Mat& mask, const cv::Mat& depth, double focal_length,
                                 const RoiParameters& parameters = {});

}  // namespace handseg

#pragma once
// Regions of interest around the hand (§3.4): from a labelled mask by the thesis's
// two-step scheme, or at run time from a hand position.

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

/// A run-time RoI: the square of side 2 r around a hand position (pixel and depth in mm),
/// r = half_side f / depth, clipped to an image of `size`.
Roi roi_around(const cv::Point2d& pixel, double depth_mm, double focal_length, const cv::Size& size,
               double half_side_m = 0.1);

}  // namespace handseg

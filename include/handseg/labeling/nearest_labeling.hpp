#pragma once
// Ground truth where the hand is the object nearest the camera (people facing the camera,
// gesture recordings), for sessions without a reference frame. Weaker labels than §3.1's: they
// assume nothing else is as near, and the cut at the wrist is a metric radius (docs/labeling.md).

#include <opencv2/core.hpp>

#include "handseg/core/frame.hpp"
#include "handseg/labeling/reference_labeling.hpp"

namespace handseg {

struct NearestLabelingParameters {
  double band_mm = 100.0;         // hand candidates: valid depth within this of the nearest depth
  double seed_band_mm = 30.0;     // the hand's centre: the mean 3-D point of the pixels this near
  double radius_m = 0.11;         // ... and candidates within this 3-D distance of it
  std::uint16_t invalid_mm = 10;  // tau_inv (§3.1.1)
  int median_px = 5;              // the nearest depth is taken on a median-filtered depth (speckle)
};

/// Labels a frame from its depth alone: the nearest depth D0 of the median-filtered depth; the
/// hand's centre c, the mean 3-D point of the pixels within seed_band_mm of D0; candidates, the
/// valid pixels no deeper than D0 + band_mm and within radius_m of c; the hand, the 8-connected
/// blob of candidates holding most of the seed pixels. The mask is 0 where the depth is invalid,
/// 128 hand, 255 elsewhere. Needs the camera's focal length (for the 3-D points).
LabelingResult label_nearest(const cv::Mat& depth, const Intrinsics& camera,
                             const NearestLabelingParameters& parameters = {});

}  // namespace handseg

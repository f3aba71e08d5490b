#pragma once
// Ground truth from a reference frame without the hand (§3.1, (3.1)-(3.8), Tab. 3.1;
// docs/labeling.md).

#include <opencv2/core.hpp>

#include <cstdint>

namespace handseg {

struct LabelingParameters {
  double difference_mm = 9.9;          // tau: a pixel this much in front of the reference is hand
  std::uint16_t invalid_mm = 10;       // tau_inv
  double min_blob_area_px = 50.0;      // A_min
  double max_blob_distance_px = 50.0;  // d_min, between a blob's contour and the hand's
};

struct LabelingResult {
  cv::Mat mask;                    // 0 invalid, 128 hand, 255 elsewhere (3.8)
  int blobs = 0;                   // connected components in front of the reference
  int kept = 0;                    // blobs kept as hand
  bool nearest_is_largest = true;  // the blob chosen by inverse-depth area is also the largest
  double hand_area_px = 0.0;
};

/// Labels a frame against its session's reference depth: Delta = D_ref - D_frame; invalid where
/// either depth is invalid; hand candidates where Delta >= tau; of their 8-connected blobs the one
/// with the largest inverse-depth area sum(1 / D_frame) is the hand, and every blob of at least
/// A_min pixels within d_min of it joins it.
LabelingResult label_from_reference(const cv::Mat& reference_depth, const cv::Mat& frame_depth,
                                    const LabelingParameters& parameters = {});

}  // namespace handseg

#pragma once
// The §3.4 RoI of a set of hand pixels, however the caller's mask encodes them: a labelled mask
// (128 = skin) and a segmentation's region (non-zero = hand) go through the same scheme.

#include <opencv2/core.hpp>

#include <optional>

#include "handseg/segment/roi.hpp"

namespace handseg::detail {

/// `hand` (CV_8U, non-zero = hand) covers the part of `depth` (CV_16U) that starts at `offset`;
/// only its pixels with valid depth count.
std::optional<Roi> roi_from_hand_pixels(const cv::Mat& hand, cv::Point offset, const cv::Mat& depth,
                                        double focal_length, const RoiParameters& parameters);

}  // namespace handseg::detail

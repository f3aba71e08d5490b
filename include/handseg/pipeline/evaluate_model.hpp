#pragma once
// Scoring a model on data-set sessions: votes of every image against its mask, for every
// threshold, on the entire image or inside each image's RoI, with and without the post-filter.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/log.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/pipeline/frame_changes.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg {

/// Which ground truth a session's frames use: "mask" (`_mask.png`) or "label" (`_label.png`).
cv::Mat read_ground_truth(const Session& session, const std::string& id,
                          const std::string& ground_truth);

struct EvaluationOptions {
  bool roi = false;          // score inside each image's RoI (from its ground truth, §3.4)
  bool post_filter = false;  // also score the post-filtered votes
  std::string ground_truth = "mask";
  std::size_t max_images = 0;  // 0: every image
  // Every frame changed so before it is segmented (a robustness report); the ground truth stays.
  std::optional<Perturbation> perturbation;
  double no_depth_anchor_cm2 = kNoDepthAnchorCm2;  // SegmentRequest::no_depth_anchor_cm2
};

struct Evaluation {
  ThresholdSweep plain;
  ThresholdSweep filtered;  // empty unless post_filter
};

/// Called for each image with its frame, ground truth, votes and (when asked) filtered votes.
using ImageCallback =
    std::function<void(const Session&, const std::string& id, const Frame&, const cv::Mat& truth,
                       const cv::Mat& votes, const cv::Mat& filtered)>;

Evaluation evaluate_model(const Segmenter& segmenter, const std::vector<Session>& sessions,
                          const EvaluationOptions& options, const ProgressCallback& progress = {},
                          const ImageCallback& each_image = {});

}  // namespace handseg

#pragma once
// Scoring a model on data-set sessions: votes of every image against its mask, for every
// threshold, on the entire image or inside each image's RoI, with and without the post-filter.

#include <cstdint>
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

/// Which ground truth of a session's frames a training or an evaluation reads.
enum class GroundTruth : std::uint8_t {
  Mask,   // `_mask.png`: masks drawn or generated (docs/dataset.md)
  Label,  // `_label.png`: the labels `handseg label` made (docs/labeling.md)
};
/// "mask" or "label" (`--ground-truth`), and the other way round; an error naming the names.
GroundTruth ground_truth_named(const std::string& name);
std::string ground_truth_name(GroundTruth ground_truth);

/// A frame's ground truth of that kind.
cv::Mat read_ground_truth(const Session& session, const std::string& id, GroundTruth ground_truth);

struct EvaluationOptions {
  bool roi = false;          // score inside each image's RoI (from its ground truth, §3.4)
  bool post_filter = false;  // also score the post-filtered votes
  GroundTruth ground_truth = GroundTruth::Mask;
  std::size_t max_images = 0;  // 0: every image
  // Every frame changed so before it is segmented (a robustness report); the ground truth stays.
  std::optional<Perturbation> perturbation;
  double no_depth_anchor_cm2 = kNoDepthAnchorCm2;  // SegmentRequest::no_depth_anchor_cm2
  double min_hand_cm2 = kMinHandCm2;               // SegmentRequest::min_hand_cm2
  bool correct_registration = true;                // SegmentRequest::correct_registration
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

#pragma once
// Segmenter: frame (optionally with a RoI) -> votes map (CV_8U, 0..T) -> mask, with the optional
// post-filter (SPEC §3-§5, §8). const and thread-safe; pass a Workspace to reuse buffers.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/model.hpp"
#include "handseg/segment/joint_bilateral_filter.hpp"

namespace handseg {

class Segmenter {
 public:
  /// Buffers one caller reuses from frame to frame (one per thread).
  struct Workspace {
    PreparedFrame prepared;
  };

  explicit Segmenter(Model model, int threads = 0)
      : model_(std::move(model)), threads_(threads), features_(model_.features.hand_features()) {
    descriptors_ = features_.descriptors(model_.selected);
    planes_ = features_.planes_needed(model_.selected);
    uses_depth_ = model_.uses_depth();
    if (model_.forest.tree_count() == 0) detail::fail("segmenter: the model has no trees");
    if (model_.forest.feature_count() != model_.selected.size())
      detail::fail("segmenter: the model's forest and feature selection disagree");
  }

  const Model& model() const { return model_; }
  int trees() const { return static_cast<int>(model_.forest.tree_count()); }

  /// Votes of every pixel of the frame, or of the RoI only (0 outside). Pixels with invalid
  /// depth get 0 votes when the model uses depth features (§3.3.1).
  cv::Mat votes(const Frame& frame, const std::optional<cv::Rect>& roi = std::nullopt) const {
    Workspace w;
    return votes(frame, w, roi);
  }

  cv::Mat votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt,
                const std::string& what = "frame") const {
    features_.prepare(frame, planes_, w.prepared, threads_, what);
    const cv::Rect full(0, 0, frame.cols(), frame.rows());
    const cv::Rect area = roi ? (*roi & full) : full;
    cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
    const PreparedFrame& prepared = w.prepared;
    parallel_for(static_cast<std::size_t>(area.height), threads_, [&](std::size_t row) {
      const int y = area.y + static_cast<int>(row);
      std::vector<int> columns;
      columns.reserve(static_cast<std::size_t>(area.width));
      const std::uint16_t* depth = frame.depth.ptr<std::uint16_t>(y);
      for (int x = area.x; x < area.x + area.width; ++x)
        if (!uses_depth_ || is_valid_depth(depth[x])) columns.push_back(x);
      std::vector<std::uint8_t> row_votes(columns.size(), 0);
      model_.forest.walk_lockstep(columns.size(), row_votes.data(), [&](std::size_t i, std::uint16_t f) {
        return evaluate(prepared, descriptors_[f], columns[i], y);
      });
      std::uint8_t* o = out.ptr<std::uint8_t>(y);
      for (std::size_t i = 0; i < columns.size(); ++i) o[columns[i]] = row_votes[i];
    });
    return out;
  }

  /// The post-filtered votes (ceil of the filtered value, CV_8U), guided by the frame's CIELAB.
  cv::Mat filtered(const Frame& frame, const cv::Mat& votes, const std::optional<cv::Rect>& roi = std::nullopt,
                   const PostFilterParameters& p = {}) const {
    PreparedFrame lab;
    PlaneMask planes;
    planes.set(plane::lab);
    features_.prepare(frame, planes, lab, threads_);
    return joint_bilateral_filter(votes, {lab.planes[plane::lab], lab.planes[plane::lab + 1], lab.planes[plane::lab + 2]},
                                  p, roi ? *roi : cv::Rect(), threads_);
  }

  /// The mask of [votes > threshold]: 255 skin, 0 elsewhere. A negative threshold takes the
  /// model's chosen one (an error when it has none).
  cv::Mat mask(const cv::Mat& votes, int threshold = -1, bool filtered = false) const {
    if (threshold < 0) threshold = filtered ? model_.filtered_skin_threshold : model_.skin_threshold;
    if (threshold < 0)
      detail::fail("segmenter: the model has no chosen ", filtered ? "post-filter " : "", "threshold; give one");
    return votes > threshold;
  }

 private:
  Model model_;
  int threads_;
  HandFeatures features_;
  std::vector<FeatureDescriptor> descriptors_;
  PlaneMask planes_;
  bool uses_depth_ = false;
};

}  // namespace handseg

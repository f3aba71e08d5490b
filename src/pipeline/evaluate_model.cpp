// Scoring a model on data-set sessions.

#include "handseg/pipeline/evaluate_model.hpp"

#include <future>

#include "handseg/core/random.hpp"
#include "handseg/segment/roi.hpp"

namespace handseg {

GroundTruth ground_truth_named(const std::string& name) {
  if (name == "mask") return GroundTruth::Mask;
  if (name == "label") return GroundTruth::Label;
  detail::fail("ground truth '", name, "' is unknown (use mask or label)");
}

std::string ground_truth_name(GroundTruth ground_truth) {
  return ground_truth == GroundTruth::Label ? "label" : "mask";
}

cv::Mat read_ground_truth(const Session& session, const std::string& id, GroundTruth ground_truth) {
  return ground_truth == GroundTruth::Label ? session.read_label(id) : session.read_mask(id);
}

Evaluation evaluate_model(const Segmenter& segmenter, const std::vector<Session>& sessions,
                          const EvaluationOptions& options, const ProgressCallback& progress,
                          const ImageCallback& each_image) {
  std::vector<std::pair<const Session*, std::string>> images;
  for (const auto& s : sessions)
    for (const auto& id : s.frames) images.emplace_back(&s, id);
  if (options.max_images > 0 && images.size() > options.max_images) {
    std::vector<std::pair<const Session*, std::string>> spread;  // evenly over the sessions
    for (std::size_t i = 0; i < options.max_images; ++i)
      spread.push_back(images[i * images.size() / options.max_images]);
    images.swap(spread);
  }
  if (images.empty()) detail::fail("evaluation: no images");
  Evaluation e;
  e.plain.trees = e.filtered.trees = segmenter.trees();
  Segmenter::Workspace workspace;
  // The next image is read and decoded while this one is segmented (decoding is serial, the
  // segmenter parallel), in the same order, so the result is the same.
  auto read = [&](std::size_t i) {
    const Session& s = *images[i].first;
    Frame frame = s.read_frame(images[i].second);
    if (options.perturbation) perturb(frame, *options.perturbation, derive_seed(1, i));
    return std::make_pair(std::move(frame),
                          read_ground_truth(s, images[i].second, options.ground_truth));
  };
  std::future<std::pair<Frame, cv::Mat>> next = std::async(std::launch::async, read, 0);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Session& s = *images[i].first;
    const std::string& id = images[i].second;
    auto [frame, truth] = next.get();
    if (i + 1 < images.size()) next = std::async(std::launch::async, read, i + 1);
    if (truth.size() != frame.color.size())
      detail::fail(s.mask(id).string(), ": the ground truth's size differs from the frame's");
    std::optional<cv::Rect> area;
    if (options.roi) {
      const auto roi = roi_from_mask(truth, frame.depth, frame.intrinsics.fx);
      area = roi ? roi->rect : cv::Rect(0, 0, 0, 0);  // no hand: nothing to score
    }
    SegmentRequest request(SegmentOutput::votes, area);
    request.name = s.color(id).string();
    request.no_depth_anchor_cm2 = options.no_depth_anchor_cm2;
    request.min_hand_cm2 = options.min_hand_cm2;
    request.correct_registration = options.correct_registration;
    const cv::Mat votes = segmenter.segment(frame, workspace, request);
    const cv::Rect scored = area ? *area : cv::Rect();
    const bool empty_area = area && area->area() == 0;
    VoteHistogram h = empty_area
                          ? VoteHistogram{std::vector<std::uint64_t>(
                                              static_cast<std::size_t>(segmenter.trees()) + 1, 0),
                                          std::vector<std::uint64_t>(
                                              static_cast<std::size_t>(segmenter.trees()) + 1, 0),
                                          ""}
                          : count_votes(votes, truth, segmenter.trees(), scored);
    h.name = s.name + "/" + id;
    e.plain.images.push_back(h);
    cv::Mat filtered;
    if (options.post_filter) {
      filtered = segmenter.post_filtered(frame, workspace, votes, area);
      VoteHistogram hf = empty_area ? h : count_votes(filtered, truth, segmenter.trees(), scored);
      hf.name = h.name;
      e.filtered.images.push_back(hf);
    }
    if (each_image) each_image(s, id, frame, truth, votes, filtered);
    if (progress) progress(i + 1, images.size(), "images scored");
  }
  return e;
}

}  // namespace handseg

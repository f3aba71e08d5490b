// HandTracker: the RoI of the previous frame's hand, grown so that a moving hand stays inside.

#include "handseg/segment/hand_tracker.hpp"

#include <opencv2/imgproc.hpp>

#include "handseg/io/dataset.hpp"

namespace handseg {

std::optional<Roi> hand_roi(const cv::Mat& mask, const cv::Mat& depth, double focal_length) {
  if (mask.empty() || mask.type() != CV_8UC1)
    detail::fail("hand RoI: the mask must be a non-empty CV_8U image");
  // Regions are labelled inside the box of the mask's hand pixels only: a tracked frame's mask
  // is zero outside its area, and labelling the whole frame was most of this function's time.
  const cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return std::nullopt;
  // Only the largest region, the arm and hand: §3.4 starts at the lowest skin row and ends at
  // the skin pixel farthest from it, so one false positive on a skin-colored object far from
  // the hand would pull the RoI onto that object.
  cv::Mat labels, stats, centroids;
  const int regions = cv::connectedComponentsWithStats(mask(box), labels, stats, centroids, 8, CV_32S);
  int largest = 1;
  for (int i = 2; i < regions; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = i;
  cv::Mat coded(mask.size(), CV_8U, cv::Scalar(mask_value::non_skin));
  coded(box).setTo(mask_value::skin, labels == largest);
  return roi_from_mask(coded, depth, focal_length);
}

HandTracker::HandTracker(std::shared_ptr<const Segmenter> segmenter, HandTrackerOptions options)
    : segmenter_(std::move(segmenter)), options_(options) {
  if (!segmenter_) detail::fail("hand tracker: no segmenter");
  const Model& model = segmenter_->model();
  threshold_ = options_.threshold >= 0 ? options_.threshold
                                       : (options_.post_filter ? model.filtered_skin_threshold : model.skin_threshold);
  if (threshold_ < 0)
    detail::fail("hand tracker: the model has no chosen ", options_.post_filter ? "post-filter " : "",
                 "threshold; give one");
}

void HandTracker::reset() {
  previous_hand_.reset();
  frames_ = 0;
}

TrackedFrame HandTracker::track(const Frame& frame, const std::string& what) {
  TrackedFrame out;
  // The whole frame every `full_every` frames, so a hand that left the RoI is found again.
  const bool whole = !options_.track_roi || frame.color.size() != previous_size_ ||
                     (options_.full_every > 0 && frames_ % options_.full_every == 0);
  if (!whole && previous_hand_) {
    const cv::Rect r = previous_hand_->rect;
    const int grow_x = r.width / 4, grow_y = r.height / 4;
    out.area = cv::Rect(r.x - grow_x, r.y - grow_y, r.width + 2 * grow_x, r.height + 2 * grow_y) &
               cv::Rect(0, 0, frame.cols(), frame.rows());
  }
  if (!options_.votes && !options_.post_filter) {
    out.mask = segmenter_->mask(frame, workspace_, out.area, threshold_, what);
  } else {
    out.votes = segmenter_->votes(frame, workspace_, out.area, what);
    if (options_.post_filter) out.votes = segmenter_->filtered(frame, out.votes, out.area);
    out.mask = out.votes > threshold_;
  }
  out.hand = hand_roi(out.mask, frame.depth, frame.intrinsics.fx);
  previous_hand_ = out.hand;
  previous_size_ = frame.color.size();
  ++frames_;
  return out;
}

}  // namespace handseg

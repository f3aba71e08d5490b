// HandTracker: the RoI of the previous frame's hand, grown so that a moving hand stays inside.

#include "handseg/segment/hand_tracker.hpp"

#include <opencv2/imgproc.hpp>

#include "segment/hand_pixel_roi.hpp"

namespace handseg {

std::optional<Roi> hand_roi(const cv::Mat& mask, const cv::Mat& depth, double focal_length,
                            double* area_cm2) {
  if (area_cm2) *area_cm2 = 0;
  if (mask.empty() || mask.type() != CV_8UC1)
    detail::fail("hand RoI: the mask must be a non-empty CV_8U image");
  if (depth.type() != CV_16UC1 || depth.size() != mask.size())
    detail::fail("hand RoI: the depth must be a CV_16U image of the mask's size");
  // Regions are labelled inside the box of the mask's hand pixels only: a tracked frame's mask
  // is zero outside its area, and labelling the whole frame was most of this function's time.
  const cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return std::nullopt;
  // Only the largest region, the arm and hand: §3.4 starts at the lowest skin row and ends at
  // the skin pixel farthest from it, so one false positive on a skin-colored object far from
  // the hand would pull the RoI onto that object.
  cv::Mat labels, stats, centroids;
  const int regions =
      cv::connectedComponentsWithStats(mask(box), labels, stats, centroids, 8, CV_32S);
  int largest = 1;
  for (int i = 2; i < regions; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = i;
  const cv::Mat region = labels == largest;
  std::optional<Roi> roi = detail::roi_from_hand_pixels(region, box.tl(), depth, focal_length, {});
  if (roi && area_cm2) {
    // A pixel at depth z covers (z / f)^2 of the surface facing the camera.
    const cv::Mat valid = region & (depth(box) > kInvalidDepthMm);
    const double z_mm = cv::mean(depth(box), valid)[0];
    const double pixel_mm = z_mm / focal_length;
    *area_cm2 = stats.at<int>(largest, cv::CC_STAT_AREA) * pixel_mm * pixel_mm / 100.0;
  }
  return roi;
}

HandTracker::HandTracker(std::shared_ptr<const Segmenter> segmenter, HandTrackerOptions options)
    : segmenter_(std::move(segmenter)), options_(options) {
  if (!segmenter_) detail::fail("hand tracker: no segmenter");
  // The segmenter's resolver: a given threshold is checked against the model's trees too.
  threshold_ = segmenter_->chosen_threshold(options_.threshold, options_.post_filter);
  if (!is_valid_no_depth_anchor(options_.no_depth_anchor_cm2))
    detail::fail("hand tracker: the no-depth anchor is ", options_.no_depth_anchor_cm2,
                 " cm2; give 0 or more");
}

void HandTracker::reset() {
  previous_hand_.reset();
  frames_ = 0;
  unconfident_ = 0;
}

TrackedFrame HandTracker::track(const Frame& frame, const std::string& what) {
  TrackedFrame out;
  // The whole frame every `full_every` frames, so a hand that left the RoI is found again.
  // The whole frame too when the RoI has held no confident hand for `lost_after` frames.
  const bool whole = !options_.track_roi || frame.color.size() != previous_size_ ||
                     (options_.full_every > 0 && frames_ % options_.full_every == 0) ||
                     (options_.lost_after > 0 && unconfident_ >= options_.lost_after);
  if (!whole && previous_hand_) {
    const cv::Rect r = previous_hand_->rect;
    const int grow_x = r.width / 4, grow_y = r.height / 4;
    out.area = cv::Rect(r.x - grow_x, r.y - grow_y, r.width + 2 * grow_x, r.height + 2 * grow_y) &
               cv::Rect(0, 0, frame.cols(), frame.rows());
  }
  SegmentRequest request(SegmentOutput::mask, out.area);
  request.threshold = threshold_;
  request.exact = options_.exact;
  request.coarse.exit_risk = options_.exit_risk;
  request.no_depth_anchor_cm2 = options_.no_depth_anchor_cm2;
  request.min_hand_cm2 = options_.min_hand_cm2;
  request.name = what;
  if (!options_.votes && !options_.post_filter) {
    out.mask = segmenter_->segment(frame, workspace_, request);
  } else {
    request.output = options_.post_filter ? SegmentOutput::filtered_votes : SegmentOutput::votes;
    out.votes = segmenter_->segment(frame, workspace_, request);
    out.mask = out.votes > threshold_;
  }
  out.hand = hand_roi(out.mask, frame.depth, frame.intrinsics.fx, &out.hand_cm2);
  out.confident = out.hand && out.hand_cm2 >= options_.min_hand_cm2;
  const cv::Mat depth_area = out.area ? frame.depth(*out.area) : frame.depth;
  out.valid_depth = depth_area.empty() ? 0.0
                                       : cv::countNonZero(depth_area > kInvalidDepthMm) /
                                             static_cast<double>(depth_area.total());
  out.depth_missing = out.valid_depth < options_.min_valid_depth;
  if (out.confident) {
    previous_hand_ = out.hand;
    unconfident_ = 0;
  } else if (!out.area) {
    previous_hand_.reset();  // nothing worth following: the next frame is searched whole too
    unconfident_ = 0;
  } else {
    ++unconfident_;  // the hand may be hidden for a moment: the same RoI, until it is lost
  }
  previous_size_ = frame.color.size();
  ++frames_;
  return out;
}

}  // namespace handseg

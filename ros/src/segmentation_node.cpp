// SegmentationNode: sensor_msgs in, handseg::HandTracker, sensor_msgs out.

#include "segmentation_node.hpp"

#include <sensor_msgs/RegionOfInterest.h>
#include <sensor_msgs/image_encodings.h>

#include <cstring>

#include "handseg/core/frame_buffers.hpp"
#include "handseg/features/depth_registration.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"
#include "image_message.hpp"

namespace handseg::ros1 {
namespace {

ImageFields fields_of(const sensor_msgs::Image& m) {
  ImageFields f;
  f.width = m.width;
  f.height = m.height;
  f.step = m.step;
  f.encoding = m.encoding;
  f.is_bigendian = m.is_bigendian != 0;
  f.data = m.data.data();
  f.size = m.data.size();
  return f;
}

// A mono8 image message of a CV_8U Mat, with the color image's header (stamp and frame).
sensor_msgs::Image mono8(const cv::Mat& mat, const std_msgs::Header& header) {
  sensor_msgs::Image out;
  out.header = header;
  out.height = static_cast<std::uint32_t>(mat.rows);
  out.width = static_cast<std::uint32_t>(mat.cols);
  out.encoding = sensor_msgs::image_encodings::MONO8;
  out.is_bigendian = false;
  out.step = static_cast<std::uint32_t>(mat.cols);
  out.data.resize(static_cast<std::size_t>(mat.rows) * mat.cols);
  for (int y = 0; y < mat.rows; ++y)
    std::memcpy(&out.data[static_cast<std::size_t>(y) * mat.cols], mat.ptr(y), mat.cols);
  return out;
}

}  // namespace

SegmentationNode::SegmentationNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  std::string model_path;
  private_nh.param<std::string>("model", model_path, "");
  HandTrackerOptions options;
  int threshold = -1;  // -1: the model's chosen one
  private_nh.param("threshold", threshold, -1);
  if (threshold >= 0) options.threshold = threshold;
  private_nh.param("post_filter", options.post_filter, false);
  private_nh.param("track_roi", options.track_roi, true);
  private_nh.param("full_every", options.full_every, 15);
  private_nh.param("lost_after", options.lost_after, 1);
  private_nh.param("min_hand_cm2", options.min_hand_cm2, 15.0);
  private_nh.param("no_depth_anchor_cm2", options.no_depth_anchor_cm2, kNoDepthAnchorCm2);
  // Without ~votes the node finds the mask alone, coarse to fine (faster), or with ~exact by
  // every pixel's early exit (the mask of the votes).
  private_nh.param("publish_votes", options.votes, true);
  private_nh.param("exact", options.exact, false);
  private_nh.param("exit_risk", options.exit_risk, CoarseToFine().exit_risk);
  int threads = 0;
  private_nh.param("threads", threads, 0);
  int queue = 5;
  private_nh.param("queue_size", queue, 5);
  Model model = model_path.empty() ? load_default_model() : load_model(model_path);
  const std::size_t trees = model.forest.tree_count();
  tracker_ = std::make_unique<HandTracker>(
      std::make_shared<const Segmenter>(std::move(model), threads), options);
  ROS_INFO("handseg: %s, %zu trees, threshold %d",
           model_path.empty() ? default_model_path().c_str() : model_path.c_str(), trees,
           tracker_->threshold());
  // The first frame's one-off work now, at the camera's expected size, not on the first frame.
  int warm_width = 640, warm_height = 480;
  private_nh.param("warm_up_width", warm_width, 640);
  private_nh.param("warm_up_height", warm_height, 480);
  if (warm_width > 0 && warm_height > 0) tracker_->warm_up(cv::Size(warm_width, warm_height));

  // Outputs in the node's own namespace (/handseg/mask, ...); inputs as remapped.
  mask_ = private_nh.advertise<sensor_msgs::Image>("mask", 2);
  if (options.votes) votes_ = private_nh.advertise<sensor_msgs::Image>("votes", 2);
  roi_ = private_nh.advertise<sensor_msgs::RegionOfInterest>("roi", 2);
  color_.subscribe(nh, "color", static_cast<std::uint32_t>(queue));
  depth_.subscribe(nh, "depth", static_cast<std::uint32_t>(queue));
  info_.subscribe(nh, "camera_info", static_cast<std::uint32_t>(queue));
  sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(
      Policy(static_cast<std::uint32_t>(queue)), color_, depth_, info_);
  sync_->registerCallback(&SegmentationNode::on_frame, this);
}

void SegmentationNode::on_frame(const sensor_msgs::ImageConstPtr& color,
                                const sensor_msgs::ImageConstPtr& depth,
                                const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    double k[9];
    for (int i = 0; i < 9; ++i) k[i] = info->K[static_cast<std::size_t>(i)];
    const Frame frame = frame_of_messages(fields_of(*color), fields_of(*depth), k,
                                          tracker_->segmenter().model().uses_depth());
    const TrackedFrame tracked =
        tracker_->track(frame, "frame " + std::to_string(color->header.seq));
    mask_.publish(mono8(tracked.mask, color->header));
    if (!tracked.votes.empty()) votes_.publish(mono8(tracked.votes, color->header));
    sensor_msgs::RegionOfInterest roi;
    if (tracked.hand) {  // an empty RoI (all zero) when no hand was found
      roi.x_offset = static_cast<std::uint32_t>(tracked.hand->rect.x);
      roi.y_offset = static_cast<std::uint32_t>(tracked.hand->rect.y);
      roi.width = static_cast<std::uint32_t>(tracked.hand->rect.width);
      roi.height = static_cast<std::uint32_t>(tracked.hand->rect.height);
    }
    roi_.publish(roi);
    if (frames_++ % 30 == 0) {  // the camera's registration, on the first frame and every 30th
      const cv::Point moved = tracker_->segmenter().registration_shift(frame);
      if (moved != cv::Point(0, 0))
        ROS_WARN("handseg: %s", describe_registration_shift(moved).c_str());
    }
    if (tracked.depth_missing)
      ROS_WARN_THROTTLE(
          5.0,
          "handseg: %.0f %% of the %s has no depth (too close to the camera? sunlight?): "
          "a model that reads depth sees no hand there",
          100 * (1 - tracked.valid_depth), tracked.area ? "RoI" : "frame");
  } catch (const std::exception& e) {  // no exception leaves a callback: the frame is skipped
    ROS_ERROR_THROTTLE(1.0, "handseg: %s", e.what());
  }
}

}  // namespace handseg::ros1

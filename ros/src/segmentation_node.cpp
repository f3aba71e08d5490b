// SegmentationNode: sensor_msgs in, handseg::HandTracker, sensor_msgs out.

#include "segmentation_node.hpp"

#include <sensor_msgs/RegionOfInterest.h>
#include <sensor_msgs/image_encodings.h>

#include <cstring>

#include "handseg/core/frame_buffers.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::ros1 {
namespace {

void check_layout(const sensor_msgs::Image& image, const char* topic) {
  if (image.is_bigendian && image.encoding != "bgr8" && image.encoding != "rgb8" && image.encoding != "bgra8" &&
      image.encoding != "rgba8")
    throw Error(std::string(topic) + ": big-endian " + image.encoding + " depth is not supported");
  if (image.step == 0 && image.width > 0)
    throw Error(std::string(topic) + ": the image's step is 0 (bytes from one row to the next; at least width * bytes per pixel)");
  if (image.data.size() < static_cast<std::size_t>(image.step) * image.height)
    throw Error(std::string(topic) + ": the image holds " + std::to_string(image.data.size()) + " bytes, less than " +
                std::to_string(image.height) + " rows of " + std::to_string(image.step));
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
  for (int y = 0; y < mat.rows; ++y) std::memcpy(&out.data[static_cast<std::size_t>(y) * mat.cols], mat.ptr(y), mat.cols);
  return out;
}

}  // namespace

SegmentationNode::SegmentationNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  std::string model_path;
  private_nh.param<std::string>("model", model_path, "");
  HandTrackerOptions options;
  private_nh.param("threshold", options.threshold, -1);
  private_nh.param("post_filter", options.post_filter, false);
  private_nh.param("track_roi", options.track_roi, true);
  private_nh.param("full_every", options.full_every, 15);
  private_nh.param("lost_after", options.lost_after, 1);
  private_nh.param("min_hand_cm2", options.min_hand_cm2, 15.0);
  // Without ~votes the node segments by the segmenter's exact early exit: the same mask, faster.
  private_nh.param("publish_votes", options.votes, true);
  int threads = 0;
  private_nh.param("threads", threads, 0);
  int queue = 5;
  private_nh.param("queue_size", queue, 5);
  Model model = model_path.empty() ? load_default_model() : load_model(model_path);
  ROS_INFO("handseg: %s, %zu trees, threshold %d", model_path.empty() ? default_model_path().c_str() : model_path.c_str(),
           model.forest.tree_count(), options.threshold >= 0 ? options.threshold : model.skin_threshold);
  tracker_ = std::make_unique<HandTracker>(std::make_shared<const Segmenter>(std::move(model), threads), options);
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
  sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(Policy(static_cast<std::uint32_t>(queue)), color_,
                                                                   depth_, info_);
  sync_->registerCallback(&SegmentationNode::on_frame, this);
}

void SegmentationNode::on_frame(const sensor_msgs::ImageConstPtr& color, const sensor_msgs::ImageConstPtr& depth,
                                const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    check_layout(*color, "color");
    check_layout(*depth, "depth");
    ColorBuffer c;
    c.data = color->data.data();
    c.width = static_cast<int>(color->width);
    c.height = static_cast<int>(color->height);
    c.stride_bytes = color->step;
    c.format = color_format_of_encoding(color->encoding, "color");
    c.size_bytes = color->data.size();
    DepthBuffer d;
    d.data = depth->data.data();
    d.width = static_cast<int>(depth->width);
    d.height = static_cast<int>(depth->height);
    d.stride_bytes = depth->step;
    d.format = depth_format_of_encoding(depth->encoding, "depth");
    d.registered_to_color = true;  // the topics must be registered (docs/ros.md)
    d.size_bytes = depth->data.size();
    Intrinsics k;                   // K = [fx 0 cx; 0 fy cy; 0 0 1]
    k.fx = info->K[0];
    k.fy = info->K[4];
    k.cx = info->K[2];
    k.cy = info->K[5];
    if (!k.has_focal_length() && tracker_->segmenter().model().uses_depth())
      throw Error("camera_info: K gives no focal length (fx " + std::to_string(k.fx) + ", fy " + std::to_string(k.fy) +
                  "), and the model's depth features need it: publish the camera's calibration in camera_info K");
    const Frame frame = frame_from_buffers(c, d, k, "color + depth");
    const TrackedFrame tracked = tracker_->track(frame, "frame " + std::to_string(color->header.seq));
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
    if (tracked.depth_missing)
      ROS_WARN_THROTTLE(5.0, "handseg: %.0f %% of the %s has no depth (too close to the camera? sunlight?): "
                        "a model that reads depth sees no hand there", 100 * (1 - tracked.valid_depth),
                        tracked.area ? "RoI" : "frame");
  } catch (const std::exception& e) {  // no exception leaves a callback: the frame is skipped
    ROS_ERROR_THROTTLE(1.0, "handseg: %s", e.what());
  }
}

}  // namespace handseg::ros1

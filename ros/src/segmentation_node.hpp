#pragma once
// The ROS 1 glue of the handseg node: parameters, the synchronised subscriptions and the
// publishers around handseg::HandTracker, which holds the logic (docs/ros.md). Used by the
// node (node_main.cpp) and the nodelet (nodelet.cpp).

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <cstdint>
#include <memory>

#include "handseg/segment/hand_tracker.hpp"

namespace handseg::ros1 {

class SegmentationNode {
 public:
  /// Reads the parameters from `private_nh`, loads the model, subscribes to color, depth and
  /// camera_info on `nh` and advertises mask, votes and roi on `private_nh`.
  SegmentationNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Policy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image,
                                                      sensor_msgs::CameraInfo>;
  void on_frame(const sensor_msgs::ImageConstPtr& color, const sensor_msgs::ImageConstPtr& depth,
                const sensor_msgs::CameraInfoConstPtr& info);

  std::unique_ptr<HandTracker> tracker_;
  std::uint64_t frames_ = 0;  // frames received, for the registration's note every 30th
  message_filters::Subscriber<sensor_msgs::Image> color_;
  message_filters::Subscriber<sensor_msgs::Image> depth_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher mask_, votes_, roi_;
};

}  // namespace handseg::ros1

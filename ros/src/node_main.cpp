// handseg_node: segments the hand in a registered RGB-D stream (docs/ros.md).

#include <ros/ros.h>

#include "segmentation_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "handseg");
  try {
    handseg::ros1::SegmentationNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const handseg::Error& e) {
    ROS_FATAL("handseg: %s", e.what());
    return 1;
  }
  return 0;
}

// Publishes RGB-D frames to a running handseg_node and checks that every mask, votes image and
// RoI it publishes equals what the library's HandTracker gives for the same frames: real
// Kinect frames from ../shared/data/ntu where they are, generated scenes otherwise; malformed
// messages before them (step 0, short data, K all zeros) are skipped without a mask or a crash. Run
// by run_node_test.sh, which starts a ROS master and the node.

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/RegionOfInterest.h>

#include <opencv2/imgproc.hpp>

#include <cstring>
#include <filesystem>
#include <map>

#include "handseg/io/default_model.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/segment/hand_tracker.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {
namespace {

std::vector<Frame> frames_to_publish(std::string& source) {
  std::vector<Frame> frames;
  const std::filesystem::path ntu = std::filesystem::path(HANDSEG_SHARED_DATA) / "ntu";
  for (const char* name : {"P01_G01_01", "P01_G02_01", "P04_G03_03", "P04_G03_08"}) {
    const auto color = ntu / (std::string(name) + "_color.jpg"),
               depth = ntu / (std::string(name) + "_depth.png");
    if (!std::filesystem::exists(color) || !std::filesystem::exists(depth)) continue;
    frames.push_back(read_frame(color, depth, Intrinsics::with_focal_length(529)));
  }
  if (!frames.empty()) {
    source = "real Kinect frames of " + ntu.string();
    return frames;
  }
  source = "generated scenes (" + ntu.string() + " not found)";
  SceneParameters p;
  for (auto& f : generate_session(p, 4, 3).frames) {
    f.frame.intrinsics = Intrinsics::with_focal_length(525);
    frames.push_back(f.frame);
  }
  return frames;
}

sensor_msgs::Image message_of(const cv::Mat& mat, const std::string& encoding, std::uint32_t seq) {
  sensor_msgs::Image m;
  m.header.seq = seq;
  m.header.stamp = ros::Time(1000 + seq, 0);
  m.header.frame_id = "camera_rgb_optical_frame";
  m.height = static_cast<std::uint32_t>(mat.rows);
  m.width = static_cast<std::uint32_t>(mat.cols);
  m.encoding = encoding;
  m.step = static_cast<std::uint32_t>(mat.cols * mat.elemSize());
  m.data.resize(m.step * m.height);
  for (int y = 0; y < mat.rows; ++y) std::memcpy(&m.data[y * m.step], mat.ptr(y), m.step);
  return m;
}

cv::Mat mat_of(const sensor_msgs::Image& m) {
  EXPECT_EQ(m.encoding, "mono8");
  return cv::Mat(static_cast<int>(m.height), static_cast<int>(m.width), CV_8U,
                 const_cast<std::uint8_t*>(m.data.data()), m.step)
      .clone();
}

TEST(RosNode, PublishesTheLibrarysMasksVotesAndRois) {
  ros::NodeHandle nh;
  std::map<std::uint32_t, sensor_msgs::Image> masks, votes;
  std::vector<sensor_msgs::RegionOfInterest> rois;
  auto mask_sub = nh.subscribe<sensor_msgs::Image>(
      "/handseg/mask", 10,
      [&](const sensor_msgs::ImageConstPtr& m) { masks[m->header.stamp.sec] = *m; });
  auto votes_sub = nh.subscribe<sensor_msgs::Image>(
      "/handseg/votes", 10,
      [&](const sensor_msgs::ImageConstPtr& m) { votes[m->header.stamp.sec] = *m; });
  auto roi_sub = nh.subscribe<sensor_msgs::RegionOfInterest>(
      "/handseg/roi", 10,
      [&](const sensor_msgs::RegionOfInterestConstPtr& r) { rois.push_back(*r); });
  auto color_pub = nh.advertise<sensor_msgs::Image>("/camera/color", 5);
  auto depth_pub = nh.advertise<sensor_msgs::Image>("/camera/depth", 5);
  auto info_pub = nh.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 5);
  // The node is up once it subscribes to all three and publishes all three.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(60);
  while (ros::ok() && (color_pub.getNumSubscribers() == 0 || depth_pub.getNumSubscribers() == 0 ||
                       info_pub.getNumSubscribers() == 0 || mask_sub.getNumPublishers() == 0 ||
                       votes_sub.getNumPublishers() == 0 || roi_sub.getNumPublishers() == 0)) {
    ASSERT_LT(ros::WallTime::now(), give_up) << "the node did not connect within 60 s";
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }

  std::string source;
  const std::vector<Frame> frames = frames_to_publish(source);
  std::printf("publishing %zu frames: %s\n", frames.size(), source.c_str());
  HandTracker expected(
      std::make_shared<const Segmenter>(load_default_model(), 0));  // the node's defaults
  auto info_of = [](const Frame& f, const sensor_msgs::Image& color) {
    sensor_msgs::CameraInfo info;
    info.header = color.header;
    info.width = color.width;
    info.height = color.height;
    info.K = {f.intrinsics.fx,
              0,
              (f.cols() - 1) / 2.0,
              0,
              f.intrinsics.fy,
              (f.rows() - 1) / 2.0,
              0,
              0,
              1};
    return info;
  };
  // Malformed messages first (seq 0..2): each is logged and skipped, none crashes the node or
  // gives a mask; the good frames after them are still segmented.
  {
    const Frame& f = frames[0];
    sensor_msgs::Image color = message_of(f.color, "bgr8", 0),
                       depth = message_of(f.depth, "16UC1", 0);
    color.step = 0;
    color.data.resize(16);  // step 0 and 16 bytes for a whole image
    color_pub.publish(color);
    depth_pub.publish(depth);
    info_pub.publish(info_of(f, color));
    color = message_of(f.color, "bgr8", 1), depth = message_of(f.depth, "16UC1", 1);
    depth.data.resize(depth.data.size() / 2);  // short data
    color_pub.publish(color);
    depth_pub.publish(depth);
    info_pub.publish(info_of(f, color));
    color = message_of(f.color, "bgr8", 2), depth = message_of(f.depth, "16UC1", 2);
    sensor_msgs::CameraInfo zeros = info_of(f, color);
    zeros.K = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // an uncalibrated driver
    color_pub.publish(color);
    depth_pub.publish(depth);
    info_pub.publish(zeros);
  }
  for (std::uint32_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    cv::Mat rgb;
    cv::cvtColor(f.color, rgb, cv::COLOR_BGR2RGB);  // as most camera drivers publish it
    const std::uint32_t seq = 10 + i;
    sensor_msgs::Image color = message_of(rgb, "rgb8", seq),
                       depth = message_of(f.depth, "16UC1", seq);
    if (i == 1) {  // depth rows at an odd step, as some drivers pad them: read as they are
      sensor_msgs::Image padded = depth;
      padded.step = depth.step + 1;
      padded.data.assign(static_cast<std::size_t>(padded.step) * padded.height, 0);
      for (std::uint32_t y = 0; y < depth.height; ++y)
        std::memcpy(&padded.data[y * padded.step], &depth.data[y * depth.step], depth.step);
      depth = padded;
    }
    color_pub.publish(color);
    depth_pub.publish(depth);
    info_pub.publish(info_of(f, color));
    const std::uint32_t stamp = 1000 + seq;
    const ros::WallTime wait_until = ros::WallTime::now() + ros::WallDuration(60);
    while (ros::ok() && !(masks.count(stamp) && votes.count(stamp) && rois.size() > i)) {
      ASSERT_LT(ros::WallTime::now(), wait_until) << "no mask for frame " << i << " within 60 s";
      ros::WallDuration(0.01).sleep();
      ros::spinOnce();
    }
    const TrackedFrame want = expected.track(f);
    EXPECT_EQ(cv::countNonZero(mat_of(masks[stamp]) != want.mask), 0) << "mask of frame " << i;
    EXPECT_EQ(cv::countNonZero(mat_of(votes[stamp]) != want.votes), 0) << "votes of frame " << i;
    const cv::Rect got(static_cast<int>(rois[i].x_offset), static_cast<int>(rois[i].y_offset),
                       static_cast<int>(rois[i].width), static_cast<int>(rois[i].height));
    EXPECT_EQ(got, want.hand ? want.hand->rect : cv::Rect()) << "RoI of frame " << i;
    EXPECT_EQ(masks[stamp].header.frame_id, "camera_rgb_optical_frame");
  }
  for (std::uint32_t stamp = 1000; stamp < 1003; ++stamp)
    EXPECT_EQ(masks.count(stamp), 0u) << "a malformed message of stamp " << stamp << " gave a mask";
  int hand_frames = 0;
  for (const auto& [stamp, m] : masks) hand_frames += cv::countNonZero(mat_of(m)) > 0 ? 1 : 0;
  EXPECT_GT(hand_frames, 0) << "a test that can fail: some frame has a hand";
}

}  // namespace
}  // namespace handseg

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "handseg_node_test", ros::init_options::AnonymousName);
  return RUN_ALL_TESTS();
}

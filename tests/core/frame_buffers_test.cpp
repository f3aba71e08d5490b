#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "handseg/core/frame_buffers.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg {
namespace {

// One generated scene (a hand over a desk), the frame every SDK layout below must reproduce.
Frame scene() {
  SceneParameters p;
  p.cols = 160;
  p.rows = 120;
  return generate_session(p, 1, 7).frames.at(0).frame;
}

DepthBuffer millimetre_depth(const Frame& f) {
  DepthBuffer d;
  d.data = f.depth.data;
  d.width = f.cols();
  d.height = f.rows();
  d.stride_bytes = f.depth.step;
  d.registered_to_color = true;
  return d;
}

ColorBuffer bgr_color(const Frame& f) {
  ColorBuffer c;
  c.data = f.color.data;
  c.width = f.cols();
  c.height = f.rows();
  c.stride_bytes = f.color.step;
  return c;
}

void expect_same_images(const Frame& built, const Frame& original, const char* how) {
  ASSERT_EQ(built.color.type(), CV_8UC3) << how;
  ASSERT_EQ(built.depth.type(), CV_16UC1) << how;
  EXPECT_EQ(cv::norm(built.color, original.color, cv::NORM_INF), 0.0) << how;
  EXPECT_EQ(cv::norm(built.depth, original.depth, cv::NORM_INF), 0.0) << how;
}

TEST(FrameBuffers, BgrAndMillimetresAreViewedWithoutACopy) {
  const Frame f = scene();
  const Frame built =
      frame_from_buffers(bgr_color(f), millimetre_depth(f), Intrinsics::with_focal_length(131.25));
  EXPECT_EQ(built.color.data, f.color.data);
  EXPECT_EQ(built.depth.data, f.depth.data);
  EXPECT_EQ(built.intrinsics.fx, 131.25);
}

TEST(FrameBuffers, EverySdkLayoutGivesTheSameFrameAndTheSameVotes) {
  const Frame f = scene();
  const Intrinsics k =
      Intrinsics::with_focal_length(131.25);  // 525 px at 640x480, scaled to 160x120
  Frame original = f;
  original.intrinsics = k;
  const Segmenter segmenter(load_default_model(), 1);
  const cv::Mat votes = segmenter.segment(original, {SegmentOutput::votes});
  ASSERT_GT(cv::countNonZero(votes), 0)
      << "a test that can fail: the default model votes on the scene";

  auto expect_same_votes = [&](const ColorBuffer& c, const DepthBuffer& d, const char* how) {
    const Frame built = frame_from_buffers(c, d, k, how);
    expect_same_images(built, original, how);
    EXPECT_EQ(cv::norm(segmenter.segment(built, {SegmentOutput::votes}), votes, cv::NORM_INF), 0.0)
        << how;
  };

  // RGB (RealSense's RS2_FORMAT_RGB8, OAK-D), in rows padded to 64 bytes.
  cv::Mat rgb;
  cv::cvtColor(f.color, rgb, cv::COLOR_BGR2RGB);
  const std::size_t padded = (static_cast<std::size_t>(f.cols()) * 3 + 63) / 64 * 64;
  cv::Mat rgb_padded(f.rows(), static_cast<int>(padded), CV_8U, cv::Scalar(7));
  for (int y = 0; y < f.rows(); ++y)
    std::memcpy(rgb_padded.ptr(y), rgb.ptr(y), static_cast<std::size_t>(f.cols()) * 3);
  ColorBuffer c = bgr_color(f);
  c.data = rgb_padded.data;
  c.stride_bytes = padded;
  c.format = ColorFormat::Rgb8;
  expect_same_votes(c, millimetre_depth(f), "RGB, padded rows");

  // BGRA (Azure Kinect / Femto's BGRA32, ZED's left view) and RGBA.
  cv::Mat bgra, rgba;
  cv::cvtColor(f.color, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(f.color, rgba, cv::COLOR_BGR2RGBA);
  c = bgr_color(f);
  c.data = bgra.data;
  c.stride_bytes = bgra.step;
  c.format = ColorFormat::Bgra8;
  expect_same_votes(c, millimetre_depth(f), "BGRA");
  c.data = rgba.data;
  c.format = ColorFormat::Rgba8;
  expect_same_votes(c, millimetre_depth(f), "RGBA");

  // A RealSense-style depth scale: units of 0.25 mm (the L515's 0.00025 m).
  cv::Mat quarter_mm;
  f.depth.convertTo(quarter_mm, CV_16U, 4.0);
  DepthBuffer d = millimetre_depth(f);
  d.data = quarter_mm.data;
  d.stride_bytes = quarter_mm.step;
  d.metres_per_unit = 0.00025;
  expect_same_votes(bgr_color(f), d, "16-bit depth in units of 0.25 mm");

  // RealSense's D4xx scale as the SDK gives it, a float: 0.001f is not exactly 0.001.
  d = millimetre_depth(f);
  d.metres_per_unit = static_cast<double>(0.001f);
  expect_same_votes(bgr_color(f), d, "16-bit depth at a float scale of 0.001f");

  // Float metres (ZED's DEPTH in metres, ROS's 32FC1), invalid pixels as NaN.
  cv::Mat metres(f.rows(), f.cols(), CV_32F);
  for (int y = 0; y < f.rows(); ++y)
    for (int x = 0; x < f.cols(); ++x) {
      const auto mm = f.depth.at<std::uint16_t>(y, x);
      metres.at<float>(y, x) =
          mm == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(mm) / 1000.f;
    }
  d = millimetre_depth(f);
  d.data = metres.data;
  d.stride_bytes = metres.step;
  d.format = DepthFormat::F32Metres;
  expect_same_votes(bgr_color(f), d, "float metres, NaN invalid");
}

TEST(FrameBuffers, InvalidFloatDepthsAndOutOfRangeDepthsBecomeZero) {
  const float values[6] = {std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -1.f,
                           0.f,
                           70.f,
                           1.2344f};
  const unsigned char color[18] = {};
  ColorBuffer c;
  c.data = color;
  c.width = 6;
  c.height = 1;
  DepthBuffer d;
  d.data = values;
  d.width = 6;
  d.height = 1;
  d.format = DepthFormat::F32Metres;
  d.registered_to_color = true;
  const Frame f = frame_from_buffers(c, d, {});
  for (int x = 0; x < 5; ++x)
    EXPECT_EQ(f.depth.at<std::uint16_t>(0, x), 0) << "value " << values[x];
  EXPECT_EQ(f.depth.at<std::uint16_t>(0, 5), 1234);
}

TEST(FrameBuffers, BadBuffersAreErrorsNamingTheFrame) {
  const Frame f = scene();
  auto message = [&](ColorBuffer c, DepthBuffer d) {
    try {
      frame_from_buffers(c, d, {}, "camera 2");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DepthBuffer d = millimetre_depth(f);
  d.registered_to_color = false;
  EXPECT_NE(message(bgr_color(f), d).find("camera 2: the depth is not registered"),
            std::string::npos);
  d = millimetre_depth(f);
  d.width -= 1;
  EXPECT_NE(message(bgr_color(f), d).find("camera 2: color is 160x120 but depth is 159x120"),
            std::string::npos);
  ColorBuffer c = bgr_color(f);
  c.stride_bytes = 100;
  EXPECT_NE(message(c, millimetre_depth(f)).find("color stride of 100 bytes is shorter than a row"),
            std::string::npos);
  c = bgr_color(f);
  c.data = nullptr;
  EXPECT_NE(message(c, millimetre_depth(f)).find("camera 2: the color buffer is null"),
            std::string::npos);
  d = millimetre_depth(f);
  d.metres_per_unit = -0.001;
  EXPECT_NE(message(bgr_color(f), d).find("depth scale must be a positive"), std::string::npos);
}

TEST(FrameBuffers, AGivenBufferSizeIsCheckedAgainstTheRows) {
  const Frame f = scene();
  DepthBuffer d = millimetre_depth(f);
  d.size_bytes = f.depth.total() * 2;
  ColorBuffer c = bgr_color(f);
  c.size_bytes = f.color.total() * 3;
  EXPECT_NO_THROW(frame_from_buffers(c, d, {}));
  // A width that does not match the buffer (656 for a 640-wide depth vector, as a user wrote it).
  d.width = c.width = 168;
  d.stride_bytes = c.stride_bytes = 0;
  try {
    frame_from_buffers(c, d, {}, "camera 2");
    FAIL() << "rows past the buffer's end were read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "camera 2: the color buffer holds 57600 bytes, but 120 rows of 168 pixels"),
              std::string::npos)
        << e.what();
  }
  c = bgr_color(f);
  d = millimetre_depth(f);
  c.width = d.width = 20000;
  c.stride_bytes = d.stride_bytes = 0;
  EXPECT_THROW(frame_from_buffers(c, d, {}), Error) << "a side beyond kMaxBufferSide";
}

TEST(FrameBuffers, AnyAlignmentAndStrideIsReadExactly) {
  const Frame f = scene();
  // Depth rows at an odd stride from an odd address, as a ROS message may hold them.
  const std::size_t stride = 2 * static_cast<std::size_t>(f.cols()) + 3;
  std::vector<unsigned char> u16(1 + stride * static_cast<std::size_t>(f.rows()));
  std::vector<unsigned char> f32(1 + (4 * static_cast<std::size_t>(f.cols()) + 1) *
                                         static_cast<std::size_t>(f.rows()));
  for (int y = 0; y < f.rows(); ++y)
    for (int x = 0; x < f.cols(); ++x) {
      const std::uint16_t mm = f.depth.at<std::uint16_t>(y, x);
      const float metres = mm == 0 ? 0.0f : static_cast<float>(mm) / 1000.0f;
      std::memcpy(u16.data() + 1 + y * stride + 2 * x, &mm, 2);
      std::memcpy(f32.data() + 1 + y * (4 * f.cols() + 1) + 4 * x, &metres, 4);
    }
  DepthBuffer d = millimetre_depth(f);
  d.data = u16.data() + 1;
  d.stride_bytes = stride;
  d.size_bytes = u16.size() - 1;
  expect_same_images(frame_from_buffers(bgr_color(f), d, {}), f, "odd U16 stride and address");
  d.data = f32.data() + 1;
  d.stride_bytes = 4 * static_cast<std::size_t>(f.cols()) + 1;
  d.size_bytes = f32.size() - 1;
  d.format = DepthFormat::F32Metres;
  expect_same_images(frame_from_buffers(bgr_color(f), d, {}), f, "odd F32 stride and address");
}

TEST(FrameBuffers, RosEncodingsMapOntoFormats) {
  EXPECT_EQ(color_format_of_encoding("bgr8"), ColorFormat::Bgr8);
  EXPECT_EQ(color_format_of_encoding("rgb8"), ColorFormat::Rgb8);
  EXPECT_EQ(color_format_of_encoding("bgra8"), ColorFormat::Bgra8);
  EXPECT_EQ(color_format_of_encoding("rgba8"), ColorFormat::Rgba8);
  EXPECT_EQ(depth_format_of_encoding("16UC1"), DepthFormat::U16);
  EXPECT_EQ(depth_format_of_encoding("32FC1"), DepthFormat::F32Metres);
  EXPECT_THROW(color_format_of_encoding("mono8"), Error);
  try {
    depth_format_of_encoding("8UC1", "/camera/depth");
    ADD_FAILURE() << "8UC1 is not depth";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/camera/depth: the encoding '8UC1' is not a depth image"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace handseg

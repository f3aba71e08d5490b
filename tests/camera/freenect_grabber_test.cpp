// The libfreenect grabber, without a Kinect: through fakenect (Debian's libfreenect-bin), the
// libfreenect stand-in that plays back a recording. This test writes the recording itself,
// in fakenect's format, from generated scenes. Run with LD_LIBRARY_PATH at fakenect's
// libfreenect (ctest sets it). Debian's fakenect plays back raw 11-bit depth only, so what is
// tested is that mode; the registered mode needs a Kinect.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "handseg/camera/freenect_grabber.hpp"
#include "handseg/synth/scene.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

// The raw 11-bit value whose millimetres are nearest to `mm` (the inverse of the approximation).
std::uint16_t raw_of_mm(std::uint16_t mm) {
  if (mm == 0) return 2047;
  const double raw = std::round((3.3309495161 - 1000.0 / mm) / 0.0030711016);
  return static_cast<std::uint16_t>(std::clamp(raw, 0.0, 2046.0));
}

// fakenect's recording: INDEX.txt naming one file per image, "TYPE-SECONDS-TIMESTAMP-...", each
// a one-line PPM/PGM header followed by the raw buffer libfreenect would hand over.
struct Recorded {
  cv::Mat color;  // BGR
  cv::Mat depth;  // the millimetres the grabber must give back
};
std::vector<Recorded> write_recording(const std::filesystem::path& folder, int frames) {
  std::filesystem::create_directories(folder);
  std::ofstream index(folder / "INDEX.txt");
  SceneParameters p;  // 640x480, the Kinect's only mode in fakenect
  const SyntheticSession session = generate_session(p, frames, 31);
  std::vector<Recorded> out;
  for (int i = 0; i < frames; ++i) {
    const Frame& f = session.frames[i].frame;
    Recorded r;
    r.color = f.color.clone();
    cv::Mat raw(f.depth.size(), CV_16UC1);
    r.depth.create(f.depth.size(), CV_16UC1);
    for (int y = 0; y < raw.rows; ++y)
      for (int x = 0; x < raw.cols; ++x) {
        raw.at<std::uint16_t>(y, x) = raw_of_mm(f.depth.at<std::uint16_t>(y, x));
        r.depth.at<std::uint16_t>(y, x) = kinect_raw_depth_to_mm(raw.at<std::uint16_t>(y, x));
      }
    cv::Mat rgb;
    cv::cvtColor(f.color, rgb, cv::COLOR_BGR2RGB);
    const std::string t = std::to_string(1.0 + 0.001 * i), stamp = std::to_string(1000 * (i + 1));
    const std::string color_name = "r-" + t + "-" + stamp + "-.ppm",
                      depth_name = "d-" + t + "-" + stamp + "-.pgm";
    std::ofstream(folder / color_name, std::ios::binary)
        .write("P6 640 480 255\n", 15)
        .write(reinterpret_cast<const char*>(rgb.data),
               static_cast<std::streamsize>(rgb.total() * 3));
    std::ofstream(folder / depth_name, std::ios::binary)
        .write("P5 640 480 65535\n", 17)
        .write(reinterpret_cast<const char*>(raw.data),
               static_cast<std::streamsize>(raw.total() * 2));
    index << color_name << "\n" << depth_name << "\n";
    out.push_back(std::move(r));
  }
  return out;
}

TEST(FreenectGrabber, RawDepthConversionFollowsTheApproximation) {
  EXPECT_EQ(kinect_raw_depth_to_mm(2047), 0);  // no data
  EXPECT_EQ(kinect_raw_depth_to_mm(0), 300);   // 1000 / 3.33095
  EXPECT_EQ(kinect_raw_depth_to_mm(600), std::lround(1000.0 / (3.3309495161 - 0.0030711016 * 600)));
  EXPECT_EQ(kinect_raw_depth_to_mm(1084), 0);  // beyond the 10 m the camera reaches
  for (std::uint16_t mm : {500, 800, 1200, 2500})
    EXPECT_NEAR(kinect_raw_depth_to_mm(raw_of_mm(mm)), mm, mm * mm / 300000.0 + 1)
        << mm;  // one step of disparity
}

TEST(FreenectGrabber, PlaysBackAFakenectRecordingOfGeneratedFrames) {
  if (std::getenv("HANDSEG_UNDER_FAKENECT") == nullptr)
    GTEST_SKIP() << "run under fakenect's libfreenect (ctest sets LD_LIBRARY_PATH and "
                    "HANDSEG_UNDER_FAKENECT)";
  testing::TemporaryFolder folder("fakenect");
  const auto recorded = write_recording(folder.path() / "recording", 3);
  ::setenv("FAKENECT_PATH", (folder.path() / "recording").c_str(), 1);
  FreenectGrabber grabber;  // Auto: raw 11-bit under fakenect
  EXPECT_FALSE(grabber.depth_registered());
  ASSERT_FALSE(grabber.notes().empty());
  EXPECT_NE(grabber.notes().front().find("fakenect recording"), std::string::npos);
  EXPECT_TRUE(grabber.is_live());
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    const auto got = grabber.next();
    ASSERT_TRUE(got) << "frame " << i;
    EXPECT_EQ(got->index, static_cast<std::int64_t>(i));
    EXPECT_EQ(got->frame.intrinsics.fx, 525.0);
    ASSERT_EQ(got->frame.color.size(), recorded[i].color.size());
    EXPECT_EQ(cv::norm(got->frame.color, recorded[i].color, cv::NORM_INF), 0.0)
        << "color of frame " << i;
    EXPECT_EQ(cv::norm(got->frame.depth, recorded[i].depth, cv::NORM_INF), 0.0)
        << "depth of frame " << i;
    EXPECT_GT(cv::countNonZero(got->frame.depth), 100000)
        << "a test that can fail: most pixels have depth";
  }
  ::setenv("FAKENECT_PATH", (folder.path() / "recording").c_str(), 1);
  FreenectOptions registered;
  registered.depth = FreenectDepth::Registered;
  try {
    FreenectGrabber refused(registered);
    ADD_FAILURE() << "registered depth from a fakenect recording must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("raw 11-bit depth only"), std::string::npos) << e.what();
  }
}

// `handseg live --freenect` through the same playback: the tool's own loop on the grabber.
TEST(FreenectGrabber, LiveSegmentsTheRecordingThroughTheTool) {
  if (std::getenv("HANDSEG_UNDER_FAKENECT") == nullptr)
    GTEST_SKIP() << "run under fakenect's libfreenect (ctest sets LD_LIBRARY_PATH and "
                    "HANDSEG_UNDER_FAKENECT)";
  testing::TemporaryFolder folder("fakenect-live");
  write_recording(folder.path() / "recording", 2);
  const std::string command = "FAKENECT_PATH='" + (folder.path() / "recording").string() +
                              "' '" HANDSEG_CLI
                              "' live --freenect --frames 2 --no-display --no-roi --quiet --out '" +
                              (folder.path() / "out").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "out" / "000000_overlay.png"));
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "out" / "000001_overlay.png"));
}

}  // namespace
}  // namespace handseg

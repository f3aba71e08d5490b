#include "handseg/io/dataset.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iterator>

#include "handseg/core/atomic_file.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/synth/scene.hpp"
#include "support/error_of.hpp"
#include "support/generated_sessions.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

using testing::error_of;

void small_dataset(const std::filesystem::path& root, int sessions) {
  testing::write_generated_sessions(root, sessions, 2, 0, 96, 72);
}

}  // namespace

TEST(Dataset, OpensSessionsAndSplitsThemWhole) {
  testing::TemporaryFolder dir("dataset");
  small_dataset(dir.path(), 4);
  const auto sessions = open_dataset(dir.path());
  ASSERT_EQ(sessions.size(), 4u);
  EXPECT_EQ(sessions[0].name, "s0");
  EXPECT_EQ(open_dataset(dir.path() / "s2").size(), 1u);  // a session folder is a data set of one
  std::vector<Session> training, verification;
  split_sessions(sessions, 0.25, 1, training, verification);
  EXPECT_EQ(training.size(), 3u);
  EXPECT_EQ(verification.size(), 1u);
  for (const auto& t : training) EXPECT_NE(t.name, verification[0].name);
  EXPECT_THROW(split_sessions(sessions, 1.0, 1, training, verification), Error);
}

TEST(Dataset, ClearErrorsNamingTheFile) {
  testing::TemporaryFolder dir("dataset_errors");
  EXPECT_NE(error_of([&] { open_dataset(dir.path()); }).find("no session"), std::string::npos);
  EXPECT_NE(error_of([&] { open_dataset(dir.path() / "missing"); }).find("does not exist"),
            std::string::npos);
  small_dataset(dir.path(), 1);
  const auto s = dir.path() / "s0";
  // A mask with other values.
  cv::Mat bad = cv::imread((s / "frames" / "000000_mask.png").string(), cv::IMREAD_UNCHANGED);
  bad.at<std::uint8_t>(3, 4) = 7;
  write_image_atomically(s / "frames" / "000000_mask.png", bad);
  const std::string mask_error = error_of([&] { open_session(s).read_mask("000000"); });
  EXPECT_NE(mask_error.find("000000_mask.png"), std::string::npos);
  EXPECT_NE(mask_error.find("is 7"), std::string::npos);
  // Reference and frame of different sizes.
  write_image_atomically(s / "reference_depth.png", cv::Mat(10, 10, CV_16U, cv::Scalar(5)));
  EXPECT_NE(error_of([&] { open_session(s).read_reference(); }).find("reference_color.png"),
            std::string::npos);
  // A frame without its depth, then an empty session.
  std::filesystem::remove(s / "frames" / "000001_depth.png");
  EXPECT_NE(error_of([&] { open_session(s); }).find("000001_depth.png"), std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(s / "frames"))
    std::filesystem::remove(e.path());
  EXPECT_NE(error_of([&] { open_session(s); }).find("no frames"), std::string::npos);
  std::filesystem::remove(s / "camera.yml");
  EXPECT_NE(error_of([&] { open_session(s); }).find("camera.yml"), std::string::npos);
}

// Recordings without a reference frame, with JPEG color as cameras' tools save it.
TEST(Dataset, SessionsWithoutAReferenceAndWithJpegColor) {
  testing::TemporaryFolder dir("dataset_no_reference");
  small_dataset(dir.path(), 1);
  const auto s = dir.path() / "s0";
  std::filesystem::remove(s / "reference_color.png");
  EXPECT_NE(error_of([&] { open_session(s); }).find("reference_color.png: missing"),
            std::string::npos)
      << "a reference frame is never half there";
  std::filesystem::remove(s / "reference_depth.png");
  const cv::Mat color = cv::imread((s / "frames" / "000001_color.png").string());
  ASSERT_TRUE(cv::imwrite((s / "frames" / "000001_color.jpg").string(), color));
  EXPECT_NE(
      error_of([&] { open_session(s); }).find("000001_color.jpg: the frame also has a _color.png"),
      std::string::npos);
  std::filesystem::remove(s / "frames" / "000001_color.png");
  const Session session = open_session(s);
  EXPECT_FALSE(session.has_reference());
  EXPECT_EQ(session.frames, (std::vector<std::string>{"000000", "000001"}));
  EXPECT_EQ(session.color("000001").filename(), "000001_color.jpg");
  const Frame frame = session.read_frame("000001");
  EXPECT_EQ(frame.color.size(), color.size());
  EXPECT_LT(cv::norm(frame.color, color, cv::NORM_L1) / color.total(), 12.0)
      << "the JPEG's pixels were read";
  EXPECT_NE(error_of([&] { session.read_reference(); }).find("reference_color.png"),
            std::string::npos);
}

// Damaged and crafted inputs: each a clear error naming the file.
TEST(Dataset, DamagedImagesAndCameraFilesAreRefusedByName) {
  testing::TemporaryFolder dir("dataset_hostile");
  small_dataset(dir.path(), 1);
  const auto s = dir.path() / "s0";
  const Session session = open_session(s);
  auto truncate_to = [](const std::filesystem::path& p, double fraction) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(p, std::ios::binary)
        << bytes.substr(0, static_cast<std::size_t>(bytes.size() * fraction));
  };
  // A PNG and a JPEG cut short.
  truncate_to(session.depth("000000"), 0.6);
  EXPECT_NE(error_of([&] {
              session.read_frame("000000");
            }).find("000000_depth.png: the depth image is truncated"),
            std::string::npos);
  const cv::Mat color = cv::imread(session.color("000001").string());
  ASSERT_TRUE(cv::imwrite((dir.path() / "cut.jpg").string(), color));
  truncate_to(dir.path() / "cut.jpg", 0.7);
  EXPECT_NE(error_of([&] {
              read_image(dir.path() / "cut.jpg", cv::IMREAD_COLOR, "color");
            }).find("cut.jpg: the color image is truncated"),
            std::string::npos);
  // A grayscale color image is refused; 16 bits a channel read as 8.
  const cv::Mat gray(72, 96, CV_8U, cv::Scalar(90));
  ASSERT_TRUE(cv::imwrite((dir.path() / "gray.png").string(), gray));
  EXPECT_NE(error_of([&] {
              read_color_image(dir.path() / "gray.png");
            }).find("gray.png: the color image is grayscale"),
            std::string::npos);
  cv::Mat wide;
  color.convertTo(wide, CV_16U, 257.0);
  ASSERT_TRUE(cv::imwrite((dir.path() / "wide.png").string(), wide));
  EXPECT_EQ(cv::norm(read_color_image(dir.path() / "wide.png"), color, cv::NORM_INF), 0.0);
  // A 16-bit three-channel PNG is no depth image.
  ASSERT_TRUE(cv::imwrite(session.depth("000001").string(),
                          cv::Mat(72, 96, CV_16UC3, cv::Scalar(800, 800, 800))));
  EXPECT_NE(error_of([&] { session.read_frame("000001"); }).find("must be 16-bit with one channel"),
            std::string::npos);
  // camera.yml fields that are not finite numbers.
  for (const char* fx : {"abc", ".inf", ".nan", "-3"}) {
    std::ofstream(s / "camera.yml")
        << "%YAML:1.0\n---\nfx: " << fx << "\nfy: 525.\ncx: -1.\ncy: -1.\ndepth_unit_mm: 1.\n";
    const std::string message = error_of([&] { open_session(s); });
    EXPECT_NE(message.find("camera.yml: fx"), std::string::npos) << fx << ": " << message;
  }
  std::ofstream(s / "camera.yml") << "%YAML:1.0\n---\nfy: 525.\n";
  EXPECT_NE(error_of([&] { open_session(s); }).find("camera.yml: fx is missing"),
            std::string::npos);
  // 42 bytes on which OpenCV 4.6's YAML parser never returns (found by fuzz/camera_file_fuzzer).
  std::ofstream(s / "camera.yml") << "%YAML:1.0\n---%YAML:1.0\n--\n-\nfx: 504fx: 5.0";
  EXPECT_NE(error_of([&] { open_session(s); }).find("camera.yml: line 2: not a 'key: number' line"),
            std::string::npos);
  // A session folder without its camera file is an error, not skipped.
  std::filesystem::remove(s / "camera.yml");
  small_dataset(dir.path() / "more", 1);
  std::filesystem::rename(s, dir.path() / "more" / "lost");
  EXPECT_NE(error_of([&] {
              open_dataset(dir.path() / "more");
            }).find("lost/camera.yml: the session's camera file is missing"),
            std::string::npos);
}

TEST(Dataset, AveragesOnlyValidMeasurements) {
  const cv::Mat a = (cv::Mat_<std::uint16_t>(1, 3) << 1000, 0, 0);
  const cv::Mat b = (cv::Mat_<std::uint16_t>(1, 3) << 1002, 900, 0);
  const cv::Mat mean = average_valid_depth({a, b});
  EXPECT_EQ(mean.at<std::uint16_t>(0, 0), 1001);
  EXPECT_EQ(mean.at<std::uint16_t>(0, 1), 900);
  EXPECT_EQ(mean.at<std::uint16_t>(0, 2), 0);
}

// The principal point is optional: written only when known, and "cx: -1" (what earlier versions
// wrote for an unknown one) reads as not known; principal_point() then takes the image centre.
TEST(CameraFile, ThePrincipalPointWhenKnownAndTheCentreWhenNot) {
  testing::TemporaryFolder dir("camera-file");
  Intrinsics known = Intrinsics::with_focal_length(525);
  known.cx = 310.5;
  known.cy = 250.25;
  write_camera_file(dir.path(), known);
  const Intrinsics back = read_camera_file(dir.path() / "camera.yml");
  ASSERT_TRUE(back.cx && back.cy);
  EXPECT_EQ(*back.cx, 310.5);
  EXPECT_EQ(*back.cy, 250.25);
  EXPECT_EQ(back.principal_point({640, 480}), cv::Point2d(310.5, 250.25));

  write_camera_file(dir.path(), Intrinsics::with_focal_length(525));
  std::ifstream in(dir.path() / "camera.yml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("cx"), std::string::npos) << text;
  const Intrinsics unknown = read_camera_file(dir.path() / "camera.yml");
  EXPECT_FALSE(unknown.cx || unknown.cy);
  EXPECT_EQ(unknown.principal_point({640, 480}), cv::Point2d(319.5, 239.5));

  std::ofstream(dir.path() / "camera.yml") << "fx: 525\nfy: 525\ncx: -1\ncy: -1\n";
  const Intrinsics earlier = read_camera_file(dir.path() / "camera.yml");
  EXPECT_FALSE(earlier.cx || earlier.cy);
  EXPECT_EQ(earlier.fx, 525);
}

}  // namespace handseg

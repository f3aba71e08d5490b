// OpenNI2 on the real Kinect recording (skipped without it): counts, sizes, depth units,
// color-depth pairing, mirroring, seeks, a record -> play-back round trip with the bundled
// file driver, and bad input.

#include <gtest/gtest.h>

#include <optional>

#include <fstream>

#include "handseg/camera/openni2_grabber.hpp"

#include <OpenNI.h>
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

fs::path recording() {
  return fs::path(HANDSEG_SHARED_DATA) / "oni" / "Captured.oni";
}

#define REQUIRE_RECORDING()     \
  if (!fs::exists(recording())) \
  GTEST_SKIP() << "real recording not found at " << recording() << ": skipped"

std::vector<GrabbedFrame> read_all(OpenNI2Grabber& g) {
  std::vector<GrabbedFrame> frames;
  while (auto f = g.next()) frames.push_back(*f);
  return frames;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::string error_of(const OpenNI2Options& o) {
  try {
    OpenNI2Grabber g(o);
    return "";
  } catch (const Error& e) {
    return e.what();
  }
}

TEST(OpenNI2Grabber, PlaysTheKinectRecordingAsPairedRegisteredFrames) {
  REQUIRE_RECORDING();
  OpenNI2Options o;
  o.uri = recording().string();
  OpenNI2Grabber g(o);
  EXPECT_FALSE(g.is_live());
  EXPECT_EQ(g.frame_count(), 4);
  EXPECT_TRUE(g.depth_registered())
      << "the recording's camera registered depth although OpenNI2 says otherwise";
  const auto frames = read_all(g);
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i].frame;
    EXPECT_EQ(frames[i].index, static_cast<std::int64_t>(i));
    EXPECT_EQ(f.color.size(), cv::Size(640, 480));
    EXPECT_EQ(f.depth.size(), cv::Size(640, 480));
    EXPECT_EQ(f.color.type(), CV_8UC3);
    EXPECT_EQ(f.depth.type(), CV_16UC1);
    // Millimetres: a person at a desk, most valid depth between 0.4 m and 4 m.
    cv::Mat valid = f.depth > kInvalidDepthMm;
    EXPECT_GT(cv::countNonZero(valid), 640 * 480 / 2);
    double lo = 0, hi = 0;
    cv::minMaxLoc(f.depth, &lo, &hi, nullptr, nullptr, valid);
    EXPECT_GT(lo, 300);
    EXPECT_LT(hi, 10000);
    const double median_ish = cv::mean(f.depth, valid)[0];
    EXPECT_GT(median_ish, 400);
    EXPECT_LT(median_ish, 4000);
    // Each pair was taken within a few milliseconds, and pairs follow each other at 30 fps or
    // slower.
    EXPECT_LE(std::llabs(frames[i].color_timestamp_us - frames[i].depth_timestamp_us), 20000);
    if (i > 0) {
      EXPECT_GT(frames[i].depth_timestamp_us, frames[i - 1].depth_timestamp_us + 25000);
    }
  }
  EXPECT_FALSE(g.next()) << "the end stays the end";
}

TEST(OpenNI2Grabber, FlipsAMirroredRecordingBackUnlessAskedNotTo) {
  REQUIRE_RECORDING();
  OpenNI2Options o;
  o.uri = recording().string();
  // One grabber after the other: two open at once on one file share OpenNI2's player, and the
  // second would start where the first's streams left it.
  std::optional<GrabbedFrame> a, b;
  {
    OpenNI2Grabber corrected(o);
    a = corrected.next();
  }
  o.recording_mirrored = false;  // "as recorded"
  {
    OpenNI2Grabber raw(o);
    b = raw.next();
  }
  ASSERT_TRUE(a && b);
  cv::Mat flipped;
  cv::flip(b->frame.color, flipped, 1);
  EXPECT_TRUE(same(a->frame.color, flipped));
  cv::flip(b->frame.depth, flipped, 1);
  EXPECT_TRUE(same(a->frame.depth, flipped));
  EXPECT_FALSE(same(a->frame.color, b->frame.color));
}

TEST(OpenNI2Grabber, SeeksForwardAndBack) {
  REQUIRE_RECORDING();
  OpenNI2Options o;
  o.uri = recording().string();
  OpenNI2Grabber g(o);
  const auto frames = read_all(g);
  ASSERT_EQ(frames.size(), 4u);
  for (const std::int64_t to : {2, 0, 3, 1}) {
    g.seek(to);
    const auto f = g.next();
    ASSERT_TRUE(f) << to;
    EXPECT_EQ(f->index, to);
    EXPECT_TRUE(same(f->frame.depth, frames[static_cast<std::size_t>(to)].frame.depth)) << to;
    EXPECT_TRUE(same(f->frame.color, frames[static_cast<std::size_t>(to)].frame.color)) << to;
  }
  EXPECT_THROW(g.seek(4), Error);
  EXPECT_THROW(g.seek(-1), Error);
}

TEST(OpenNI2Grabber, RecordsAndPlaysBackWithoutACamera) {
  REQUIRE_RECORDING();
  testing::TemporaryFolder folder("oni_record");
  const fs::path copy = folder.path() / "copy.oni";
  OpenNI2Options o;
  o.uri = recording().string();
  std::vector<GrabbedFrame> original;
  {
    OpenNI2Grabber g(o);
    g.start_recording(copy);
    EXPECT_FALSE(fs::exists(copy)) << "written under a temporary name until it is complete";
    original = read_all(g);
    g.stop_recording();
  }
  ASSERT_TRUE(fs::exists(copy));
  OpenNI2Options p;
  p.uri = copy.string();
  p.recording_registered =
      true;  // the copy keeps the streams' Mirror property, not the camera's registration
  OpenNI2Grabber played(p);
  EXPECT_EQ(played.frame_count(), 4);
  EXPECT_TRUE(played.depth_registered());
  const auto frames = read_all(played);
  ASSERT_EQ(frames.size(), original.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(same(frames[i].frame.depth, original[i].frame.depth)) << i;
    EXPECT_TRUE(same(frames[i].frame.color, original[i].frame.color)) << i;  // lossless
  }
}

TEST(OpenNI2Grabber, BadRecordingsGiveClearErrors) {
  testing::TemporaryFolder folder("oni_bad");
  OpenNI2Options o;
  o.uri = (folder.path() / "missing.oni").string();
  EXPECT_NE(error_of(o).find("does not exist"), std::string::npos) << error_of(o);

  o.uri = (folder.path() / "text.oni").string();
  std::ofstream(o.uri) << "not a recording";
  EXPECT_NE(error_of(o).find("not an OpenNI recording"), std::string::npos) << error_of(o);

  o.uri = (folder.path() / "garbage.oni").string();
  std::ofstream(o.uri, std::ios::binary) << "NI10" << std::string(2000, '\x7f');
  EXPECT_NE(error_of(o).find("cannot open"), std::string::npos) << error_of(o);

  if (fs::exists(recording())) {  // cut in the middle of the frames
    std::ifstream in(recording(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    o.uri = (folder.path() / "truncated.oni").string();
    std::ofstream(o.uri, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
    const std::string e = error_of(o);
    EXPECT_NE(e.find(o.uri), std::string::npos) << e;
  }
}

// A recording of one stream only, made with OpenNI2 itself from the Kinect file. Both streams
// play (one alone stalls and can crash Debian's file player); only one is recorded.
void record_one_stream(const fs::path& from, const fs::path& to, openni::SensorType sensor) {
  ASSERT_EQ(openni::OpenNI::initialize(), openni::STATUS_OK);
  {
    openni::Device device;
    ASSERT_EQ(device.open(from.string().c_str()), openni::STATUS_OK);
    device.getPlaybackControl()->setSpeed(-1);
    device.getPlaybackControl()->setRepeatEnabled(false);
    openni::VideoStream depth, color;
    ASSERT_EQ(depth.create(device, openni::SENSOR_DEPTH), openni::STATUS_OK);
    ASSERT_EQ(color.create(device, openni::SENSOR_COLOR), openni::STATUS_OK);
    openni::Recorder recorder;
    ASSERT_EQ(recorder.create(to.string().c_str()), openni::STATUS_OK);
    ASSERT_EQ(recorder.attach(sensor == openni::SENSOR_DEPTH ? depth : color), openni::STATUS_OK);
    ASSERT_EQ(depth.start(), openni::STATUS_OK);
    ASSERT_EQ(color.start(), openni::STATUS_OK);
    ASSERT_EQ(recorder.start(), openni::STATUS_OK);
    openni::VideoStream* streams[2] = {&depth, &color};
    for (int read = 0; read < 8; ++read) {
      int which = -1;
      if (openni::OpenNI::waitForAnyStream(streams, 2, &which, 2000) != openni::STATUS_OK) break;
      openni::VideoFrameRef frame;
      streams[which]->readFrame(&frame);
    }
    recorder.stop();
    recorder.destroy();
    color.stop();
    depth.stop();
    color.destroy();
    depth.destroy();
    device.close();
  }
  // No OpenNI::shutdown: the grabbers keep the runtime for the process (see openni2_grabber.cpp).
}

TEST(OpenNI2Grabber, ARecordingWithoutColorOrDepthIsRefused) {
  REQUIRE_RECORDING();
  testing::TemporaryFolder folder("oni_one_stream");
  const fs::path depth_only = folder.path() / "depth_only.oni",
                 color_only = folder.path() / "color_only.oni";
  record_one_stream(recording(), depth_only, openni::SENSOR_DEPTH);
  record_one_stream(recording(), color_only, openni::SENSOR_COLOR);
  OpenNI2Options o;
  o.uri = depth_only.string();
  EXPECT_NE(error_of(o).find("has no color stream"), std::string::npos) << error_of(o);
  o.uri = color_only.string();
  EXPECT_NE(error_of(o).find("has no depth stream"), std::string::npos) << error_of(o);
}

TEST(OpenNI2Grabber, WithoutACameraSaysSo) {
  if (!OpenNI2Grabber::device_uris().empty()) GTEST_SKIP() << "a camera is connected: skipped";
  const std::string e = error_of({});
  EXPECT_NE(e.find("no camera found"), std::string::npos) << e;
  OpenNI2Options o;
  o.uri = "no-such-device";
  EXPECT_NE(error_of(o).find("cannot open"), std::string::npos) << error_of(o);
}

}  // namespace
}  // namespace handseg

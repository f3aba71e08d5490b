// `handseg live` and `handseg capture` as a user runs them, on generated scenes, a session
// folder and (with OpenNI2 and the real recording) the Kinect .oni file.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#ifdef HANDSEG_TEST_VIDEOIO
#include <opencv2/videoio.hpp>
#endif

#include "handseg/io/dataset.hpp"
#include "support/run_cli.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;
using testing::has;
using testing::Outcome;
using testing::run;

class CameraCli : public testing::TrainedModelSuite {
 protected:
  static void SetUpTestSuite() { set_up("camera_cli", 3, "--trees 8 --depth 12 --points 300"); }
};

std::size_t files_in(const fs::path& folder) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(folder)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST_F(CameraCli, LiveSegmentsGeneratedScenesAndScoresThem) {
  const Outcome o = run("live " + model() +
                        " --synthetic --synthetic-frames 4 --width 96 --height 72 --seed 9 --out " +
                        path("live-synthetic").string() + " --no-display");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "5 frames in")) << o.output;
  EXPECT_TRUE(has(o.output, "fps")) << o.output;
  EXPECT_TRUE(has(o.output, "F1 against the source's ground truth")) << o.output;
  EXPECT_TRUE(has(o.output, "F1 inside the true hand's RoI")) << o.output;
  EXPECT_TRUE(has(o.output, "over the 4 frames with a hand"))
      << o.output;  // the reference frame has none
  EXPECT_EQ(files_in(path("live-synthetic")), 5u);
  EXPECT_TRUE(fs::exists(path("live-synthetic") / "000004_overlay.png"));
}

// The MJPG video `live --video` writes is one OpenCV reads back: every frame, its size, and
// the overlay images' pixels up to JPEG's loss; no partial file is left.
TEST_F(CameraCli, LiveWritesAVideoOpenCvReads) {
  const fs::path video = path("live.avi");
  const Outcome o =
      run("live " + model() +
          " --synthetic --synthetic-frames 5 --width 96 --height 72 --seed 3 --out " +
          path("live-video").string() + " --video " + video.string() + " --no-display");
  ASSERT_EQ(o.status, 0) << o.output;
  ASSERT_TRUE(fs::exists(video));
  EXPECT_FALSE(fs::exists(video.string() + ".part"));
#ifdef HANDSEG_TEST_VIDEOIO
  cv::VideoCapture in(video.string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(in.isOpened());
  EXPECT_EQ(in.get(cv::CAP_PROP_FRAME_COUNT), 6);
  std::vector<cv::Mat> overlays;
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d_overlay.png", i);
    overlays.push_back(cv::imread((path("live-video") / name).string()));
  }
  auto difference = [](const cv::Mat& a, const cv::Mat& b) {
    return cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3);
  };
  int frames = 0;
  for (cv::Mat frame; in.read(frame) && frames < 6; ++frames) {
    ASSERT_EQ(frame.size(), overlays[0].size());
    const double own = difference(frame, overlays[static_cast<std::size_t>(frames)]);
    EXPECT_LT(own, 12.0) << "frame " << frames << " (JPEG's loss on a small image with text)";
    for (int j = 0; j < 6; ++j) {  // and it is that frame, not another
      if (j != frames) {
        EXPECT_LT(own, difference(frame, overlays[static_cast<std::size_t>(j)]))
            << "frame " << frames << " against " << j;
      }
    }
  }
  EXPECT_EQ(frames, 6);
#else
  GTEST_SKIP() << "OpenCV's videoio is not installed: the video was written but not read back";
#endif
}

TEST_F(CameraCli, LiveReadsASessionFolderAndStopsAfterNFrames) {
  const auto session = open_dataset(path("data")).front().folder;
  const Outcome o = run("live " + model() + " --folder " + session.string() +
                        " --frames 2 --no-display --out " + path("live-folder").string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "2 frames in")) << o.output;
  EXPECT_EQ(files_in(path("live-folder")), 2u);
}

TEST_F(CameraCli, LiveAndCaptureRefuseAMissingOrDoubleSource) {
  Outcome o = run("live " + model() + " --no-display");
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_TRUE(has(o.output, "exactly one frame source")) << o.output;
  o = run("live " + model() + " --synthetic --folder x --no-display");
  EXPECT_EQ(o.status, 2) << o.output;
  o = run("capture --synthetic");
  EXPECT_TRUE(has(o.output, "--out")) << o.output;
  o = run("live " + model() + " --folder " + path("nowhere").string() + " --no-display");
  EXPECT_NE(o.status, 0);
  EXPECT_TRUE(has(o.output, path("nowhere").string())) << o.output;
}

TEST_F(CameraCli, CaptureWritesALabelledSessionFromGeneratedScenes) {
  const auto session = path("captured");
  const Outcome o =
      run("capture --synthetic --synthetic-frames 5 --width 96 --height 72 --every 2 --out " +
          session.string() + " --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "captured a reference and 3 frames")) << o.output;
  const Session s = open_session(session);
  ASSERT_EQ(s.frames.size(), 3u);
  for (const auto& id : s.frames) EXPECT_TRUE(fs::exists(s.label(id))) << id;
  EXPECT_TRUE(has(o.output, "labelled 3 frames")) << o.output;
  // The labels found the hand: the reference really was the scene without it.
  const cv::Mat label = s.read_label(s.frames[0]);
  EXPECT_GT(cv::countNonZero(label == 128), 50);
  // A second capture into the same folder is refused.
  const Outcome again = run(
      "capture --synthetic --synthetic-frames 1 --width 96 --height 72 --out " + session.string());
  EXPECT_NE(again.status, 0);
  EXPECT_TRUE(has(again.output, "already holds a session")) << again.output;
}

TEST_F(CameraCli, CaptureTakesAFramePerKeyPress) {
  const auto session = path("keys");
  const std::string command = "printf '\\n\\n\\nq\\n' | " + std::string(HANDSEG_CLI) +
                              " capture --synthetic --synthetic-frames 6 --width 96 --height 72 "
                              "--keys --no-label --overwrite --out " +
                              session.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const Session s = open_session(session);
  EXPECT_EQ(s.frames.size(), 2u) << "one Enter for the reference, two for frames, then q";
}

#ifdef HANDSEG_HAS_OPENNI2
fs::path kinect_recording() {
  return fs::path(HANDSEG_SHARED_DATA) / "oni" / "Captured.oni";
}

TEST_F(CameraCli, LiveRunsThroughTheKinectRecording) {
  if (!fs::exists(kinect_recording()))
    GTEST_SKIP() << "real recording not found at " << kinect_recording() << ": skipped";
  const Outcome o =
      run("live " + model() + " --oni " + kinect_recording().string() + " --no-display --out " +
          path("live-oni").string() + " --video " + path("live.avi").string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(has(o.output, "4 frames in")) << o.output;
  EXPECT_TRUE(has(o.output, "treating depth as registered")) << o.output;
  EXPECT_TRUE(has(o.output, "mirrored; flipping it back")) << o.output;
  EXPECT_EQ(files_in(path("live-oni")), 4u);
  EXPECT_GT(fs::file_size(path("live.avi")), 1000u);
}

TEST_F(CameraCli, CaptureFromTheKinectRecording) {
  if (!fs::exists(kinect_recording()))
    GTEST_SKIP() << "real recording not found at " << kinect_recording() << ": skipped";
  const Outcome o =
      run("capture --oni " + kinect_recording().string() + " --out " + path("from-oni").string() +
          " --record " + path("again.oni").string() + " --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  const Session s = open_session(path("from-oni"));
  EXPECT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.read_frame(s.frames[0]).color.size(), cv::Size(640, 480));
  EXPECT_TRUE(fs::exists(path("again.oni")));
  const Outcome missing =
      run("live " + model() + " --oni " + path("missing.oni").string() + " --no-display");
  EXPECT_NE(missing.status, 0);
  EXPECT_TRUE(has(missing.output, "does not exist")) << missing.output;
}
#endif

}  // namespace
}  // namespace handseg

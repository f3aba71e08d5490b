// The camera-free grabbers and the session writer: frame order, ends, seeks, masks, and the
// folder they write reading back as a session.

#include <gtest/gtest.h>

#include <fstream>

#include "handseg/camera/folder_grabber.hpp"
#include "handseg/camera/synthetic_grabber.hpp"
#include "handseg/io/session_writer.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

SceneParameters small_scenes() {
  SceneParameters p;
  p.rows = 60;
  p.cols = 80;
  return p;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(SyntheticGrabber, GivesTheReferenceThenHandFramesThenEnds) {
  SyntheticGrabber grabber(small_scenes(), 3, 7);
  ASSERT_EQ(grabber.frame_count(), 4);
  EXPECT_FALSE(grabber.is_live());
  std::vector<GrabbedFrame> frames;
  while (auto g = grabber.next()) frames.push_back(*g);
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].index, static_cast<std::int64_t>(i));
    EXPECT_NO_THROW(validate(frames[i].frame));
    ASSERT_EQ(frames[i].mask.size(), frames[i].frame.color.size());
  }
  EXPECT_EQ(cv::countNonZero(frames[0].mask == 128), 0) << "the reference has no hand";
  EXPECT_GT(cv::countNonZero(frames[1].mask == 128), 0) << "the frames after it do";
  EXPECT_LT(frames[1].color_timestamp_us, frames[2].color_timestamp_us);
  EXPECT_FALSE(grabber.next()) << "stays at the end";

  grabber.seek(2);
  const auto again = grabber.next();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->index, 2);
  EXPECT_TRUE(same(again->frame.color, frames[2].frame.color));
  EXPECT_THROW(grabber.seek(4), Error);
  EXPECT_THROW(grabber.seek(-1), Error);
}

TEST(SyntheticGrabber, IsDeterministicFromItsSeed) {
  SyntheticGrabber a(small_scenes(), 1, 5), b(small_scenes(), 1, 5), c(small_scenes(), 1, 6);
  a.seek(1);
  b.seek(1);
  c.seek(1);
  const auto fa = a.next(), fb = b.next(), fc = c.next();
  EXPECT_TRUE(same(fa->frame.depth, fb->frame.depth));
  EXPECT_FALSE(same(fa->frame.depth, fc->frame.depth));
}

TEST(SessionWriter, WritesASessionThatReadsBackFrameByFrame) {
  testing::TemporaryFolder folder("session_writer");
  const auto session = folder.path() / "s01";
  SyntheticGrabber source(small_scenes(), 2, 3);
  std::vector<GrabbedFrame> frames;
  while (auto g = source.next()) frames.push_back(*g);
  {
    SessionWriter writer(session);
    writer.write_reference(frames[0].frame, {frames[0].frame.depth});
    EXPECT_EQ(writer.write_frame(frames[1].frame, {}, frames[1].mask), "000000");
    EXPECT_EQ(writer.write_frame(frames[2].frame), "000001");
    EXPECT_EQ(writer.frames_written(), 2);
  }
  EXPECT_TRUE(std::filesystem::exists(session / "reference_depth_1.png"));
  FolderGrabber folder_grabber(session);
  EXPECT_EQ(folder_grabber.frame_count(), 2);
  EXPECT_TRUE(same(folder_grabber.reference().depth, frames[0].frame.depth));
  const auto first = folder_grabber.next();
  ASSERT_TRUE(first);
  EXPECT_TRUE(same(first->frame.color, frames[1].frame.color));
  EXPECT_TRUE(same(first->frame.depth, frames[1].frame.depth));
  EXPECT_TRUE(same(first->mask, frames[1].mask));
  EXPECT_DOUBLE_EQ(first->frame.intrinsics.fx, frames[1].frame.intrinsics.fx);
  const auto second = folder_grabber.next();
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->mask.empty()) << "no mask was written for it";
  EXPECT_FALSE(folder_grabber.next());
  folder_grabber.seek(0);
  EXPECT_EQ(folder_grabber.next()->index, 0);

  // A second capture into the same folder is refused unless asked for.
  try {
    SessionWriter again(session);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already holds a session"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(SessionWriter(session, true));
}

TEST(FolderGrabber, NamesAFolderThatIsNoSession) {
  testing::TemporaryFolder folder("folder_grabber");
  try {
    FolderGrabber g(folder.path());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(folder.path().string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handseg

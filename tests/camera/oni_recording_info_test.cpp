// Reading a recording's own mirroring and registration properties without OpenNI.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "handseg/camera/oni_recording_info.hpp"
#include "handseg/core/error.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

// One integer-property record in the layout of OpenNI 1.0.0.x files (4-byte undo position).
std::string integer_property(std::uint32_t node, const std::string& name, std::uint64_t value) {
  std::string r = std::string("NIR") + '\0';
  auto put32 = [&](std::uint32_t v) { r.append(reinterpret_cast<const char*>(&v), 4); };
  put32(3);
  put32(node);
  put32(static_cast<std::uint32_t>(28 + name.size() + 1 + 12));
  put32(0);
  put32(0);
  put32(static_cast<std::uint32_t>(name.size() + 1));
  r += name;
  r += '\0';
  put32(8);
  r.append(reinterpret_cast<const char*>(&value), 8);
  return r;
}

fs::path write(const fs::path& folder, const std::string& name, const std::string& bytes) {
  const fs::path p = folder / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

TEST(OniRecordingInfo, ReadsTheCameraLevelProperties) {
  testing::TemporaryFolder folder("oni_info");
  const std::string header = std::string("NI10") + std::string(20, '\0');
  // The first value of a property counts; the device node's own Mirror = 0 does not hide the
  // streams' 1.
  const auto mirrored_registered =
      write(folder.path(), "a.oni",
            header + integer_property(1, "Mirror", 0) + integer_property(2, "Mirror", 1) +
                integer_property(2, "AlternativeViewPoint", 1) +
                integer_property(2, "AlternativeViewPoint", 0));
  const OniRecordingInfo a = read_oni_recording_info(mirrored_registered);
  EXPECT_EQ(a.mirrored, true);
  EXPECT_EQ(a.depth_registered, true);

  const OniRecordingInfo b = read_oni_recording_info(write(
      folder.path(), "b.oni",
      header + integer_property(2, "Mirror", 0) + integer_property(2, "AlternativeViewPoint", 0)));
  EXPECT_EQ(b.mirrored, false);
  EXPECT_EQ(b.depth_registered, false);

  // Nothing recorded: nothing claimed. A damaged record (wrong size field) is not read.
  std::string damaged = integer_property(2, "Mirror", 1);
  damaged[12] = 99;
  const OniRecordingInfo c =
      read_oni_recording_info(write(folder.path(), "c.oni", header + damaged));
  EXPECT_FALSE(c.mirrored);
  EXPECT_FALSE(c.depth_registered);
}

TEST(OniRecordingInfo, RejectsWhatIsNoRecording) {
  testing::TemporaryFolder folder("oni_info_bad");
  for (const std::string& bytes :
       {std::string(""), std::string("NI"), std::string("PNG and more")}) {
    const auto p = write(folder.path(), "x.oni", bytes);
    try {
      read_oni_recording_info(p);
      FAIL() << "expected an error for '" << bytes << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not an OpenNI recording"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(read_oni_recording_info(folder.path() / "missing.oni"), Error);
}

TEST(OniRecordingInfo, CountsTheStreamsWhoseDataHasBegun) {
  testing::TemporaryFolder folder("oni_begun");
  auto record = [](std::uint32_t type, std::uint32_t node) {
    std::string r = std::string("NIR") + '\0';
    for (const std::uint32_t v : {type, node, 28u, 0u, 0u, 0u})
      r.append(reinterpret_cast<const char*>(&v), 4);
    return r;
  };
  const std::string header = std::string("NI10") + std::string(20, '\0');
  EXPECT_EQ(oni_streams_begun(folder.path() / "missing.oni"), 0u);
  EXPECT_EQ(oni_streams_begun(write(folder.path(), "empty.oni", "")), 0u);
  // Properties (3) and "node state ready" (9) are not "node data begin" (8).
  const std::string started_one =
      header + integer_property(1, "Mirror", 1) + record(9, 1) + record(8, 1);
  EXPECT_EQ(oni_streams_begun(write(folder.path(), "one.oni", started_one)), 1u);
  EXPECT_EQ(
      oni_streams_begun(write(folder.path(), "two.oni", started_one + record(9, 2) + record(8, 2))),
      2u);
}

TEST(OniRecordingInfo, TheKinectRecordingIsMirroredAndRegistered) {
  const fs::path oni = fs::path(HANDSEG_SHARED_DATA) / "oni" / "Captured.oni";
  if (!fs::exists(oni)) GTEST_SKIP() << "real recording not found at " << oni << ": skipped";
  // What the data's README reports from looking at the frames, which OpenNI2 does not say.
  const OniRecordingInfo info = read_oni_recording_info(oni);
  EXPECT_EQ(info.mirrored, true);
  EXPECT_EQ(info.depth_registered, true);
  EXPECT_EQ(oni_streams_begun(oni), 2u);  // its depth and color streams
}

}  // namespace
}  // namespace handseg

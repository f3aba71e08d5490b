#include "handseg/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include "handseg/core/error.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t entries(const fs::path& folder) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(folder)) n += e.path().filename() != "." ? 1 : 0;
  return n;
}

}  // namespace

TEST(AtomicFile, ReplacesTheFileAndLeavesNothingElse) {
  testing::TemporaryFolder dir("atomic");
  const fs::path path = dir.path() / "m.model";
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  EXPECT_EQ(contents(path), "second");
  EXPECT_EQ(entries(dir.path()), 1u);
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::others_read, fs::perms::others_read);
  try {
    write_file_atomically(dir.path() / "no" / "folder.model", "x");
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

// A link at the target is replaced, not followed; one at the old fixed temporary name is never
// touched: the file it points to keeps its contents.
TEST(AtomicFile, FollowsNoLink) {
  testing::TemporaryFolder dir("atomic_links");
  const fs::path victim = dir.path() / "victim.txt";
  write_file_atomically(victim, "precious");
  fs::create_symlink(victim, dir.path() / "out.png");
  fs::create_symlink(victim, dir.path() / ".out.partial.png");
  fs::create_symlink(victim, dir.path() / ".out.png.partial-000000");
  write_file_atomically(dir.path() / "out.png", "new");
  EXPECT_EQ(contents(victim), "precious");
  EXPECT_FALSE(fs::is_symlink(dir.path() / "out.png"));
  EXPECT_EQ(contents(dir.path() / "out.png"), "new");
}

// Two writers of one file never leave it empty or mixed: it is always one whole version.
TEST(AtomicFile, ConcurrentWritersLeaveOneWholeVersion) {
  testing::TemporaryFolder dir("atomic_concurrent");
  const fs::path path = dir.path() / "shared.model";
  const std::string a(200000, 'a'), b(300000, 'b');
  auto writer = [&](const std::string& bytes) {
    for (int i = 0; i < 40; ++i) write_file_atomically(path, bytes);
  };
  std::thread first(writer, a), second(writer, b);
  bool whole = true;
  for (int i = 0; i < 200; ++i) {
    const std::string seen = contents(path);
    if (!seen.empty() && seen != a && seen != b) whole = false;
  }
  first.join();
  second.join();
  EXPECT_TRUE(whole) << "a reader saw a mixed or partial file";
  const std::string last = contents(path);
  EXPECT_TRUE(last == a || last == b);
  EXPECT_EQ(entries(dir.path()), 1u) << "no temporary left";
}

// A writer killed mid-write leaves the old file whole.
TEST(AtomicFile, AKilledWriterLeavesTheOldFile) {
  testing::TemporaryFolder dir("atomic_kill");
  const fs::path path = dir.path() / "big.model";
  write_file_atomically(path, "old");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string huge(std::size_t{1} << 30, 'x');  // a second or more to write
    write_file_atomically(path, huge);
    _exit(0);
  }
  usleep(300000);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  const std::string now = contents(path);
  EXPECT_TRUE(now == "old" || now.size() == (std::size_t{1} << 30))
      << "the file is " << now.size() << " bytes";
  // Its temporary is removed by a later write once it is an hour old; a younger one is kept
  // (it may be a live writer's).
  std::vector<fs::path> left;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().filename().string().rfind(".big.model.partial-", 0) == 0) left.push_back(e.path());
  std::ofstream(dir.path() / ".big.model.partial-young1") << "live";
  std::ofstream(dir.path() / ".big.model.partial-stale1")
      << "killed";  // as a killed writer leaves it
  left.push_back(dir.path() / ".big.model.partial-stale1");
  for (const fs::path& p : left)
    fs::last_write_time(p, fs::file_time_type::clock::now() - std::chrono::hours(2));
  write_file_atomically(path, "newer");
  for (const fs::path& p : left) EXPECT_FALSE(fs::exists(p)) << p;
  EXPECT_TRUE(fs::exists(dir.path() / ".big.model.partial-young1"));
}

// A write that the file system refuses names the file and the reason, and leaves nothing.
TEST(AtomicFile, AFailedWriteNamesTheReasonAndLeavesNothing) {
  testing::TemporaryFolder dir("atomic_full");
  const fs::path path = dir.path() / "frame.png";
  write_file_atomically(path, "old");
  // In a child: a file-size limit makes write() fail with EFBIG as a full disk does with ENOSPC.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_file_atomically(path, std::string(5000, 'x'));
    } catch (const Error& e) {
      const std::string message = e.what();
      _exit(message.find(path.string() + ": could not write the file: File too large") !=
                    std::string::npos
                ? 3
                : 4);
    }
    _exit(5);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "4: another message, 5: no error";
  EXPECT_EQ(contents(path), "old");
  EXPECT_EQ(entries(dir.path()), 1u) << "the temporary was removed";
}

}  // namespace handseg

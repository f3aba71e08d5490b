// Atomic file writes (core/atomic_file.hpp): mkstemp, write, fsync, rename, fsync the folder.

#include "handseg/core/atomic_file.hpp"

#include <opencv2/imgcodecs.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "handseg/core/error.hpp"

namespace handseg {

namespace {

[[noreturn]] void fail_with_errno(const std::filesystem::path& path, const char* what, int error) {
  detail::fail(path.string(), ": ", what, ": ", std::strerror(error));
}

// Writes all of `bytes` to `fd`, through interruptions and short writes.
int write_all(int fd, const char* bytes, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// Removes the temporaries of `path` that writers killed mid-write left behind: `.NAME.partial-*`
// not modified for an hour (a live writer's is younger), so that they do not pile up unseen.
void remove_stale_temporaries(const std::filesystem::path& folder, const std::string& name) {
  namespace fs = std::filesystem;
  const std::string prefix = "." + name + ".partial-";
  std::error_code ec;
  const auto cutoff = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() != prefix.size() + 6 || entry.compare(0, prefix.size(), prefix) != 0) continue;
    std::error_code ignored;
    if (it->is_regular_file(ignored) && !it->is_symlink(ignored) &&
        fs::last_write_time(it->path(), ignored) < cutoff)
      fs::remove(it->path(), ignored);
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    detail::fail(path.string(), ": the folder ", folder.string(), " does not exist");
  if (path.filename().empty()) detail::fail(path.string(), ": not a file name");
  remove_stale_temporaries(folder, path.filename().string());
  std::string name = (folder / ("." + path.filename().string() + ".partial-XXXXXX")).string();
  std::vector<char> buffer(name.begin(), name.end());
  buffer.push_back('\0');
  // mkstemp: a new name, created with O_CREAT | O_EXCL (a link planted there makes it fail, and
  // is never followed), mode 0600.
  const int fd = ::mkstemp(buffer.data());
  if (fd < 0) fail_with_errno(path, "cannot create a temporary file beside it", errno);
  const fs::path temporary(buffer.data());
  auto abandon = [&](const char* what, int error) {
    ::close(fd);
    ::unlink(temporary.c_str());
    fail_with_errno(path, what, error);
  };
  if (::fchmod(fd, 0644) != 0) abandon("cannot set the file's permissions", errno);
  if (const int error = write_all(fd, bytes.data(), bytes.size()))
    abandon("could not write the file", error);
  if (::fsync(fd) != 0) abandon("could not flush the file to the disk", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail_with_errno(path, "could not write the file", error);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail_with_errno(path, "could not rename the written file into place", error);
  }
  // The rename itself reaches the disk with the folder.
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder_fd >= 0) {
    ::fsync(folder_fd);
    ::close(folder_fd);
  }
}

void write_image_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  try {
    if (!cv::imencode(path.extension().string(), image, encoded))
      detail::fail(path.string(), ": could not encode the image as ", path.extension().string());
  } catch (const cv::Exception& e) {
    detail::fail(path.string(), ": could not encode the image: ", e.what());
  }
  write_file_atomically(path, std::string(encoded.begin(), encoded.end()));
}

}  // namespace handseg

// The session camera file (docs/dataset.md): a few "key: number" lines of YAML.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "handseg/core/atomic_file.hpp"
#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

// Read by hand rather than by cv::FileStorage: OpenCV 4.6's YAML parser loops forever on some
// damaged files (42 bytes found by fuzzing: "%YAML:1.0\n---%YAML:1.0\n--\n-\nfx: 504fx: 5.0"), and
// reads "abc" as 0. The file is ours: a "%YAML:1.0" line, a "---" line, "key: number" lines.
Intrinsics read_camera_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail(path.string(), ": cannot read the camera file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() > 65536) detail::fail(path.string(), ": the camera file is larger than 64 KiB");
  std::map<std::string, double> values;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    const std::string where = path.string() + ": line " + std::to_string(number);
    line = trimmed(line.substr(0, line.find('#')));
    if (line.empty() || (number == 1 && line.rfind("%YAML", 0) == 0) || line == "---") continue;
    const auto colon = line.find(':');
    const std::string key = trimmed(line.substr(0, colon));
    if (colon == std::string::npos || key.empty() ||
        key.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
      detail::fail(where, ": not a 'key: number' line");
    const std::string value = trimmed(line.substr(colon + 1));
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE)
      detail::fail(path.string(), ": ", key, " is not a number (line ", number, ")");
    if (!std::isfinite(v))
      detail::fail(path.string(), ": ", key, " is ", value, ", not a finite number");
    if (!values.emplace(key, v).second) detail::fail(path.string(), ": ", key, " is given twice");
  }
  auto get = [&](const char* key, bool required, double otherwise) {
    const auto it = values.find(key);
    if (it != values.end()) return it->second;
    if (required) detail::fail(path.string(), ": ", key, " is missing");
    return otherwise;
  };
  Intrinsics k;
  k.fx = get("fx", true, 0);
  k.fy = get("fy", true, 0);
  // A negative cx or cy (earlier versions wrote -1) is a principal point not known.
  if (const double cx = get("cx", false, -1); cx >= 0) k.cx = cx;
  if (const double cy = get("cy", false, -1); cy >= 0) k.cy = cy;
  if (!(k.fx > 0) || !(k.fy > 0)) detail::fail(path.string(), ": fx and fy must be positive");
  const double unit = get("depth_unit_mm", false, 1.0);
  if (unit != 1.0)
    detail::fail(path.string(), ": depth_unit_mm is ", unit,
                 "; only millimetre depth (1) is supported");
  return k;
}

void write_camera_file(const std::filesystem::path& session_folder, const Intrinsics& intrinsics) {
  std::ostringstream out;
  out.precision(17);
  out << "%YAML:1.0\n---\nfx: " << intrinsics.fx << "\nfy: " << intrinsics.fy << "\n";
  if (intrinsics.cx) out << "cx: " << *intrinsics.cx << "\n";
  if (intrinsics.cy) out << "cy: " << *intrinsics.cy << "\n";
  out << "depth_unit_mm: 1\n";
  write_file_atomically(session_folder / "camera.yml", out.str());
}

}  // namespace handseg

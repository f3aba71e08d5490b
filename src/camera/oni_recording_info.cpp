// Scanning an .oni file's integer-property records. The layout (OpenNI 1.x DataRecords):
// "NIR\0", record type (3 = integer property), node id, fields size, payload size, undo
// position (4 bytes in files of format 1.0.0.x, 8 in later ones), the property name as a
// length-prefixed NUL-terminated string, then the value size (8) and the 64-bit value. Both
// header sizes are tried; a candidate counts only when every field is consistent.

#include "handseg/camera/oni_recording_info.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <vector>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

constexpr std::uint32_t kIntegerProperty = 3, kNodeDataBegin = 8;

// The first 4 MiB of `path`, none if it cannot be opened. The property records come first and
// the frames after them: 4 MiB holds them in any recording.
std::optional<std::vector<unsigned char>> head_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<unsigned char> data(4 << 20);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  data.resize(static_cast<std::size_t>(in.gcount()));
  return data;
}

std::uint32_t u32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // recordings are little-endian, as is every machine OpenNI runs on
  return v;
}

struct IntegerProperty {
  std::uint32_t node = 0;
  std::string name;
  std::uint64_t value = 0;
};

// The integer property whose record starts at `p` (with `end` the end of the data), if any.
std::optional<IntegerProperty> parse_integer_property(const unsigned char* p,
                                                      const unsigned char* end) {
  if (end - p < 28 || u32(p + 4) != kIntegerProperty) return std::nullopt;
  const std::uint32_t fields_size = u32(p + 12);
  for (const std::size_t header : {std::size_t{28}, std::size_t{32}}) {
    if (static_cast<std::size_t>(end - p) < header + 4) continue;
    const std::uint32_t name_length = u32(p + header - 4);
    if (name_length < 2 || name_length > 64) continue;
    const std::size_t value_at = header + name_length;
    if (fields_size != value_at + 12 || static_cast<std::size_t>(end - p) < value_at + 12) continue;
    if (p[header + name_length - 1] != 0 || u32(p + value_at) != 8) continue;
    IntegerProperty property;
    property.node = u32(p + 8);
    property.name.assign(reinterpret_cast<const char*>(p + header), name_length - 1);
    std::memcpy(&property.value, p + value_at + 4, 8);
    return property;
  }
  return std::nullopt;
}

}  // namespace

OniRecordingInfo read_oni_recording_info(const std::filesystem::path& path) {
  const std::optional<std::vector<unsigned char>> head = head_of(path);
  if (!head) detail::fail(path.string(), ": cannot open the recording");
  const std::vector<unsigned char>& data = *head;
  if (data.size() < 4 || std::memcmp(data.data(), "NI10", 4) != 0)
    detail::fail(path.string(), ": not an OpenNI recording (an .oni file starts with 'NI10')");
  OniRecordingInfo info;
  // The first value of each (node, name): what the stream was when recording started.
  std::map<std::pair<std::uint32_t, std::string>, std::uint64_t> first;
  const unsigned char* end = data.data() + data.size();
  for (const unsigned char* p = data.data(); p + 4 <= end; ++p) {
    if (std::memcmp(p, "NIR", 4) != 0) continue;  // "NIR\0"
    if (const auto property = parse_integer_property(p, end))
      first.emplace(std::make_pair(property->node, property->name), property->value);
  }
  for (const auto& [key, value] : first) {
    if (key.second == "AlternativeViewPoint")
      info.depth_registered = info.depth_registered.value_or(false) || value != 0;
    if (key.second == "Mirror") info.mirrored = info.mirrored.value_or(false) || value != 0;
  }
  return info;
}

std::size_t oni_streams_begun(const std::filesystem::path& path) {
  const std::vector<unsigned char> data = head_of(path).value_or(std::vector<unsigned char>{});
  std::size_t begun = 0;
  // A record header: "NIR\0", type, node id, fields size, payload size (then the undo position).
  for (std::size_t at = 0; at + 20 <= data.size(); ++at)
    begun +=
        std::memcmp(data.data() + at, "NIR", 4) == 0 && u32(data.data() + at + 4) == kNodeDataBegin;
  return begun;
}

}  // namespace handseg

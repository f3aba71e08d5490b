#pragma once
// ColorPatch<Space>: the 27 values of a 3x3 patch in one color space (§3.2.1, (3.10)-(3.12)).

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/parallel.hpp"
#include "handseg/features/color_space.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

template <class Space>
inline constexpr std::uint16_t first_plane_of = 0;
template <>
inline constexpr std::uint16_t first_plane_of<RgbSpace> = plane::rgb;
template <>
inline constexpr std::uint16_t first_plane_of<HsvSpace> = plane::hsv;
template <>
inline constexpr std::uint16_t first_plane_of<LabSpace> = plane::lab;

/// Order (3.11): rows m-1, m, m+1; within a row columns n-1, n, n+1; per pixel the three
/// channels. Pixels outside the image replicate the border (docs/features.md).
template <class Space>
class ColorPatch {
 public:
  static constexpr std::size_t kSize = 27;
  std::size_t size() const { return kSize; }
  bool uses_depth(std::size_t = 0) const { return false; }
  const char* group_name(std::size_t = 0) const { return Space::name; }

  FeatureDescriptor descriptor(std::size_t i) const {
    FeatureDescriptor d;
    d.kind = FeatureDescriptor::Kind::PlaneSample;
    d.plane = static_cast<std::uint16_t>(first_plane_of<Space> + i % 3);
    d.dy = static_cast<std::int8_t>(static_cast<int>(i / 9) - 1);
    d.dx = static_cast<std::int8_t>(static_cast<int>((i / 3) % 3) - 1);
    return d;
  }

  /// "rgb[dy,dx].r": row and column offset of the patch pixel, then the channel.
  std::string name(std::size_t i) const {
    const FeatureDescriptor d = descriptor(i);
    return std::string(Space::name) + "[" + std::to_string(d.dy) + "," + std::to_string(d.dx) +
           "]." + Space::channels[i % 3];
  }

  /// The space's values of an 8-bit BGR color, as float.
  static std::array<float, 3> converted(const cv::Vec3b& bgr) {
    const ColorTriplet c = Space::convert(bgr[2] / 255.0, bgr[1] / 255.0, bgr[0] / 255.0);
    return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
  }

  /// Computes the space's three planes when any of them is needed, over `area` (or all).
  void prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
               const std::optional<cv::Rect>& area = std::nullopt) const {
    constexpr std::uint16_t first = first_plane_of<Space>;
    if (!needed[first] && !needed[first + 1] && !needed[first + 2]) return;
    cv::Mat* planes = &out.planes[first];
    for (int c = 0; c < 3; ++c)
      create_plane(out, static_cast<std::uint16_t>(first + c), frame.color.size());
    const cv::Rect a = area_to_prepare(frame, area);
    // Blocks of rows, each with a cache of its own in the workspace (no allocation after the
    // first frame, none on the caller's stack).
    const auto rows = static_cast<std::size_t>(a.height);
    const std::size_t blocks = std::max<std::size_t>(
        1, std::min<std::size_t>(rows, 4 * static_cast<std::size_t>(resolve_threads(threads))));
    std::vector<std::vector<ConvertedColor>>& caches = out.color_caches[first / 3];
    if (Space::costly && caches.size() < blocks)
      caches.resize(blocks, std::vector<ConvertedColor>(ColorCache::kEntries));
    parallel_for(blocks, threads, [&](std::size_t b) {
      const std::size_t begin = rows * b / blocks, end = rows * (b + 1) / blocks;
      ColorCache cache(Space::costly ? caches[b].data() : nullptr);
      for (int y = a.y + static_cast<int>(begin); y < a.y + static_cast<int>(end); ++y) {
        const cv::Vec3b* bgr = frame.color.ptr<cv::Vec3b>(y);
        float* p0 = planes[0].ptr<float>(y);
        float* p1 = planes[1].ptr<float>(y);
        float* p2 = planes[2].ptr<float>(y);
        for (int x = a.x; x < a.x + a.width; ++x) {
          const std::array<float, 3> c = cache.of(bgr[x]);
          p0[x] = c[0];
          p1[x] = c[1];
          p2[x] = c[2];
        }
      }
    });
    for (int c = 0; c < 3; ++c) out.ready.set(first + c);
  }

 private:
  // Neighbouring pixels often share a color: on two Kinect frames 56 and 59 % of the pixels
  // found theirs among the last 4096 distinct ones; with 16384 entries 58 % of a generated
  // frame's (41 % with 4096; it has 44,478 distinct colors). A direct-mapped cache of converted
  // colors skips the conversion (CIELAB's three cube roots, HSV's divisions) and gives the same
  // values. RGB's conversion is a division: no cache.
  class ColorCache {
   public:
    static constexpr int kBits = 14;
    static constexpr std::size_t kEntries = std::size_t{1} << kBits;
    explicit ColorCache(ConvertedColor* entries) : entries_(entries) {}

    std::array<float, 3> of(const cv::Vec3b& bgr) {
      if constexpr (!Space::costly) {
        return converted(bgr);
      } else {
        const std::uint32_t key =
            std::uint32_t{bgr[0]} | std::uint32_t{bgr[1]} << 8 | std::uint32_t{bgr[2]} << 16;
        ConvertedColor& e =
            entries_[(key * 2654435761u) >> (32 - kBits)];  // Knuth's multiplicative hash
        if (e.key != key) {
          e.key = key;
          e.value = converted(bgr);
        }
        return e.value;
      }
    }

   private:
    ConvertedColor* entries_;  // kEntries of them; unused for RGB
  };
};

}  // namespace handseg

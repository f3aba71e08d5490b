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

  /// The space's values of an 8-bit BGR color, as float: the planes' values.
  static std::array<float, 3> converted(const cv::Vec3b& bgr) {
    std::array<float, 3> c{};
    Space::convert_row(bgr.val, 1, &c[0], &c[1], &c[2]);
    return c;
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
    parallel_ranges(
        static_cast<std::size_t>(a.height), threads, [&](std::size_t begin, std::size_t end) {
          for (int y = a.y + static_cast<int>(begin); y < a.y + static_cast<int>(end); ++y)
            Space::convert_row(frame.color.ptr<std::uint8_t>(y) + 3 * a.x, a.width,
                               planes[0].ptr<float>(y) + a.x, planes[1].ptr<float>(y) + a.x,
                               planes[2].ptr<float>(y) + a.x);
        });
    for (int c = 0; c < 3; ++c) out.ready.set(first + c);
  }
};

}  // namespace handseg

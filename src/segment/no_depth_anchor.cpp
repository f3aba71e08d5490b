// Anchoring a no-depth forest's votes on the hand pixels with depth (no_depth_anchor.hpp).

#include "segment/no_depth_anchor.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg::detail {
namespace {

double pixel_cm2(std::uint16_t z_mm, const AnchorCamera& c) {
  const double z = static_cast<double>(z_mm);
  return (z / c.fx) * (z / c.fy) / 100.0;  // mm^2 -> cm^2
}

}  // namespace

void anchor_no_depth_mask(cv::Mat& mask, const cv::Mat& depth, const AnchorCamera& camera,
                          const cv::Rect& area) {
  if (area.empty()) return;
  cv::Mat labels;
  const int regions = cv::connectedComponents(mask(area), labels, 8, CV_32S);
  std::vector<double> surface(static_cast<std::size_t>(regions), 0.0);
  for (int y = 0; y < area.height; ++y) {
    const auto* l = labels.ptr<std::int32_t>(y);
    const auto* d = depth.ptr<std::uint16_t>(area.y + y) + area.x;
    for (int x = 0; x < area.width; ++x)
      if (l[x] > 0 && is_valid_depth(d[x]))
        surface[static_cast<std::size_t>(l[x])] += pixel_cm2(d[x], camera);
  }
  const double without_depth = std::max(camera.min_cm2, camera.min_region_cm2);
  for (int y = 0; y < area.height; ++y) {
    const auto* l = labels.ptr<std::int32_t>(y);
    const auto* d = depth.ptr<std::uint16_t>(area.y + y) + area.x;
    auto* m = mask.ptr<std::uint8_t>(area.y + y) + area.x;
    for (int x = 0; x < area.width; ++x)
      if (l[x] > 0 && surface[static_cast<std::size_t>(l[x])] <
                          (is_valid_depth(d[x]) ? camera.min_region_cm2 : without_depth))
        m[x] = 0;
  }
}

void anchorable_no_depth(const cv::Mat& depth, const cv::Mat& main, const cv::Rect& area,
                         cv::Mat& candidates) {
  candidates.create(depth.size(), CV_8U);
  if (area.empty()) return;
  cv::Mat out = candidates(area);
  const cv::Mat missing = depth(area) <= kInvalidDepthMm;
  const cv::Mat hand_with_depth = ~missing & (main(area) != 0);
  cv::Mat touching;  // pixels without depth next to a hand pixel with depth (8-neighbourhood)
  cv::dilate(hand_with_depth, touching, cv::Mat());
  touching &= missing;
  cv::Mat labels;
  const int regions = cv::connectedComponents(missing, labels, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(regions), 0);
  for (int y = 0; y < area.height; ++y) {
    const auto* t = touching.ptr<std::uint8_t>(y);
    const auto* l = labels.ptr<std::int32_t>(y);
    for (int x = 0; x < area.width; ++x)
      if (t[x]) keep[static_cast<std::size_t>(l[x])] = 1;
  }
  for (int y = 0; y < area.height; ++y) {
    const auto* l = labels.ptr<std::int32_t>(y);
    auto* c = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < area.width; ++x) c[x] = l[x] > 0 && keep[static_cast<std::size_t>(l[x])];
  }
}

void anchor_no_depth_votes(cv::Mat& votes, const cv::Mat& depth, const AnchorCamera& camera,
                           const cv::Rect& area) {
  if (area.empty()) return;
  const int w = area.width, h = area.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // The area's pixels in one row-major run each.
  const cv::Mat area_votes = votes(area).clone(), area_depth = depth(area).clone();
  const auto* vote = area_votes.ptr<std::uint8_t>();
  const auto* z_mm = area_depth.ptr<std::uint16_t>();
  auto vote_at = [&](std::size_t i) { return vote[i]; };
  auto depth_at = [&](std::size_t i) { return z_mm[i]; };
  // The pixels by votes, highest first (a counting sort); votes 0 are never hand.
  std::vector<std::uint32_t> start(257, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[256 - vote_at(i)];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order[next[255 - vote_at(i)]++] = static_cast<std::uint32_t>(i);
  }
  // Regions of [votes >= level] grow as the level falls: a union-find over the pixels added so
  // far. A region's pixels of each kind (0: with depth, 1: without) wait in a list until the
  // region holds the surface that kind needs, then all take the level at which it did; a pixel
  // joining a region that already holds it takes its own.
  constexpr std::int32_t kAbsent = -1;
  const double needed[2] = {camera.min_region_cm2, std::max(camera.min_cm2, camera.min_region_cm2)};
  std::vector<std::int32_t> parent(n, kAbsent), size(n, 1), next(n, kAbsent);
  std::vector<std::int32_t> head[2], tail[2];
  std::vector<std::uint8_t> reached[2];
  for (int k = 0; k < 2; ++k) {
    head[k].assign(n, kAbsent);
    tail[k].assign(n, kAbsent);
    reached[k].assign(n, 0);
  }
  std::vector<double> surface(n, 0.0);
  std::vector<std::uint8_t> level_of(n, 0);
  auto find = [&](std::int32_t i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      auto& p = parent[static_cast<std::size_t>(i)];
      p = parent[static_cast<std::size_t>(p)];  // path halving
      i = p;
    }
    return i;
  };
  // Releases the waiting pixels of `root`'s region of each kind whose need it now meets.
  auto settle = [&](std::size_t root, std::uint8_t level) {
    for (int k = 0; k < 2; ++k) {
      reached[k][root] = reached[k][root] || surface[root] >= needed[k];
      if (!reached[k][root]) continue;
      for (std::int32_t i = head[k][root]; i != kAbsent; i = next[static_cast<std::size_t>(i)])
        level_of[static_cast<std::size_t>(i)] = level;
      head[k][root] = tail[k][root] = kAbsent;
    }
  };
  auto unite = [&](std::int32_t a, std::int32_t b, std::uint8_t level) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (size[ua] < size[ub]) std::swap(ua, ub);
    parent[ub] = static_cast<std::int32_t>(ua);
    size[ua] += size[ub];
    surface[ua] += surface[ub];
    for (int k = 0; k < 2; ++k) {
      reached[k][ua] = reached[k][ua] || reached[k][ub];
      if (head[k][ub] == kAbsent) continue;  // b's waiting pixels join a's list
      if (head[k][ua] == kAbsent) {
        head[k][ua] = head[k][ub];
      } else {
        next[static_cast<std::size_t>(tail[k][ua])] = head[k][ub];
      }
      tail[k][ua] = tail[k][ub];
    }
    settle(ua, level);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    const std::uint8_t level = vote_at(i);
    if (level == 0) break;
    const auto u = static_cast<std::size_t>(i);
    const auto ii = static_cast<std::int32_t>(i);
    parent[u] = ii;
    const std::uint16_t z = depth_at(i);
    const int kind = is_valid_depth(z) ? 0 : 1;
    if (kind == 0) surface[u] = pixel_cm2(z, camera);
    head[kind][u] = tail[kind][u] = ii;
    settle(u, level);
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int ny = y - 1; ny <= y + 1; ++ny)
      for (int nx = x - 1; nx <= x + 1; ++nx) {
        if ((nx == x && ny == y) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const auto j = static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) +
                       static_cast<std::size_t>(nx);
        if (parent[j] != kAbsent) unite(ii, static_cast<std::int32_t>(j), level);
      }
  }
  for (std::size_t i = 0; i < n; ++i)
    votes.at<std::uint8_t>(area.y + static_cast<int>(i / w), area.x + static_cast<int>(i % w)) =
        level_of[i];
}

}  // namespace handseg::detail

// Regions of hand kept by their surface with depth: the least hand, and the no-depth anchor
// (no_depth_anchor.hpp).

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
                           const cv::Rect& area, RegionScratch* scratch) {
  if (area.empty()) return;
  RegionScratch own;
  RegionScratch& r = scratch ? *scratch : own;
  const int w = area.width, h = area.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // The area's pixels in one row-major run each.
  votes(area).copyTo(r.votes);
  depth(area).copyTo(r.depth);
  const auto* vote = r.votes.ptr<std::uint8_t>();
  const auto* z_mm = r.depth.ptr<std::uint16_t>();
  // The pixels with votes by votes, highest first, by index within a level (a counting sort);
  // votes 0 are never hand.
  std::vector<std::uint32_t> start(257, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[256 - vote[i]];
  std::partial_sum(start.begin(), start.end(), start.begin());
  const std::size_t voted = start[255];
  std::vector<std::uint32_t>& order = r.order;
  order.resize(voted);
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (vote[i] > 0) order[next[255 - vote[i]]++] = static_cast<std::uint32_t>(i);
  }
  // Regions of [votes >= level] grow as the level falls: a union-find over the pixels added so
  // far. A region's pixels of each kind (0: with depth, 1: without) wait in a list until the
  // region holds the surface that kind needs, then all take the level at which it did; a pixel
  // joining a region that already holds it takes its own. A pixel's entry is written when it
  // is added (pixels without votes are never read), and a neighbour is added before the pixel
  // when it has more votes, or as many and a smaller index.
  constexpr std::int32_t kAbsent = -1;
  const double needed[2] = {camera.min_region_cm2, std::max(camera.min_cm2, camera.min_region_cm2)};
  using Entry = RegionScratch::Entry;
  if (r.entries.size() < n) r.entries.resize(n);
  Entry* e = r.entries.data();
  auto find = [&](std::int32_t i) {
    while (e[i].parent != i) {
      e[i].parent = e[e[i].parent].parent;  // path halving
      i = e[i].parent;
    }
    return i;
  };
  // Releases the waiting pixels of `root`'s region of each kind whose need it now meets.
  auto settle = [&](Entry& root, std::uint8_t level) {
    for (int k = 0; k < 2; ++k) {
      root.reached[k] = root.reached[k] || root.surface >= needed[k];
      if (!root.reached[k]) continue;
      for (std::int32_t i = root.head[k]; i != kAbsent; i = e[i].next) e[i].level = level;
      root.head[k] = root.tail[k] = kAbsent;
    }
  };
  auto unite = [&](std::int32_t a, std::int32_t b, std::uint8_t level) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (e[a].size < e[b].size) std::swap(a, b);
    Entry &ra = e[a], &rb = e[b];
    rb.parent = a;
    ra.size += rb.size;
    ra.surface += rb.surface;
    for (int k = 0; k < 2; ++k) {
      ra.reached[k] = ra.reached[k] || rb.reached[k];
      if (rb.head[k] == kAbsent) continue;  // b's waiting pixels join a's list
      if (ra.head[k] == kAbsent) {
        ra.head[k] = rb.head[k];
      } else {
        e[ra.tail[k]].next = rb.head[k];
      }
      ra.tail[k] = rb.tail[k];
    }
    settle(ra, level);
  };
  for (std::size_t k = 0; k < voted; ++k) {
    const auto ii = static_cast<std::int32_t>(order[k]);
    const std::uint8_t level = vote[ii];
    Entry& u = e[ii];
    const std::uint16_t z = z_mm[ii];
    const int kind = is_valid_depth(z) ? 0 : 1;
    u.surface = kind == 0 ? pixel_cm2(z, camera) : 0.0;
    u.parent = ii;
    u.size = 1;
    u.next = kAbsent;
    u.level = 0;
    u.head[1 - kind] = u.tail[1 - kind] = kAbsent;
    u.head[kind] = u.tail[kind] = ii;
    u.reached[0] = u.reached[1] = 0;
    settle(u, level);
    const int x = ii % w, y = ii / w;
    for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, h - 1); ++ny)
      for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, w - 1); ++nx) {
        const std::int32_t j = ny * w + nx;
        if (j != ii && (vote[j] > level || (vote[j] == level && j < ii))) unite(ii, j, level);
      }
  }
  for (std::size_t k = 0; k < voted; ++k) {
    const std::uint32_t i = order[k];
    votes.at<std::uint8_t>(area.y + static_cast<int>(i / static_cast<std::uint32_t>(w)),
                           area.x + static_cast<int>(i % static_cast<std::uint32_t>(w))) =
        e[i].level;
  }
}

}  // namespace handseg::detail

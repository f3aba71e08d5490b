// The depth's offset against the color and its correction
// (handseg/features/depth_registration.hpp).

#include "handseg/features/depth_registration.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

// A jump between neighbours with depth of more than this share of the nearer one is an edge: an
// object's outline against what lies behind it, where color changes too.
constexpr double kEdgeJump = 0.1;
// The edge pixels an estimate reads at most, spread over the frame: enough for a clear peak, few
// enough to keep it a few milliseconds.
constexpr std::size_t kMaxEdgeSamples = 8192;

int search_radius(const Frame& frame, double reference_focal_px) {
  return std::max(1, static_cast<int>(std::lround(kDepthOffsetSearchPx * frame.intrinsics.fx /
                                                  reference_focal_px)));
}

// Pixels on either side of a depth jump, at least `margin` from the border, into s.edges.
void depth_edges(const cv::Mat& depth, int margin, DepthOffsetScratch& s) {
  auto jumps = [](int a, int b) {
    return a > kInvalidDepthMm && b > kInvalidDepthMm &&
           std::abs(a - b) > kEdgeJump * std::min(a, b);
  };
  s.edge.create(depth.size(), CV_8U);
  s.edge.setTo(0);
  for (int y = margin; y < depth.rows - margin; ++y) {
    const auto* row = depth.ptr<std::uint16_t>(y);
    const auto* below = depth.ptr<std::uint16_t>(y + 1);
    auto* mark = s.edge.ptr<std::uint8_t>(y);
    auto* mark_below = s.edge.ptr<std::uint8_t>(y + 1);
    for (int x = margin; x < depth.cols - margin; ++x) {
      if (jumps(row[x], row[x + 1])) mark[x] = mark[x + 1] = 1;
      if (jumps(row[x], below[x])) mark[x] = mark_below[x] = 1;
    }
  }
  const cv::Rect inside(margin, margin, depth.cols - 2 * margin, depth.rows - 2 * margin);
  cv::findNonZero(s.edge(inside), s.edges);
  for (cv::Point& p : s.edges) p += inside.tl();
  if (s.edges.size() > kMaxEdgeSamples) {  // spread over the frame, in place (k * n / m >= k)
    const std::size_t n = s.edges.size();
    for (std::size_t k = 0; k < kMaxEdgeSamples; ++k) s.edges[k] = s.edges[k * n / kMaxEdgeSamples];
    s.edges.resize(kMaxEdgeSamples);
  }
}

// The color's gradient magnitude (of the 3x3 Sobel derivatives of the lightly smoothed gray
// image), into s.gradient.
void color_gradient(const cv::Mat& bgr, DepthOffsetScratch& s) {
  cv::cvtColor(bgr, s.gray, cv::COLOR_BGR2GRAY);
  s.gray.convertTo(s.smooth, CV_32F);
  cv::GaussianBlur(s.smooth, s.smooth, {0, 0}, 1.0);  // so that sensor noise makes no edges
  cv::Sobel(s.smooth, s.gx, CV_32F, 1, 0);
  cv::Sobel(s.smooth, s.gy, CV_32F, 0, 1);
  cv::magnitude(s.gx, s.gy, s.gradient);
}

// The value at `share` of the sorted values (nearest rank, rounded away from the middle).
int percentile(std::vector<int> v, double share) {
  std::sort(v.begin(), v.end());
  const double at = share * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(share < 0.5 ? std::floor(at) : std::ceil(at));
  return v[k];
}

}  // namespace

std::optional<DepthOffset> estimate_depth_offset(const Frame& frame, double reference_focal_px,
                                                 DepthOffsetScratch* scratch) {
  if (frame.color.type() != CV_8UC3 || frame.depth.type() != CV_16UC1 ||
      frame.color.size() != frame.depth.size() || frame.color.empty())
    detail::fail(
        "depth registration: the frame needs 8-bit BGR color and 16-bit depth of one "
        "size");
  if (!(frame.intrinsics.fx > 0) || !(reference_focal_px > 0))
    detail::fail("depth registration: the frame's focal length is unknown");
  const int r = search_radius(frame, reference_focal_px);
  if (frame.depth.rows <= 2 * r + 2 || frame.depth.cols <= 2 * r + 2) return std::nullopt;
  DepthOffsetScratch own;
  DepthOffsetScratch& s = scratch ? *scratch : own;
  depth_edges(frame.depth, r + 1, s);
  if (s.edges.size() < kMinDepthEdgePixels) return std::nullopt;
  color_gradient(frame.color, s);
  // Each edge pixel as an index into the gradient, so that a shift is one offset for all.
  const int stride = static_cast<int>(s.gradient.step1());
  // Counted from (r, r) up and left of each, so that every shift's base lies inside the gradient
  // (the edges keep a margin of r + 1).
  s.at.clear();
  for (const cv::Point& p : s.edges) s.at.push_back((p.y - r) * stride + p.x - r);
  const float* g = s.gradient.ptr<float>();
  const int side = 2 * r + 1;
  s.score.assign(static_cast<std::size_t>(side * side), 0.0);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const float* base = g + (r - dy) * stride + (r - dx);
      float sum = 0.0f;
      for (const int i : s.at) sum += base[i];
      s.score[static_cast<std::size_t>((dy + r) * side + dx + r)] = sum;
    }
  const auto best = std::max_element(s.score.begin(), s.score.end());
  const auto at = static_cast<int>(best - s.score.begin());
  const double best_score = *best;
  std::nth_element(s.score.begin(), s.score.begin() + s.score.size() / 2, s.score.end());
  const double median = s.score[s.score.size() / 2];
  DepthOffset o{at % side - r, at / side - r, median > 0 ? best_score / median : 0.0,
                s.edges.size()};
  if (!(o.contrast >= kMinDepthOffsetContrast)) return std::nullopt;
  return o;
}

std::optional<DepthRegistration> registration_of(std::vector<cv::Point> offsets) {
  if (offsets.size() < 10) return std::nullopt;
  std::vector<int> xs, ys;
  for (const cv::Point& p : offsets) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  return DepthRegistration{percentile(xs, 0.1), percentile(xs, 0.9), percentile(ys, 0.1),
                           percentile(ys, 0.9)};
}

bool is_valid_depth_registration(const DepthRegistration& r) {
  auto within = [](int v) { return std::abs(v) <= kDepthOffsetSearchPx; };
  return r.min_dx <= r.max_dx && r.min_dy <= r.max_dy && within(r.min_dx) && within(r.max_dx) &&
         within(r.min_dy) && within(r.max_dy);
}

cv::Point registration_shift(const Frame& frame, const DepthRegistration& r,
                             double reference_focal_px, DepthOffsetScratch* scratch) {
  const std::optional<DepthOffset> o = estimate_depth_offset(frame, reference_focal_px, scratch);
  if (!o) return {0, 0};
  // The range at the frame's focal length, and the offset brought to its nearest edge.
  const double scale = frame.intrinsics.fx / reference_focal_px;
  auto back_into = [&](int v, int lo, int hi) {
    const int low = static_cast<int>(std::floor(lo * scale)),
              high = static_cast<int>(std::ceil(hi * scale));
    return std::clamp(v, low, high) - v;
  };
  return {back_into(o->dx, r.min_dx, r.max_dx), back_into(o->dy, r.min_dy, r.max_dy)};
}

std::string describe_registration_shift(cv::Point shift) {
  return "the depth lies further off the color than in the model's training frames; segmented "
         "with it moved " +
         std::to_string(shift.x) + " px right and " + std::to_string(shift.y) +
         " px down (is the camera's depth registered to its color? docs/features.md)";
}

cv::Mat shifted_depth(const cv::Mat& depth, cv::Point by) {
  if (by == cv::Point(0, 0)) return depth;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, by.x, 0, 1, by.y);
  cv::Mat shifted;
  cv::warpAffine(depth, shifted, m, depth.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                 cv::Scalar(0));
  return shifted;
}

}  // namespace handseg

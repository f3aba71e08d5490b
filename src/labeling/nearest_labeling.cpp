// Ground truth from the nearest object (docs/labeling.md).

#include "handseg/labeling/nearest_labeling.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

LabelingResult label_nearest(const cv::Mat& depth, const Intrinsics& camera,
                             const NearestLabelingParameters& p) {
  if (depth.type() != CV_16UC1 || depth.empty())
    detail::fail("nearest labeling: the depth must be 16-bit single-channel (mm)");
  if (!camera.has_focal_length())
    detail::fail("nearest labeling: the camera's focal length is unknown (camera.yml)");
  if (!(p.band_mm > 0 && p.seed_band_mm > 0 && p.seed_band_mm <= p.band_mm && p.radius_m > 0 &&
        p.median_px >= 1 && p.median_px % 2 == 1 && p.median_px <= 5))
    detail::fail(
        "nearest labeling: the band, seed band and radius must be positive (seed band <= band), "
        "the median 1, 3 or 5 px");
  LabelingResult result;
  result.mask = cv::Mat(depth.size(), CV_8U, cv::Scalar(mask_value::non_skin));
  result.mask.setTo(mask_value::invalid, depth <= p.invalid_mm);
  cv::Mat smooth;
  cv::medianBlur(depth, smooth, p.median_px);
  std::uint16_t nearest = std::numeric_limits<std::uint16_t>::max();
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* s = smooth.ptr<std::uint16_t>(y);
    const std::uint16_t* d = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (s[x] > p.invalid_mm && d[x] > p.invalid_mm) nearest = std::min(nearest, s[x]);
  }
  if (nearest == std::numeric_limits<std::uint16_t>::max())
    return result;  // no valid depth: no hand
  const cv::Point2d principal = camera.principal_point(depth.size());
  const double cx = principal.x, cy = principal.y;
  auto point = [&](int x, int y, std::uint16_t d) {
    const double z = d / 1000.0;
    return cv::Point3d((x - cx) * z / camera.fx, (y - cy) * z / camera.fy, z);
  };
  auto is_seed = [&](int x, int y) {
    const std::uint16_t d = depth.at<std::uint16_t>(y, x), s = smooth.at<std::uint16_t>(y, x);
    return d > p.invalid_mm && s > p.invalid_mm && std::abs(double(d) - nearest) <= p.seed_band_mm;
  };
  cv::Point3d centre(0, 0, 0);
  std::size_t seeds = 0;
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      if (is_seed(x, y)) {
        centre += point(x, y, depth.at<std::uint16_t>(y, x));
        ++seeds;
      }
  centre *= 1.0 / static_cast<double>(seeds);
  cv::Mat candidate(depth.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < depth.rows; ++y) {
    const std::uint16_t* d = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (d[x] > p.invalid_mm && d[x] <= nearest + p.band_mm &&
          cv::norm(point(x, y, d[x]) - centre) <= p.radius_m)
        candidate.at<std::uint8_t>(y, x) = 1;
  }
  cv::Mat labels;
  const int count = cv::connectedComponents(candidate, labels, 8, CV_32S);
  result.blobs = count - 1;
  std::vector<std::size_t> seeds_in(static_cast<std::size_t>(count), 0),
      area(static_cast<std::size_t>(count), 0);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const int l = labels.at<int>(y, x);
      ++area[static_cast<std::size_t>(l)];
      if (l > 0 && is_seed(x, y)) ++seeds_in[static_cast<std::size_t>(l)];
    }
  int hand = 0, largest = 0;
  for (int j = 1; j < count; ++j) {
    if (hand == 0 ||
        seeds_in[static_cast<std::size_t>(j)] > seeds_in[static_cast<std::size_t>(hand)])
      hand = j;
    if (largest == 0 || area[static_cast<std::size_t>(j)] > area[static_cast<std::size_t>(largest)])
      largest = j;
  }
  if (hand == 0) return result;
  result.nearest_is_largest = hand == largest;
  result.kept = 1;
  result.mask.setTo(mask_value::skin, labels == hand);
  result.hand_area_px = static_cast<double>(area[static_cast<std::size_t>(hand)]);
  return result;
}

}  // namespace handseg

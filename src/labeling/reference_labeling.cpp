// Ground truth from a reference frame (§3.1).

#include "handseg/labeling/reference_labeling.hpp"

#include <opencv2/imgproc.hpp>

#include "handseg/core/error.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

LabelingResult label_from_reference(const cv::Mat& reference, const cv::Mat& frame,
                                    const LabelingParameters& p) {
  if (reference.type() != CV_16UC1 || frame.type() != CV_16UC1)
    detail::fail("labeling: reference and frame depth must be 16-bit single-channel (mm)");
  if (reference.size() != frame.size())
    detail::fail("labeling: the reference is ", reference.cols, "x", reference.rows,
                 " but the frame is ", frame.cols, "x", frame.rows,
                 " (they must come from the same camera)");
  LabelingResult result;
  cv::Mat mask(frame.size(), CV_8U, cv::Scalar(mask_value::non_skin));
  cv::Mat candidate(frame.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < frame.rows; ++y) {
    const std::uint16_t* r = reference.ptr<std::uint16_t>(y);
    const std::uint16_t* f = frame.ptr<std::uint16_t>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < frame.cols; ++x) {
      if (r[x] <= p.invalid_mm || f[x] <= p.invalid_mm) {
        m[x] = mask_value::invalid;  // (3.2)
      } else if (static_cast<double>(r[x]) - static_cast<double>(f[x]) >= p.difference_mm) {
        candidate.at<std::uint8_t>(y, x) = 1;  // (3.3)
      }
    }
  }
  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(candidate, labels, stats, centroids, 8, CV_32S);
  result.blobs = count - 1;
  if (result.blobs > 0) {
    // (3.5)-(3.6): closer blobs weigh more.
    std::vector<double> inverse_area(static_cast<std::size_t>(count), 0.0);
    for (int y = 0; y < frame.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const std::uint16_t* f = frame.ptr<std::uint16_t>(y);
      for (int x = 0; x < frame.cols; ++x)
        if (l[x] > 0) inverse_area[static_cast<std::size_t>(l[x])] += 1.0 / f[x];
    }
    int hand = 1, largest = 1;
    for (int j = 1; j < count; ++j) {
      if (inverse_area[static_cast<std::size_t>(j)] > inverse_area[static_cast<std::size_t>(hand)])
        hand = j;
      if (stats.at<int>(j, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA))
        largest = j;
    }
    result.nearest_is_largest = hand == largest;
    // (3.7): distance of every pixel to the hand blob; a blob's minimum is its contour's distance.
    cv::Mat outside = labels != hand, distance;
    cv::distanceTransform(outside, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    std::vector<double> nearest(static_cast<std::size_t>(count), 1e18);
    for (int y = 0; y < frame.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const float* d = distance.ptr<float>(y);
      for (int x = 0; x < frame.cols; ++x)
        if (l[x] > 0)
          nearest[static_cast<std::size_t>(l[x])] =
              std::min(nearest[static_cast<std::size_t>(l[x])], double(d[x]));
    }
    std::vector<bool> keep(static_cast<std::size_t>(count), false);
    for (int j = 1; j < count; ++j)
      keep[static_cast<std::size_t>(j)] =
          j == hand || (stats.at<int>(j, cv::CC_STAT_AREA) >= p.min_blob_area_px &&
                        nearest[static_cast<std::size_t>(j)] <= p.max_blob_distance_px);
    for (int y = 0; y < frame.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      std::uint8_t* m = mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < frame.cols; ++x)
        if (l[x] > 0 && keep[static_cast<std::size_t>(l[x])]) {
          m[x] = mask_value::skin;  // (3.8)
          result.hand_area_px += 1;
        }
    }
    for (int j = 1; j < count; ++j) result.kept += keep[static_cast<std::size_t>(j)];
  }
  result.mask = mask;
  return result;
}

}  // namespace handseg

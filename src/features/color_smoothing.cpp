// Gaussian smoothing of a frame's colors (handseg/features/color_smoothing.hpp).

#include "handseg/features/color_smoothing.hpp"

#include <opencv2/imgproc.hpp>

namespace handseg {

cv::Mat smoothed_colors(const cv::Mat& bgr, double sigma_px) {
  cv::Mat out;
  cv::GaussianBlur(bgr, out, cv::Size(), sigma_px, sigma_px, cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace handseg

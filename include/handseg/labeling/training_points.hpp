#pragma once
// Training points of one image (§3.3.1): a number of skin and non-skin pixels drawn
// uniformly among the labelled pixels (with valid depth, when a depth image is given: models
// that read depth never vote on invalid depth), from the whole image or a RoI.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace handseg {

struct TrainingPointParameters {
  std::size_t skin = 1000;
  std::size_t non_skin = 1000;
};

struct TrainingPoints {
  std::vector<cv::Point> pixels;
  std::vector<std::uint8_t> labels;  // 1 skin, 0 non-skin
  std::size_t skin_available = 0;
  std::size_t non_skin_available = 0;
};

/// Draws without replacement (reproducible from `seed`); where fewer are available, takes all.
TrainingPoints draw_training_points(const cv::Mat& mask, const cv::Mat& depth,
                                    const TrainingPointParameters& parameters, std::uint64_t seed,
                                    const std::optional<cv::Rect>& roi = std::nullopt);

}  // namespace handseg

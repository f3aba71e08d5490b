// Training points per image (§3.3.1).

#include "handseg/labeling/training_points.hpp"

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/core/random.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {

TrainingPoints draw_training_points(const cv::Mat& mask, const cv::Mat& depth,
                                    const TrainingPointParameters& p, std::uint64_t seed,
                                    const std::optional<cv::Rect>& roi) {
  if (mask.type() != CV_8UC1 ||
      (!depth.empty() && (depth.type() != CV_16UC1 || mask.size() != depth.size())))
    detail::fail(
        "training points: the mask must be CV_8U and the depth (if given) CV_16U of the same size");
  const cv::Rect area =
      roi ? (*roi & cv::Rect(0, 0, mask.cols, mask.rows)) : cv::Rect(0, 0, mask.cols, mask.rows);
  std::vector<cv::Point> skin, non_skin;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      if (!depth.empty() && !is_valid_depth(depth.at<std::uint16_t>(y, x))) continue;
      const std::uint8_t m = mask.at<std::uint8_t>(y, x);
      if (m == mask_value::skin) skin.emplace_back(x, y);
      if (m == mask_value::non_skin) non_skin.emplace_back(x, y);
    }
  TrainingPoints out;
  out.skin_available = skin.size();
  out.non_skin_available = non_skin.size();
  Random random(seed);
  auto take = [&](const std::vector<cv::Point>& from, std::size_t wanted, std::uint8_t label) {
    std::size_t needed = std::min(wanted, from.size());
    for (std::size_t i = 0; i < from.size() && needed > 0; ++i)
      if (random.below(from.size() - i) < needed) {  // selection sampling: uniform, in scan order
        out.pixels.push_back(from[i]);
        out.labels.push_back(label);
        --needed;
      }
  };
  take(skin, p.skin, 1);
  take(non_skin, p.non_skin, 0);
  return out;
}

}  // namespace handseg

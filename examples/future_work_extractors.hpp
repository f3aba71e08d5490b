#pragma once
// Two extractors written outside the library: the features §6.1 of the thesis proposes as
// future work. docs/custom-features.md walks through them; examples/custom_features.cpp trains
// with them beside the 229 (as run-time extractors, handseg::make_extractor), and
// examples/compose_features.cpp composes them at compile time (FeatureSet<...>). Plain classes:
// the extractor concept of handseg/features/extractor_of.hpp asks for no base class.
//
// - GaborEnergy ("gabor_energy"): per scale i, the sum over the 8 orientations of |Re| and,
//   apart, of |Im| of the Gabor responses (3.18): 6 features, computed from the built-in
//   Gabor planes.
// - ColorStatistics ("color_statistics"): the mean and the standard deviation of R, G and B
//   (in [0, 1]) over a (2h+1) x (2h+1) patch around the pixel, the frame's edge replicated:
//   6 features. The patch half size h is the extractor's parameter, saved in the model file.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "handseg/core/parallel.hpp"
#include "handseg/features/extractor.hpp"
#include "handseg/features/extractor_catalog.hpp"
#include "handseg/features/extractor_of.hpp"
#include "handseg/features/gabor_bank.hpp"

namespace future_work {

class GaborEnergy {
 public:
  std::string name() const { return "gabor_energy"; }
  std::uint32_t version() const { return 1; }
  std::size_t plane_count() const { return 2 * handseg::GaborBank::kScales; }
  std::size_t size() const { return plane_count(); }
  // "gabor_energy.s1.re": scale i as the thesis counts it, the sum of |Re| (or |Im|).
  std::string feature_name(std::size_t k) const {
    return name() + ".s" + std::to_string(k / 2 + 1) + (k % 2 ? ".im" : ".re");
  }
  handseg::PlaneMask inputs() const {
    handseg::PlaneMask gabor;
    for (std::size_t i = 0; i < handseg::GaborBank::kSize; ++i)
      gabor.set(handseg::plane::gabor + i);
    return gabor;
  }

  void prepare(const handseg::ExtractorPlanes& planes) const {
    const cv::Rect a = planes.area();
    constexpr int orientations = handseg::GaborBank::kOrientations;
    handseg::parallel_for(static_cast<std::size_t>(a.height), planes.threads(), [&](std::size_t r) {
      const int y = a.y + static_cast<int>(r);
      for (std::size_t k = 0; k < plane_count(); ++k) {
        const int scale = static_cast<int>(k / 2);
        const int part = static_cast<int>(k % 2);
        float* out = planes.output(k).ptr<float>(y);
        for (int x = a.x; x < a.x + a.width; ++x) out[x] = 0.f;
        // Gabor plane of (scale, orientation, part) in the order of (3.17).
        for (int o = 0; o < orientations; ++o) {
          const auto id = static_cast<std::uint16_t>(handseg::plane::gabor +
                                                     2 * (scale * orientations + o) + part);
          const float* in = planes.input(id).ptr<float>(y);
          for (int x = a.x; x < a.x + a.width; ++x) out[x] += std::abs(in[x]);
        }
      }
    });
  }
};

class ColorStatistics {
 public:
  explicit ColorStatistics(int half_size = 2) : half_size_(half_size) {
    if (half_size < 1 || half_size > 32)
      throw handseg::Error("color_statistics: a patch half size of " + std::to_string(half_size) +
                           " is not in [1, 32]");
  }
  /// Reads its saved parameters: "half_size=H".
  static std::shared_ptr<const handseg::Extractor> from_saved(std::uint32_t version,
                                                              const std::string& parameters) {
    if (version != 1)
      throw handseg::Error("color_statistics version " + std::to_string(version) +
                           " is not known (this program has 1)");
    const std::string key = "half_size=";
    if (parameters.compare(0, key.size(), key) != 0)
      throw handseg::Error("color_statistics: parameters '" + parameters +
                           "' are not 'half_size=H'");
    return handseg::make_extractor(ColorStatistics(std::stoi(parameters.substr(key.size()))));
  }

  std::string name() const { return "color_statistics"; }
  std::uint32_t version() const { return 1; }
  std::string parameters() const { return "half_size=" + std::to_string(half_size_); }
  std::size_t plane_count() const { return 6; }
  std::size_t size() const { return 6; }
  // "color_statistics.5x5.mean.r", then .std.
  std::string feature_name(std::size_t k) const {
    const std::string patch = std::to_string(2 * half_size_ + 1);
    return name() + "." + patch + "x" + patch + (k < 3 ? ".mean." : ".std.") + "rgb"[k % 3];
  }
  int reach() const { return half_size_; }

  // Integer sums of the 8-bit channels over each patch (cv::integral of the area with its edge
  // replicated): exact, so a RoI's values equal the whole frame's bit for bit.
  void prepare(const handseg::ExtractorPlanes& planes) const {
    const cv::Rect a = planes.area();
    const int h = half_size_;
    cv::Mat padded, sum, squares;
    cv::copyMakeBorder(planes.frame().color(a), padded, h, h, h, h, cv::BORDER_REPLICATE);
    cv::integral(padded, sum, squares, CV_64F, CV_64F);
    const double n = (2.0 * h + 1) * (2.0 * h + 1);
    handseg::parallel_for(static_cast<std::size_t>(a.height), planes.threads(), [&](std::size_t r) {
      const int y =
          static_cast<int>(r);  // a row of the area; (x, y) + (2h+1) is the patch's far corner
      const int s = 2 * h + 1;
      for (int c = 0; c < 3; ++c) {
        const int channel = 2 - c;  // BGR in the frame, R, G, B in the features
        float* mean = planes.output(c).ptr<float>(a.y + y) + a.x;
        float* deviation = planes.output(3 + c).ptr<float>(a.y + y) + a.x;
        for (int x = 0; x < a.width; ++x) {
          auto box = [&](const cv::Mat& m) {
            return m.at<cv::Vec3d>(y + s, x + s)[channel] - m.at<cv::Vec3d>(y, x + s)[channel] -
                   m.at<cv::Vec3d>(y + s, x)[channel] + m.at<cv::Vec3d>(y, x)[channel];
          };
          const double m = box(sum) / n;
          const double variance = std::max(0.0, box(squares) / n - m * m);
          mean[x] = static_cast<float>(m / 255.0);
          deviation[x] = static_cast<float>(std::sqrt(variance) / 255.0);
        }
      }
    });
  }

 private:
  int half_size_;
};

/// A catalog with both, for loading models trained with them.
inline handseg::ExtractorCatalog catalog() {
  handseg::ExtractorCatalog c;
  c.add("gabor_energy",
        [](std::uint32_t version, const std::string&) -> std::shared_ptr<const handseg::Extractor> {
          if (version != 1)
            throw handseg::Error("gabor_energy version " + std::to_string(version) +
                                 " is not known (this program has 1)");
          return handseg::make_extractor(GaborEnergy());
        });
  c.add("color_statistics", ColorStatistics::from_saved);
  return c;
}

}  // namespace future_work

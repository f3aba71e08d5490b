#pragma once
// Data shared by the benchmarks: a 640x480 RGB-D frame and a 229-column table with a learnable
// rule, both made in code so that every run measures the same thing.

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <cmath>

#include "handseg/core/frame.hpp"
#include "handseg/core/random.hpp"
#include "handseg/forest/feature_matrix.hpp"

namespace handseg::bench {

inline Frame vga_frame() {
  Random random(42);
  Frame f;
  f.color.create(480, 640, CV_8UC3);
  f.depth.create(480, 640, CV_16UC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const double shade = 0.5 + 0.5 * std::sin(x * 0.05) * std::cos(y * 0.03);
      f.color.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(60 + 100 * shade + random.below(20)),
                    static_cast<uchar>(90 + 80 * shade + random.below(20)),
                    static_cast<uchar>(120 + 100 * shade + random.below(20)));
      f.depth.at<std::uint16_t>(y, x) =
          random.uniform() < 0.03 ? 0
                                  : static_cast<std::uint16_t>(700 + 300 * shade + random.below(5));
    }
  return f;
}

/// rows x 229 features; the label is a noisy rule on 12 of them (with an interaction), the rest
/// are noise or weakly related, so trees grow deep as on real pixels.
struct Table {
  FeatureMatrix x;
  Labels y;
};

inline Table pixel_like_table(std::size_t rows, std::uint64_t seed) {
  constexpr std::size_t d = 229;
  Random random(seed);
  Table t{FeatureMatrix(rows, d), Labels(rows)};
  for (std::size_t r = 0; r < rows; ++r) {
    double score = 0.0;
    double latent = random.normal();
    for (std::size_t c = 0; c < d; ++c) {
      double v = random.normal();
      if (c % 19 == 0) v = 0.7 * v + 0.7 * latent;  // correlated block
      if (c < 81) v = std::floor(v * 40.0) / 40.0;  // color-like: few distinct values
      t.x.column(c)[r] = static_cast<float>(v);
      if (c < 12) score += (c % 2 ? 1.0 : -0.8) * v;
    }
    score += 1.5 * (t.x.column(3)[r] > 0.0) * (t.x.column(150)[r] > 0.3);
    if (random.uniform() < 0.08) score = -score;
    t.y[r] = score > 0.2 ? 1 : 0;
  }
  return t;
}

inline double f1_score(const std::vector<std::uint8_t>& predicted_skin, const Labels& y) {
  double tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    tp += predicted_skin[i] && y[i];
    fp += predicted_skin[i] && !y[i];
    fn += !predicted_skin[i] && y[i];
  }
  return tp > 0 ? 2 * tp / (2 * tp + fp + fn) : 0.0;
}

inline cv::Mat row_major(const FeatureMatrix& x) {
  cv::Mat m(static_cast<int>(x.rows), static_cast<int>(x.cols), CV_32F);
  for (std::size_t c = 0; c < x.cols; ++c)
    for (std::size_t r = 0; r < x.rows; ++r)
      m.at<float>(static_cast<int>(r), static_cast<int>(c)) = x.column(c)[r];
  return m;
}

/// OpenCV's forest with the settings closest to the thesis's (Tab. 3.6).
inline cv::Ptr<cv::ml::RTrees> train_rtrees(const FeatureMatrix& x, const Labels& y) {
  auto rtrees = cv::ml::RTrees::create();
  rtrees->setMaxDepth(20);
  rtrees->setMinSampleCount(10);
  rtrees->setActiveVarCount(15);
  rtrees->setCalculateVarImportance(false);
  rtrees->setRegressionAccuracy(0);
  rtrees->setUseSurrogates(false);
  rtrees->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, 60, 0));
  cv::Mat labels(static_cast<int>(y.size()), 1, CV_32S);
  for (std::size_t i = 0; i < y.size(); ++i) labels.at<int>(static_cast<int>(i)) = y[i];
  rtrees->train(cv::ml::TrainData::create(row_major(x), cv::ml::ROW_SAMPLE, labels));
  return rtrees;
}

}  // namespace handseg::bench

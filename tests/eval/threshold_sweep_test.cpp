#include "handseg/eval/threshold_sweep.hpp"

#include <gtest/gtest.h>

namespace handseg {

// A 1 x 6 image worked by hand, 4 trees.
TEST(ThresholdSweep, F1ForEveryThreshold) {
  const cv::Mat votes = (cv::Mat_<std::uint8_t>(1, 6) << 4, 3, 1, 2, 0, 4);
  const cv::Mat mask = (cv::Mat_<std::uint8_t>(1, 6) << 128, 128, 128, 255, 255, 0);
  const VoteHistogram h = count_votes(votes, mask, 4);
  // t = 0: predicted skin {4,3,1,2}: TP 3, FP 1, FN 0 -> 6/7. t = 1: TP 2 (4,3), FP 1 (2), FN 1 ->
  // 4/6. t = 2: TP 2, FP 0, FN 1 -> 4/5. t = 3: TP 1 -> 2/4. t = 4: nothing -> 0.
  EXPECT_DOUBLE_EQ(h.f1(0), 6.0 / 7);
  EXPECT_DOUBLE_EQ(h.f1(1), 4.0 / 6);
  EXPECT_DOUBLE_EQ(h.f1(2), 4.0 / 5);
  EXPECT_DOUBLE_EQ(h.f1(3), 2.0 / 4);
  EXPECT_DOUBLE_EQ(h.f1(4), 0.0);
  EXPECT_DOUBLE_EQ(h.precision(1), 2.0 / 3);
  EXPECT_DOUBLE_EQ(h.recall(1), 2.0 / 3);
  // Inside an area only.
  EXPECT_DOUBLE_EQ(count_votes(votes, mask, 4, cv::Rect(0, 0, 2, 1)).f1(2), 1.0);
}

TEST(ThresholdSweep, MeanPooledAndTheBestThreshold) {
  ThresholdSweep s;
  s.trees = 4;
  s.images.push_back(count_votes((cv::Mat_<std::uint8_t>(1, 4) << 4, 4, 0, 0),
                                 (cv::Mat_<std::uint8_t>(1, 4) << 128, 128, 255, 255), 4));
  // An image without skin: 1 when nothing is predicted, else 0.
  s.images.push_back(count_votes((cv::Mat_<std::uint8_t>(1, 4) << 2, 0, 0, 0),
                                 (cv::Mat_<std::uint8_t>(1, 4) << 255, 255, 255, 255), 4));
  const auto mean = s.mean_f1();
  EXPECT_DOUBLE_EQ(mean[1], (1.0 + 0.0) / 2);
  EXPECT_DOUBLE_EQ(mean[2], (1.0 + 1.0) / 2);
  EXPECT_EQ(s.best_threshold(), 2);
  EXPECT_DOUBLE_EQ(s.pooled_f1()[1], 2.0 * 2 / (2 * 2 + 1));
}

}  // namespace handseg

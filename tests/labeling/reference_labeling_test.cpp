#include "handseg/labeling/reference_labeling.hpp"

#include <gtest/gtest.h>

#include "handseg/core/error.hpp"

namespace handseg {
namespace {

cv::Mat flat(std::uint16_t depth) {
  return cv::Mat(200, 300, CV_16UC1, cv::Scalar(depth));
}

}  // namespace

TEST(ReferenceLabeling, TheRuleOfSpecSection6) {
  const cv::Mat reference = flat(1000);
  cv::Mat frame = flat(1000);
  frame(cv::Rect(100, 100, 20, 20)).setTo(900);  // the hand: 400 px at 0.9 m
  frame(cv::Rect(125, 100, 10, 10)).setTo(950);  // 100 px, 5 px from it: joins
  frame(cv::Rect(100, 125, 5, 5)).setTo(950);    // 25 px < A_min, near: dropped
  frame(cv::Rect(250, 20, 12, 12)).setTo(950);   // 144 px, far away: dropped
  frame(cv::Rect(10, 10, 4, 4)).setTo(995);      // 5 mm in front: below tau, not a candidate
  frame.at<std::uint16_t>(150, 150) = 0;         // invalid in the frame
  cv::Mat ref = reference.clone();
  ref.at<std::uint16_t>(160, 160) = 5;  // invalid in the reference
  const LabelingResult r = label_from_reference(ref, frame);
  EXPECT_EQ(r.blobs, 4);
  EXPECT_EQ(r.kept, 2);
  EXPECT_DOUBLE_EQ(r.hand_area_px, 500);
  EXPECT_EQ(r.mask.at<std::uint8_t>(110, 110), 128);
  EXPECT_EQ(r.mask.at<std::uint8_t>(105, 130), 128);
  EXPECT_EQ(r.mask.at<std::uint8_t>(127, 102), 255);
  EXPECT_EQ(r.mask.at<std::uint8_t>(25, 255), 255);
  EXPECT_EQ(r.mask.at<std::uint8_t>(12, 12), 255);
  EXPECT_EQ(r.mask.at<std::uint8_t>(150, 150), 0);
  EXPECT_EQ(r.mask.at<std::uint8_t>(160, 160), 0);
  EXPECT_TRUE(r.nearest_is_largest);
}

// (3.5)-(3.6): a nearer blob outweighs a larger one by inverse-depth area.
TEST(ReferenceLabeling, NearerBlobsWeighMore) {
  cv::Mat frame = flat(2000);
  frame(cv::Rect(10, 10, 20, 20)).setTo(1800);   // 400 px at 1.8 m: C = 0.22
  frame(cv::Rect(200, 100, 18, 18)).setTo(500);  // 324 px at 0.5 m: C = 0.65, the hand
  const LabelingResult r = label_from_reference(flat(2000), frame);
  EXPECT_EQ(r.mask.at<std::uint8_t>(105, 205), 128);
  EXPECT_EQ(r.mask.at<std::uint8_t>(15, 15), 255);
  EXPECT_FALSE(r.nearest_is_largest);
}

TEST(ReferenceLabeling, RejectsMismatchedInputs) {
  EXPECT_THROW(label_from_reference(flat(1000), cv::Mat(100, 300, CV_16UC1, cv::Scalar(900))),
               Error);
  EXPECT_THROW(label_from_reference(flat(1000), cv::Mat(200, 300, CV_32F, cv::Scalar(900))), Error);
  const LabelingResult nothing = label_from_reference(flat(1000), flat(1000));
  EXPECT_EQ(nothing.blobs, 0);
  EXPECT_EQ(cv::countNonZero(nothing.mask != 255), 0);
}

}  // namespace handseg

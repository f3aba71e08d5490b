// GaborBank::prepare_grid and prepare_where: the responses at a grid's pixels and at marked
// pixels equal the whole frame's there (up to the transforms' rounding), and no other pixel
// of the planes is written.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "handseg/core/error.hpp"
#include "handseg/core/random.hpp"
#include "handseg/features/gabor_bank.hpp"
#include "support/test_frames.hpp"

namespace handseg {
namespace {

PlaneMask every_gabor_plane() {
  PlaneMask all;
  for (std::uint16_t p = plane::gabor; p < plane::count; ++p) all.set(p);
  return all;
}

// The whole frame's planes, and a workspace whose Gabor planes hold NaN and none ready.
struct Planes {
  PreparedFrame whole, partial;
};

Planes planes_of(const GaborBank& bank, const Frame& frame) {
  Planes p;
  bank.prepare(frame, every_gabor_plane(), p.whole, 2);
  bank.prepare(frame, every_gabor_plane(), p.partial, 2);
  for (std::uint16_t id = plane::gabor; id < plane::count; ++id)
    p.partial.planes[id].setTo(std::numeric_limits<float>::quiet_NaN());
  p.partial.ready.reset();
  return p;
}

// Every Gabor plane of `partial` equals `whole`'s where `expected` is non-zero (1e-5 of the
// value, as the transforms are from the direct convolution) and is NaN elsewhere.
void expect_values_only_at(const Planes& p, const cv::Mat& expected, const std::string& what) {
  int compared = 0;
  for (std::uint16_t id = plane::gabor; id < plane::count; ++id) {
    const cv::Mat& got = p.partial.planes[id];
    const cv::Mat& want = p.whole.planes[id];
    for (int y = 0; y < got.rows; ++y)
      for (int x = 0; x < got.cols; ++x) {
        const float g = got.at<float>(y, x);
        if (!expected.at<std::uint8_t>(y, x)) {
          ASSERT_TRUE(std::isnan(g))
              << what << ": plane " << id << " written at " << x << ", " << y;
          continue;
        }
        const float v = want.at<float>(y, x);
        ASSERT_NEAR(g, v, 1e-5 * std::max(1.0f, std::abs(v)))
            << what << ": plane " << id << " at " << x << ", " << y;
        ++compared;
      }
  }
  EXPECT_GT(compared, 0) << what << ": a test that can fail";
  EXPECT_FALSE(p.partial.ready.any()) << what << ": the planes are not whole, so not ready";
}

cv::Mat grid_of(cv::Size size, const cv::Rect& area, int step) {
  cv::Mat grid = cv::Mat::zeros(size, CV_8U);
  for (int y = area.y; y < area.br().y; y += step)
    for (int x = area.x; x < area.br().x; x += step) grid.at<std::uint8_t>(y, x) = 1;
  return grid;
}

TEST(GaborAtPixels, TheGridsResponsesAreTheWholeFramesAtItsPixels) {
  const GaborBank bank;
  const Frame vga = testing::random_frame(480, 640, 21);
  const Frame small = testing::random_frame(97, 131, 22);
  struct Case {
    const Frame* frame;
    cv::Rect area;
    int step;
  };
  for (const Case& c :
       {Case{&vga, cv::Rect(0, 0, 640, 480), 8}, Case{&small, cv::Rect(0, 0, 131, 97), 4},
        Case{&small, cv::Rect(17, 5, 80, 91), 2}, Case{&small, cv::Rect(40, 30, 91, 67), 6},
        Case{&small, cv::Rect(-5, 90, 300, 50), 16}}) {
    Planes p = planes_of(bank, *c.frame);
    ASSERT_TRUE(bank.prepare_grid(*c.frame, every_gabor_plane(), p.partial, 2, c.area, c.step));
    const cv::Rect inside = c.area & cv::Rect(0, 0, c.frame->cols(), c.frame->rows());
    std::ostringstream what;
    what << "step " << c.step << ", area " << c.area;
    expect_values_only_at(p, grid_of(c.frame->color.size(), inside, c.step), what.str());
  }
}

TEST(GaborAtPixels, AGridNoFastTransformFoldsOntoComputesNothing) {
  const GaborBank bank;
  const Frame frame = testing::random_frame(60, 80, 23);
  Planes p = planes_of(bank, frame);
  // No fast side of either transform (FFTW's 2^a, 3 2^a, 5 2^a, 240, 672, 1344; OpenCV's
  // 2^a 3^b 5^c) is a multiple of 11.
  EXPECT_FALSE(
      bank.prepare_grid(frame, every_gabor_plane(), p.partial, 1, cv::Rect(0, 0, 80, 60), 11));
  for (std::uint16_t id = plane::gabor; id < plane::count; ++id) {
    cv::Mat written = p.partial.planes[id] == p.partial.planes[id];  // false for NaN
    EXPECT_EQ(cv::countNonZero(written), 0) << "plane " << id;
  }
  EXPECT_THROW(bank.prepare_grid(frame, every_gabor_plane(), p.partial, 1, cv::Rect(0, 0, 8, 8), 0),
               Error);
}

TEST(GaborAtPixels, TheResponsesWhereAskedAreTheWholeFramesThere) {
  const GaborBank bank;
  const Frame frame = testing::random_frame(240, 320, 24);
  Random random(25);
  cv::Mat scattered = cv::Mat::zeros(frame.color.size(), CV_8U);
  for (int i = 0; i < 300; ++i)
    scattered.at<std::uint8_t>(static_cast<int>(random.below(240)),
                               static_cast<int>(random.below(320))) = 1;
  cv::Mat gathered = cv::Mat::zeros(frame.color.size(), CV_8U);
  cv::rectangle(gathered, cv::Rect(100, 60, 90, 120), cv::Scalar(255), 3);  // a boundary
  gathered(cv::Rect(0, 0, 7, 5)).setTo(1);                                  // corners and edges
  gathered(cv::Rect(316, 230, 4, 10)).setTo(1);
  gathered(cv::Rect(150, 239, 60, 1)).setTo(1);
  for (const cv::Rect area : {cv::Rect(0, 0, 320, 240), cv::Rect(50, 40, 200, 150)}) {
    Planes p = planes_of(bank, frame);
    for (const cv::Mat* where : {&scattered, &gathered}) {  // the second from cached spectra too
      bank.prepare_where(frame, every_gabor_plane(), p.partial, 2, *where, area);
    }
    cv::Mat expected = cv::Mat::zeros(frame.color.size(), CV_8U);
    expected(area).setTo(1, (scattered | gathered)(area));
    // Strips hold more of the area's pixels than asked: those written are the whole frame's
    // too, and are set to NaN again; outside the area nothing is written.
    for (std::uint16_t id = plane::gabor; id < plane::count; ++id) {
      cv::Mat& got = p.partial.planes[id];
      for (int y = area.y; y < area.br().y; ++y)
        for (int x = area.x; x < area.br().x; ++x) {
          float& g = got.at<float>(y, x);
          if (expected.at<std::uint8_t>(y, x) || std::isnan(g)) continue;
          const float v = p.whole.planes[id].at<float>(y, x);
          ASSERT_NEAR(g, v, 1e-5 * std::max(1.0f, std::abs(v))) << "plane " << id;
          g = std::numeric_limits<float>::quiet_NaN();
        }
    }
    std::ostringstream what;
    what << "area " << area;
    expect_values_only_at(p, expected, what.str());
  }
}

TEST(GaborAtPixels, StripsWriteOnlyInsideTheArea) {
  const GaborBank bank;
  const Frame frame = testing::random_frame(90, 120, 26);
  Planes p = planes_of(bank, frame);
  const cv::Mat everywhere = cv::Mat::ones(frame.color.size(), CV_8U);
  const cv::Rect area(30, 20, 50, 40);
  bank.prepare_where(frame, every_gabor_plane(), p.partial, 2, everywhere, area);
  cv::Mat expected = cv::Mat::zeros(frame.color.size(), CV_8U);
  expected(area).setTo(1);
  expect_values_only_at(p, expected, "a rectangle");
  EXPECT_THROW(bank.prepare_where(frame, every_gabor_plane(), p.partial, 2,
                                  cv::Mat::ones(10, 10, CV_8U), area),
               Error)
      << "a mask of another size";
  EXPECT_THROW(bank.prepare_where(frame, every_gabor_plane(), p.partial, 2,
                                  cv::Mat::ones(frame.color.size(), CV_32F), area),
               Error)
      << "a mask of another type";
}

}  // namespace
}  // namespace handseg

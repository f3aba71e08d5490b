#pragma once
// Comparing the planes of prepared frames, for tests of what changes a frame before its planes.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handseg/features/prepared_frame.hpp"

namespace handseg::testing {

struct PlanesCompared {
  int compared = 0;  // planes ready in `a`
  int changed = 0;   // of those, how many differ from `c`'s
};

/// Expects every plane ready in `a` to be ready in `b` with the same values, and counts how many
/// of them differ from those of `c`.
inline PlanesCompared expect_planes_equal(const PreparedFrame& a, const PreparedFrame& b,
                                          const PreparedFrame& c) {
  PlanesCompared out;
  for (std::size_t id = 0; id < a.planes.size(); ++id) {
    if (!a.ready[id]) continue;
    EXPECT_TRUE(b.ready[id]) << "plane " << id;
    if (!b.ready[id]) continue;
    EXPECT_EQ(cv::norm(a.planes[id], b.planes[id], cv::NORM_INF), 0.0) << "plane " << id;
    ++out.compared;
    out.changed += cv::norm(a.planes[id], c.planes[id], cv::NORM_INF) > 0;
  }
  return out;
}

}  // namespace handseg::testing

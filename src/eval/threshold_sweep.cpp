// Threshold evaluation (§4, (4.2)-(4.7)).

#include "handseg/eval/threshold_sweep.hpp"

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"

namespace handseg {
namespace {

struct Counts {
  double tp = 0, fp = 0, fn = 0;
};

Counts counts_at(const VoteHistogram& h, int t) {
  Counts c;
  for (std::size_t v = 0; v < h.skin.size(); ++v) {
    if (static_cast<int>(v) > t) {
      c.tp += static_cast<double>(h.skin[v]);
      c.fp += static_cast<double>(h.non_skin[v]);
    } else {
      c.fn += static_cast<double>(h.skin[v]);
    }
  }
  return c;
}

double f1_of(const Counts& c) {
  if (c.tp + c.fn == 0) return c.fp == 0 ? 1.0 : 0.0;
  return 2 * c.tp / (2 * c.tp + c.fp + c.fn);
}

}  // namespace

double VoteHistogram::f1(int t) const {
  return f1_of(counts_at(*this, t));
}
double VoteHistogram::precision(int t) const {
  const Counts c = counts_at(*this, t);
  return c.tp + c.fp > 0 ? c.tp / (c.tp + c.fp) : 1.0;
}
double VoteHistogram::recall(int t) const {
  const Counts c = counts_at(*this, t);
  return c.tp + c.fn > 0 ? c.tp / (c.tp + c.fn) : 1.0;
}

VoteHistogram count_votes(const cv::Mat& votes, const cv::Mat& mask, int trees,
                          const cv::Rect& area) {
  if (votes.type() != CV_8UC1 || mask.type() != CV_8UC1 || votes.size() != mask.size())
    detail::fail("evaluation: votes and mask must be CV_8U of the same size");
  const cv::Rect full(0, 0, mask.cols, mask.rows);
  const cv::Rect r = area.area() > 0 ? (area & full) : full;
  VoteHistogram h;
  h.skin.assign(static_cast<std::size_t>(trees) + 1, 0);
  h.non_skin.assign(static_cast<std::size_t>(trees) + 1, 0);
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const std::uint8_t m = mask.at<std::uint8_t>(y, x);
      if (m == 0) continue;
      const int v = std::min<int>(votes.at<std::uint8_t>(y, x), trees);
      (m == 128 ? h.skin : h.non_skin)[static_cast<std::size_t>(v)] += 1;
    }
  return h;
}

std::vector<double> ThresholdSweep::mean_f1() const {
  std::vector<double> out(static_cast<std::size_t>(trees) + 1, 0.0);
  if (images.empty()) return out;
  for (int t = 0; t <= trees; ++t) {
    double sum = 0;
    for (const auto& h : images) sum += h.f1(t);
    out[static_cast<std::size_t>(t)] = sum / static_cast<double>(images.size());
  }
  return out;
}

namespace {
VoteHistogram pooled(const ThresholdSweep& s) {
  VoteHistogram all;
  all.skin.assign(static_cast<std::size_t>(s.trees) + 1, 0);
  all.non_skin.assign(static_cast<std::size_t>(s.trees) + 1, 0);
  for (const auto& h : s.images)
    for (std::size_t v = 0; v < all.skin.size(); ++v) {
      all.skin[v] += h.skin[v];
      all.non_skin[v] += h.non_skin[v];
    }
  return all;
}
}  // namespace

std::vector<double> ThresholdSweep::pooled_f1() const {
  const VoteHistogram all = pooled(*this);
  std::vector<double> out(static_cast<std::size_t>(trees) + 1);
  for (int t = 0; t <= trees; ++t) out[static_cast<std::size_t>(t)] = all.f1(t);
  return out;
}

double ThresholdSweep::pooled_precision(int t) const {
  return pooled(*this).precision(t);
}
double ThresholdSweep::pooled_recall(int t) const {
  return pooled(*this).recall(t);
}

int ThresholdSweep::best_threshold() const {
  const auto f = mean_f1();
  int best = 0;
  for (int t = 1; t <= trees; ++t)
    if (f[static_cast<std::size_t>(t)] > f[static_cast<std::size_t>(best)]) best = t;
  return best;
}

}  // namespace handseg

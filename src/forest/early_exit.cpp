// The early-exit rules of Forest::decide: exact, and at a risk (a beta-binomial tail).

#include "handseg/forest/early_exit.hpp"

#include <algorithm>
#include <cmath>

#include "handseg/core/error.hpp"

namespace handseg {

EarlyExit::EarlyExit(int trees, int threshold)
    : trees_(trees),
      threshold_(threshold),
      no_(static_cast<std::size_t>(trees) + 1),
      yes_(static_cast<std::size_t>(trees) + 1) {
  if (trees < 1 || trees > 255) detail::fail("early exit: ", trees, " trees is not in [1, 255]");
  if (threshold < 0 || threshold > 255)
    detail::fail("early exit: the threshold ", threshold, " is not in [0, 255]");
  for (int left = 0; left <= trees; ++left) {
    no_[static_cast<std::size_t>(left)] = threshold >= left ? threshold - left : -1;
    yes_[static_cast<std::size_t>(left)] = threshold + 1;
  }
}

EarlyExit EarlyExit::exact(int trees, int threshold) {
  return EarlyExit(trees, threshold);
}

std::vector<EarlyExit> EarlyExit::for_every_threshold(int trees, double risk) {
  if (!(risk >= 0.0 && risk < 0.5))
    detail::fail("early exit: a risk of ", risk, " is not in [0, 0.5)");
  std::vector<EarlyExit> rules;
  for (int t = 0; t <= trees; ++t) rules.push_back(EarlyExit(trees, t));
  if (risk == 0.0) return rules;
  for (EarlyExit& rule : rules) rule.exact_ = false;
  // A point with v hand votes of the d trees walked: its share p of hand votes has the posterior
  // Beta(v + 1, d - v + 1) (a uniform prior), and the votes B of the `left` trees still to walk
  // are beta-binomial. It ends inside the mask when B >= threshold + 1 - v; the chance that the
  // trees left change its side is that tail (for a point not yet inside) or one minus it.
  std::vector<double> tail, pmf;
  for (int left = 1; left < trees; ++left) {
    const int done = trees - left;
    tail.assign(static_cast<std::size_t>(left) + 2, 0.0);
    for (int v = 0; v <= done; ++v) {
      const double a = v + 1.0, b = done - v + 1.0;
      // pmf(0) = prod (b + j) / (a + b + j); pmf(k + 1) / pmf(k) = (left - k) (a + k) /
      // ((k + 1) (b + left - k - 1)); the tail summed from the top.
      pmf.resize(static_cast<std::size_t>(left) + 1);
      double p = 1.0;
      for (int j = 0; j < left; ++j) p *= (b + j) / (a + b + j);
      for (int k = 0; k <= left; ++k) {
        pmf[static_cast<std::size_t>(k)] = p;
        if (k < left) p *= (left - k) * (a + k) / ((k + 1.0) * (b + left - k - 1.0));
      }
      for (int k = left; k >= 0; --k)
        tail[static_cast<std::size_t>(k)] =
            tail[static_cast<std::size_t>(k) + 1] + pmf[static_cast<std::size_t>(k)];
      for (int t = 0; t < trees; ++t) {
        const int need = t + 1 - v;  // votes of the trees left that put the point inside
        if (need <= 0 || need > left) continue;  // settled exactly
        const double inside = std::min(1.0, tail[static_cast<std::size_t>(need)]);
        EarlyExit& rule = rules[static_cast<std::size_t>(t)];
        int& no = rule.no_[static_cast<std::size_t>(left)];
        int& yes = rule.yes_[static_cast<std::size_t>(left)];
        // The chance grows with v: the largest v unlikely to get inside, the smallest unlikely to
        // stay out.
        if (inside < risk) no = std::max(no, v);
        if (1.0 - inside < risk) yes = std::min(yes, v);
      }
    }
  }
  return rules;
}

}  // namespace handseg

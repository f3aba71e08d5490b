#pragma once
// When a point leaves a forest's walk for a mask [votes > threshold] (Forest::decide): once its
// side is settled by the votes of the trees walked so far. Exactly settled when no vote of the
// trees left can change it; settled at a risk when the chance that they change it is below the
// risk, the votes of the trees left taken as a beta-binomial draw from the point's share so far
// (docs/performance.md, "Early exit at a risk").

#include <cstddef>
#include <vector>

namespace handseg {

class EarlyExit {
 public:
  /// The exact rule for `trees` trees and [votes > threshold] (0 <= threshold): a point leaves
  /// once its votes pass the threshold or too few trees are left to pass it. The mask equals
  /// the thresholded votes.
  static EarlyExit exact(int trees, int threshold);
  /// The rules of every threshold 0 .. trees (index = threshold), exact at risk 0, else also
  /// leaving once the chance that the trees left change the side is below `risk` (in [0, 0.5)).
  static std::vector<EarlyExit> for_every_threshold(int trees, double risk);

  int trees() const { return trees_; }
  int threshold() const { return threshold_; }
  /// Whether the rule is the exact one (then the mask is the thresholded votes, whichever walk
  /// settles a point).
  bool exact() const { return exact_; }
  /// With `left` trees still to walk (0 .. trees): a point of at most no_at(left) votes is
  /// settled outside the mask (-1: none is), one of at least yes_at(left) votes inside it
  /// (more than trees: none is).
  int no_at(int left) const { return no_[static_cast<std::size_t>(left)]; }
  int yes_at(int left) const { return yes_[static_cast<std::size_t>(left)]; }

 private:
  EarlyExit(int trees, int threshold);
  int trees_ = 0;
  int threshold_ = 0;
  bool exact_ = true;
  std::vector<int> no_, yes_;  // by trees left
};

}  // namespace handseg

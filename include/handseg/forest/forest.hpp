#pragma once
// A trained forest: votes 0..T per point (4.2), from a feature matrix or row-major points. The
// walk over the trees is compiled in the library (src/forest/forest.cpp).

#include <cstdint>
#include <memory>
#include <vector>

#include "handseg/forest/early_exit.hpp"
#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/tree.hpp"

namespace handseg {

namespace detail {
class ForestEngine;  // the compiled trees and their walks (src/forest/forest_engine.hpp)
}

class Forest {
 public:
  Forest();
  Forest(std::vector<Tree> trees, std::size_t feature_count);

  const std::vector<Tree>& trees() const { return trees_; }
  std::size_t tree_count() const { return trees_.size(); }
  /// Features a point has (trees index into 0..feature_count-1).
  std::size_t feature_count() const { return feature_count_; }

  std::size_t node_count() const {
    std::size_t n = 0;
    for (const auto& t : trees_) n += t.nodes.size();
    return n;
  }

  /// How the trees are walked: the scalar lock-step walk (everywhere) or SIMD gathers of 8
  /// (AVX2) or 16 (AVX-512) points. All give the same votes; the default is the fastest this
  /// CPU runs.
  enum class WalkKernel : std::uint8_t { Scalar, Avx2, Avx512 };
  WalkKernel walk_kernel() const;
  /// Whether this CPU (and this forest's size: SIMD packs a node's feature and right child in 32
  /// bits) can use `kernel`.
  bool can_walk_with(WalkKernel kernel) const;
  /// Chooses the walk (for tests and benchmarks); an error when can_walk_with(kernel) is false.
  void select_walk(WalkKernel kernel);

  /// Whether column-major tiles of 64 points (as votes(), votes_of_rows() and the segmenter make)
  /// walk node by node with the tile's points as a bit mask (the default wherever a SIMD walk
  /// runs), or point by point in lock-step. Both give the same votes.
  bool tile_walk() const;
  /// Chooses between them (for tests and benchmarks); an error when the tile walk is asked for
  /// where it cannot run (the scalar kernel, trees over 63 levels, leaf classes other than 0 and
  /// 1).
  void select_tile_walk(bool on);

  /// Votes of every row of `x`. Thread-safe; `threads` <= 0 uses every core.
  std::vector<std::uint8_t> votes(const FeatureMatrix& x, int threads = 0) const;

  /// Votes of n points stored row-major (point i's features at rows[i * feature_count()]),
  /// written to out[0..n). Values must be finite. Thread-safe.
  void votes_of_rows(const float* rows, std::size_t n, std::uint8_t* out, int threads = 0) const;

  /// Soft votes, an option beside the thesis's rule: for every row of `x`, the mean over the
  /// trees of the skin share of the leaf it reaches (TreeNode::skin_share), the class probability
  /// of scikit-learn's and ranger's probability forests. [probability > 0.5] can differ from
  /// [votes > T/2] (docs/forest.md). Thread-safe; `threads` <= 0 uses every core.
  std::vector<float> probabilities(const FeatureMatrix& x, int threads = 0) const;

  /// probabilities() of n points stored row-major, written to out[0..n). Values must be finite.
  void probabilities_of_rows(const float* rows, std::size_t n, float* out, int threads = 0) const;

  /// Adds every tree's vote for m points to votes[0..m), tree by tree (each tree's hot nodes stay
  /// cached while it walks them all). Point i's feature f is rows[i * stride + (f <<
  /// feature_shift)]: row-major points have stride = feature_count() and shift 0; a column-major
  /// block of 2^s points has stride 1 and shift s. Values must be finite; every index < 2^31.
  void walk_all(const float* rows, std::size_t stride, std::size_t m, std::uint8_t* votes,
                unsigned feature_shift = 0) const;

  /// skin[i] = [votes of point i > threshold] for n points laid out as for walk_all, with exact
  /// early exit: after each tree, a point leaves the walk once its side is settled (votes >
  /// threshold already, or too few trees left to pass it). Identical to thresholding the full
  /// votes. `votes` and `active` are scratch of n entries (reused by the caller).
  void decide(std::size_t n, int threshold, std::uint8_t* skin, std::uint8_t* votes,
              std::uint32_t* active, const float* rows, std::size_t stride,
              unsigned feature_shift = 0) const;
  /// decide() with the early exit of `exit` (made for this forest's tree count and the mask's
  /// threshold): with EarlyExit::exact the same as above, with a rule at a risk faster and equal
  /// to the thresholded votes but for points near the threshold.
  void decide(std::size_t n, const EarlyExit& exit, std::uint8_t* skin, std::uint8_t* votes,
              std::uint32_t* active, const float* rows, std::size_t stride,
              unsigned feature_shift = 0) const;

 private:
  std::vector<Tree> trees_;
  std::size_t feature_count_ = 0;
  // Immutable and shared by copies; select_walk and select_tile_walk replace it with a changed
  // copy.
  std::shared_ptr<const detail::ForestEngine> engine_;
};

}  // namespace handseg

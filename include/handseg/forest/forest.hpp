#pragma once
// A trained forest: votes 0..T per point (4.2), from a feature matrix or any value source.

#include <cstdint>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/tree.hpp"

namespace handseg {

class Forest {
 public:
  Forest() = default;
  Forest(std::vector<Tree> trees, std::size_t feature_count)
      : trees_(std::move(trees)), feature_count_(feature_count) {}

  const std::vector<Tree>& trees() const { return trees_; }
  std::size_t tree_count() const { return trees_.size(); }
  /// Features a point has (trees index into 0..feature_count-1).
  std::size_t feature_count() const { return feature_count_; }

  std::size_t node_count() const {
    std::size_t n = 0;
    for (const auto& t : trees_) n += t.nodes.size();
    return n;
  }

  /// Votes of one point: the number of trees voting skin.
  template <class Value>
  int votes_of(Value&& value) const {
    int v = 0;
    for (const auto& t : trees_) v += t.predict(value);
    return v;
  }

  /// Votes of every row of `x`. Thread-safe; `threads` <= 0 uses every core.
  std::vector<std::uint8_t> votes(const FeatureMatrix& x, int threads = 0) const {
    if (x.cols != feature_count_)
      detail::fail("the data has ", x.cols, " features but the forest was trained on ", feature_count_);
    if (trees_.size() > 255) detail::fail("votes of more than 255 trees do not fit 8 bits");
    std::vector<std::uint8_t> out(x.rows, 0);
    // Tiles of rows, each tree walked over a tile before the next tree (its hot nodes stay in cache).
    constexpr std::size_t tile = 256;
    parallel_for((x.rows + tile - 1) / tile, threads, [&](std::size_t t) {
      const std::size_t begin = t * tile, end = std::min(x.rows, begin + tile);
      for (const auto& tree : trees_)
        for (std::size_t r = begin; r < end; ++r)
          out[r] += tree.predict([&](std::uint16_t f) { return x.values[f * x.rows + r]; });
    });
    return out;
  }

 private:
  std::vector<Tree> trees_;
  std::size_t feature_count_ = 0;
};

}  // namespace handseg

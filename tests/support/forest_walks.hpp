#pragma once
// The walks a forest can take on this CPU, one after another, and a table's points as the
// column-major blocks the segmenter's tiles are: what the walk tests loop over.

#include <cstddef>
#include <string>
#include <vector>

#include "handseg/forest/feature_matrix.hpp"
#include "handseg/forest/forest.hpp"
#include "handseg/forest/forest_trainer.hpp"

namespace handseg::testing {

/// A forest of `trees` trees trained on (x, y), set to the scalar walk, whose votes on a table
/// are what every other walk must give.
inline Forest scalar_forest(const FeatureMatrix& x, const std::vector<std::uint8_t>& y, int trees) {
  ForestParameters p;
  p.trees = trees;
  p.threads = 2;
  Forest forest = ForestTrainer(p).train(x, y).forest;
  forest.select_walk(Forest::WalkKernel::Scalar);
  return forest;
}

/// Calls f(what) with `forest` set to each kernel this CPU runs (scalar, AVX2, AVX-512), each
/// with the lock-step walk and, for the SIMD ones, the tile walk; `what` names the walk. Returns
/// how many tile walks were run.
template <class F>
int for_each_walk(Forest& forest, F&& f) {
  int tile_walks = 0;
  for (const auto kernel :
       {Forest::WalkKernel::Scalar, Forest::WalkKernel::Avx2, Forest::WalkKernel::Avx512}) {
    if (!forest.can_walk_with(kernel)) continue;
    forest.select_walk(kernel);
    for (const bool tile_walk : {false, true}) {
      if (tile_walk && kernel == Forest::WalkKernel::Scalar) continue;
      forest.select_tile_walk(tile_walk);
      tile_walks += tile_walk;
      f("kernel " + std::to_string(int(kernel)) + ", tile walk " + std::to_string(tile_walk));
    }
  }
  return tile_walks;
}

/// Points first .. first + k of `x` into `values` as a column-major block of `block` points:
/// feature f of point i at values[f * block + i].
inline void copy_block(const FeatureMatrix& x, std::size_t first, std::size_t k, std::size_t block,
                       std::vector<float>& values) {
  values.resize(x.cols * block);
  for (std::size_t f = 0; f < x.cols; ++f)
    for (std::size_t i = 0; i < k; ++i) values[f * block + i] = x.column(f)[first + i];
}

}  // namespace handseg::testing

// Forest: the API's calls into the compiled engine (forest_engine.hpp).

#include "handseg/forest/forest.hpp"

#include "forest/forest_engine.hpp"

namespace handseg {

Forest::Forest() : Forest({}, 0) {}

Forest::Forest(std::vector<Tree> trees, std::size_t feature_count)
    : trees_(std::move(trees)),
      feature_count_(feature_count),
      engine_(std::make_shared<const detail::ForestEngine>(trees_, feature_count)) {}

Forest::WalkKernel Forest::walk_kernel() const {
  return engine_->walk_kernel();
}
bool Forest::can_walk_with(WalkKernel kernel) const {
  return engine_->can_walk_with(kernel);
}
bool Forest::tile_walk() const {
  return engine_->tile_walk();
}

void Forest::select_walk(WalkKernel kernel) {
  auto changed = std::make_shared<detail::ForestEngine>(*engine_);
  changed->select_walk(kernel);
  engine_ = std::move(changed);
}

void Forest::select_tile_walk(bool on) {
  auto changed = std::make_shared<detail::ForestEngine>(*engine_);
  changed->select_tile_walk(on);
  engine_ = std::move(changed);
}

std::vector<std::uint8_t> Forest::votes(const FeatureMatrix& x, int threads) const {
  return engine_->votes(x, threads);
}

void Forest::votes_of_rows(const float* rows, std::size_t n, std::uint8_t* out, int threads) const {
  engine_->votes_of_rows(rows, n, out, threads);
}

std::vector<float> Forest::probabilities(const FeatureMatrix& x, int threads) const {
  return engine_->probabilities(x, threads);
}

void Forest::probabilities_of_rows(const float* rows, std::size_t n, float* out,
                                   int threads) const {
  engine_->probabilities_of_rows(rows, n, out, threads);
}

void Forest::walk_all(const float* rows, std::size_t stride, std::size_t m, std::uint8_t* votes,
                      unsigned feature_shift) const {
  engine_->walk_all(rows, stride, m, votes, feature_shift);
}

void Forest::decide(std::size_t n, int threshold, std::uint8_t* skin, std::uint8_t* votes,
                    std::uint32_t* active, const float* rows, std::size_t stride,
                    unsigned feature_shift) const {
  engine_->decide(n, EarlyExit::exact(static_cast<int>(trees_.size()), threshold), skin, votes,
                  active, rows, stride, feature_shift);
}

void Forest::decide(std::size_t n, const EarlyExit& exit, std::uint8_t* skin, std::uint8_t* votes,
                    std::uint32_t* active, const float* rows, std::size_t stride,
                    unsigned feature_shift) const {
  engine_->decide(n, exit, skin, votes, active, rows, stride, feature_shift);
}

}  // namespace handseg

// A tiny program that uses handseg the way a robot's code base would.
#include <cstdio>

#include <handseg/handseg.hpp>

int main() {
  const handseg::HandFeatures features = handseg::make_hand_features();
  handseg::FeatureMatrix x(200, 2);
  handseg::Labels y(200);
  for (std::size_t i = 0; i < 200; ++i) {
    x.column(0)[i] = static_cast<float>(i % 20);
    x.column(1)[i] = static_cast<float>(i % 7);
    y[i] = i % 20 > 9;
  }
  handseg::ForestParameters p;
  p.trees = 5;
  const auto result = handseg::ForestTrainer(p).train(x, y);
  const auto votes = result.forest.votes(x);
  std::size_t correct = 0;
  for (std::size_t i = 0; i < 200; ++i) correct += (votes[i] > 2) == (y[i] == 1);
  std::printf("handseg consumer: %zu features, %zu/200 points right\n", features.size(), correct);
  // The default model is found where the package put it.
  const handseg::Model model = handseg::load_default_model();
  std::printf("handseg consumer: default model %s, %zu trees\n",
              handseg::default_model_path().string().c_str(), model.forest.tree_count());
  return correct == 200 && features.size() == 229 && model.forest.tree_count() > 0 ? 0 : 1;
}

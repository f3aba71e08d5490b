// Features of one's own beside the 229: trains a model with the thesis's future-work features
// (§6.1, examples/future_work_extractors.hpp), prints their importance beside the built-in
// features', saves the model, loads it back through an extractor catalog and segments a frame
// it has not seen. docs/custom-features.md explains each step.
// Usage: custom_features OUT_FOLDER [IMAGE_WIDTH]

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "future_work_extractors.hpp"
#include "handseg/handseg.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_FOLDER [IMAGE_WIDTH]\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path out = argv[1];
  try {
    // 1. A small generated data set (docs/dataset.md).
    handseg::SceneParameters scene;
    scene.cols = argc > 2 ? std::stoi(argv[2]) : 160;
    scene.rows = scene.cols * 3 / 4;
    for (int s = 0; s < 3; ++s)
      handseg::write_session(handseg::generate_session(scene, 4, 10 + s), out / "training" / ("session" + std::to_string(s)));
    const std::vector<handseg::Session> sessions = handseg::open_dataset(out / "training");

    // 2. Train on the 229 and the 12 future-work features: "both" takes every feature.
    handseg::ModelTrainingOptions options;
    options.forest.trees = 20;
    options.points.skin = options.points.non_skin = 500;
    options.extractors = {std::make_shared<future_work::GaborEnergy>(), std::make_shared<future_work::ColorStatistics>(2)};
    const handseg::Model model = handseg::train_model(sessions, options);
    const fs::path model_file = out / "custom.model";
    handseg::save_model(model, model_file);

    // 3. Importance of every feature (scaled, Fig. 4.2), ranked: the new ones beside the best
    //    built-in ones, and each group's total.
    std::vector<std::size_t> order(model.selected.size());
    for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return model.importance.scaled[a] > model.importance.scaled[b]; });
    const handseg::HandFeatures set = model.features.hand_features();
    std::printf("%zu features; rank, scaled importance, name (the 12 new ones and the built-in top 10):\n", order.size());
    std::map<std::string, double> by_group;
    double total = 0;
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
      const std::uint16_t feature = model.selected[order[rank]];
      const double importance = model.importance.scaled[order[rank]];
      by_group[set.group_name(feature)] += importance;
      total += importance;
      if (rank < 10 || feature >= model.features.built_in_size())
        std::printf("  %3zu  %6.2f %%  %s\n", rank + 1, importance, set.name(feature).c_str());
    }
    std::printf("share of the importance by group:");
    for (const auto& [group, sum] : by_group) std::printf("  %s %.1f %%", group.c_str(), 100 * sum / total);
    std::printf("\n");

    // 4. A program without the extractors cannot load the model: the error names them.
    try {
      handseg::load_model(model_file);
      std::fprintf(stderr, "error: the model loaded without its extractors\n");
      return 1;
    } catch (const handseg::Error& e) {
      std::printf("without the catalog: %s\n", e.what());
    }

    // 5. With the catalog it loads and segments as the model in memory does.
    const handseg::Segmenter segmenter(handseg::load_model(model_file, future_work::catalog()));
    const handseg::SyntheticSession unseen = handseg::generate_session(scene, 1, 999);
    const handseg::Frame& frame = unseen.frames[0].frame;
    const cv::Mat votes = segmenter.votes(frame);
    const cv::Mat in_memory = handseg::Segmenter(model).votes(frame);
    if (cv::countNonZero(votes != in_memory) != 0) {
      std::fprintf(stderr, "error: the loaded model votes differently from the trained one\n");
      return 1;
    }
    const handseg::VoteHistogram counts = handseg::count_votes(votes, unseen.frames[0].exact_mask, segmenter.trees());
    std::printf("F1 on an unseen frame: %.1f %%\n", 100 * counts.f1(model.skin_threshold));
    handseg::write_image_atomically(out / "custom_overlay.png", handseg::tint_overlay(frame.color, segmenter.mask(votes)));
    std::printf("wrote %s and %s\n", model_file.string().c_str(), (out / "custom_overlay.png").string().c_str());
    return counts.f1(model.skin_threshold) > 0.5 ? 0 : 1;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

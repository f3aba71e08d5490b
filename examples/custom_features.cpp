// Features of one's own beside the 229: trains a model with the thesis's future-work features
// (§6.1, examples/future_work_extractors.hpp) and one without them, prints the new features'
// importance beside the built-in ones', saves the model, loads it back through an extractor
// catalog, and scores both models on frames they were not trained on. docs/custom-features.md
// explains each step.
// Usage: custom_features OUT_FOLDER [IMAGE_WIDTH]          generated scenes, small forests
//        custom_features OUT_FOLDER TRAINING HELD_OUT      data-set folders (docs/dataset.md), the
//        thesis's forest

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "future_work_extractors.hpp"
#include "handseg/handseg.hpp"

namespace {

// Mean F1 over the held-out frames at the model's chosen threshold.
double held_out_f1(const handseg::Model& model, const std::vector<handseg::Session>& held_out) {
  const handseg::Segmenter segmenter(model);
  const handseg::Evaluation e = handseg::evaluate_model(segmenter, held_out, {});
  return e.plain.mean_f1().at(static_cast<std::size_t>(segmenter.chosen_threshold()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3 && argc != 4) {
    std::fprintf(stderr,
                 "usage: %s OUT_FOLDER [IMAGE_WIDTH]\n       %s OUT_FOLDER TRAINING HELD_OUT\n",
                 argv[0], argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path out = argv[1];
  try {
    // 1. Data: given data sets, or small generated ones (docs/dataset.md).
    handseg::ModelTrainingOptions options;  // the thesis's forest and points (Tab. 3.6)
    const bool given = argc == 4;
    fs::create_directories(out);
    if (!given) {
      handseg::SceneParameters scene;
      scene.cols = argc == 3 ? std::stoi(argv[2]) : 160;
      scene.rows = scene.cols * 3 / 4;
      for (int s = 0; s < 3; ++s)
        handseg::write_session(handseg::generate_session(scene, 4, 10 + s),
                               out / "training" / ("session" + std::to_string(s)));
      handseg::write_session(handseg::generate_session(scene, 2, 999),
                             out / "held_out" / "session0");
      options.forest.trees = 20;
      options.points.skin = options.points.non_skin = 500;
    }
    const std::vector<handseg::Session> training =
        handseg::open_dataset(given ? fs::path(argv[2]) : out / "training");
    const std::vector<handseg::Session> held_out =
        handseg::open_dataset(given ? fs::path(argv[3]) : out / "held_out");

    // 2. Train on the 229 alone, and on the 229 and the 12 future-work features: "both" takes
    //    every feature of the layout, the extractors' too.
    const handseg::Model built_in = handseg::train_model(training, options);
    options.extractors = {handseg::make_extractor(future_work::GaborEnergy()),
                          handseg::make_extractor(future_work::ColorStatistics(2))};
    const handseg::Model model = handseg::train_model(training, options);
    const fs::path model_file = out / "custom.model";
    handseg::save_model(model, model_file);

    // 3. Importance of every feature (scaled, Fig. 4.2), ranked: the new ones beside the best
    //    built-in ones, and each group's share.
    std::vector<std::size_t> order(model.selected.size());
    for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return model.importance.scaled[a] > model.importance.scaled[b];
    });
    const handseg::HandFeatures set = model.features.hand_features();
    std::printf(
        "%zu features; rank, scaled importance, name (the 12 new ones and the built-in top 10):\n",
        order.size());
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
    for (const auto& [group, sum] : by_group)
      std::printf("  %s %.1f %%", group.c_str(), 100 * sum / total);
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
    const handseg::Model loaded = handseg::load_model(model_file, future_work::catalog());
    const handseg::Frame frame = held_out.at(0).read_frame(held_out.at(0).frames.at(0));
    const handseg::Segmenter segmenter(loaded);
    const cv::Mat votes = segmenter.segment(frame, {handseg::SegmentOutput::votes});
    if (cv::countNonZero(votes != handseg::Segmenter(model).segment(
                                      frame, {handseg::SegmentOutput::votes})) != 0) {
      std::fprintf(stderr, "error: the loaded model votes differently from the trained one\n");
      return 1;
    }
    handseg::write_image_atomically(
        out / "custom_overlay.png",
        handseg::tint_overlay(frame.color, votes > segmenter.chosen_threshold()));

    // 6. Both models on the held-out frames, each at its chosen threshold.
    const double f1_built_in = held_out_f1(built_in, held_out),
                 f1_custom = held_out_f1(loaded, held_out);
    std::size_t frames = 0;
    for (const auto& s : held_out) frames += s.frames.size();
    std::printf(
        "mean F1 on %zu held-out frames: 229 features %.1f %% (threshold %d), with the 12 new ones "
        "%.1f %% "
        "(threshold %d)\n",
        frames, 100 * f1_built_in, *built_in.skin_threshold, 100 * f1_custom,
        *loaded.skin_threshold);
    std::printf("wrote %s and %s\n", model_file.string().c_str(),
                (out / "custom_overlay.png").string().c_str());
    return f1_custom > 0.5 ? 0 : 1;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

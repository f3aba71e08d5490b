// The whole pipeline through the library: generate a small data set of desk scenes, train a
// model on it, segment a frame it has not seen and write what came out.
// Usage: train_and_segment OUT_FOLDER [IMAGE_WIDTH]

#include <cstdio>
#include <filesystem>

#include "handseg/handseg.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_FOLDER [IMAGE_WIDTH]\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path out = argv[1];
  try {
    // 1. A training set of three sessions with exact masks (docs/dataset.md).
    handseg::SceneParameters scene;
    scene.cols = argc > 2 ? std::stoi(argv[2]) : 160;
    scene.rows = scene.cols * 3 / 4;
    for (int s = 0; s < 3; ++s)
      handseg::write_session(handseg::generate_session(scene, 4, 10 + s),
                             out / "training" / ("session" + std::to_string(s)));
    const std::vector<handseg::Session> sessions = handseg::open_dataset(out / "training");

    // 2. Train: the library never prints; messages come through a callback.
    handseg::ModelTrainingOptions
        options;  // the thesis's defaults: 229 features, 60 trees, depth 20
    options.forest.trees = 20;
    options.points.skin = options.points.non_skin = 500;
    handseg::ModelTrainingReport report;
    const handseg::LogCallback log = [](handseg::LogLevel, const std::string& message) {
      std::fprintf(stderr, "  %s\n", message.c_str());
    };
    const handseg::Model model = handseg::train_model(sessions, options, log, {}, &report);
    handseg::save_model(model, out / "model.handseg");
    std::printf(
        "trained on %zu points of %zu images; out-of-bag accuracy %.1f %%, threshold %d votes\n",
        report.points, report.images, 100 * report.oob_accuracy,
        *model.skin_threshold);  // chosen on the training set, as train_model does by default

    // 3. Segment a frame of a session the model has not seen.
    const handseg::SyntheticSession unseen = handseg::generate_session(scene, 1, 999);
    const handseg::Frame& frame = unseen.frames[0].frame;
    const handseg::Segmenter segmenter(handseg::load_model(out / "model.handseg"));
    const cv::Mat votes = segmenter.segment(frame, {handseg::SegmentOutput::votes});
    const cv::Mat mask = votes > segmenter.chosen_threshold();  // the model's chosen threshold

    // 4. Score it against the exact mask and write images a person can look at.
    const handseg::VoteHistogram counts =
        handseg::count_votes(votes, unseen.frames[0].exact_mask, segmenter.trees());
    std::printf("F1 on an unseen frame: %.1f %%\n", 100 * counts.f1(segmenter.chosen_threshold()));
    handseg::write_image_atomically(out / "overlay.png", handseg::tint_overlay(frame.color, mask));
    handseg::write_image_atomically(out / "votes.png",
                                    handseg::votes_image(votes, segmenter.trees()));
    std::printf("wrote %s and %s\n", (out / "overlay.png").string().c_str(),
                (out / "votes.png").string().c_str());
    return counts.f1(segmenter.chosen_threshold()) > 0.5 ? 0 : 1;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

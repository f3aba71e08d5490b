// handseg demo: the README's main job. Generates a small training and verification set, trains
// depth, color and both-feature models, evaluates them, and writes a report with plots and
// overlays a person can look at.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli.hpp"
#include "usage.hpp"
#include "evaluation_report.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/labeling/nearest_labeling.hpp"
#include "handseg/report/images.hpp"
#include "handseg/synth/scene.hpp"
#include "model_options.hpp"

namespace handseg::cli {

void generate_dataset(const std::filesystem::path& out, int sessions, int frames,
                      std::uint64_t seed, const SceneParameters& p, const std::string& prefix,
                      Terminal& terminal);
SceneParameters scene_parameters(const Arguments& a);
extern const char* kScoreTableHeader;

namespace {

// The default model on up to 8 real frames spread over `dataset`: a grid of color, votes and
// segmentation, and the mean F1 against nearest-object labels (docs/labeling.md).
std::string show_default_model(const std::filesystem::path& dataset,
                               const std::filesystem::path& out, Terminal& terminal) {
  const Segmenter segmenter(load_default_model());
  std::vector<std::pair<const Session*, std::string>> frames;
  const auto sessions = open_dataset(dataset);
  for (const Session& s : sessions)
    for (const auto& id : s.frames) frames.emplace_back(&s, id);
  const std::size_t shown = std::min<std::size_t>(8, frames.size());
  std::vector<cv::Mat> cells;
  double f1_sum = 0;
  Segmenter::Workspace workspace;
  auto progress = terminal.progress();
  for (std::size_t k = 0; k < shown; ++k) {
    const auto& [s, id] = frames[k * frames.size() / shown];
    const Frame frame = s->read_frame(id);
    SegmentRequest request(SegmentOutput::votes);
    request.name = s->color(id).string();
    const cv::Mat votes = segmenter.segment(frame, workspace, request);
    const cv::Mat mask = votes > segmenter.chosen_threshold();
    cv::Mat as_votes = mask > 0;
    as_votes.setTo(1, as_votes);
    f1_sum += count_votes(as_votes, label_nearest(frame.depth, frame.intrinsics).mask, 1).f1(0);
    cells.push_back(captioned(frame.color, s->name + "/" + id));
    cells.push_back(captioned(votes_image(votes, segmenter.trees()), "votes of the default model"));
    cells.push_back(captioned(tint_overlay(frame.color, mask), "segmented"));
    progress(k + 1, shown, "real frames");
  }
  write_image_atomically(out / "real_examples.png", grid(cells, 3));
  std::ostringstream md;
  md.setf(std::ios::fixed);
  md.precision(1);
  md << "\n## The default model on real frames\n\n"
     << "The installed default model (docs/default-model.md), which this demo did not train, on "
     << shown << " real frames of `" << dataset.string() << "`: mean per-image F1 "
     << 100 * f1_sum / static_cast<double>(shown)
     << " % against nearest-object labels (`handseg label --nearest`; these frames may be among "
        "the model's "
        "training frames).\n\n![real frames](real_examples.png)\n";
  return md.str();
}

}  // namespace

int run_demo(const std::vector<std::string>& args) {
  const Arguments a(args, usage::demo);
  namespace fs = std::filesystem;
  const fs::path out = a.get("out", "handseg-demo");
  const auto start = std::chrono::steady_clock::now();
  Terminal terminal(a.has("quiet"));
  const int sessions = static_cast<int>(a.integer("sessions", 8));
  const int frames = static_cast<int>(a.integer("frames", 6));
  const std::uint64_t seed = static_cast<std::uint64_t>(a.integer("seed", 7)) * 7919;  // scenes
  SceneParameters scene = scene_parameters(a);
  if (!a.has("size")) {
    scene.cols = 320;
    scene.rows = 240;
  }
  fs::create_directories(out);
  const fs::path training_set = out / "data" / "training",
                 verification_set = out / "data" / "verification";
  std::fprintf(
      stderr, "1/4 generating %d training and %d verification sessions of %d frames (%dx%d)\n",
      sessions - sessions / 4, sessions / 4 > 0 ? sessions / 4 : 1, frames, scene.cols, scene.rows);
  generate_dataset(training_set, sessions - std::max(1, sessions / 4), frames, seed, scene, "train",
                   terminal);
  generate_dataset(verification_set, std::max(1, sessions / 4), frames, seed + 1000, scene,
                   "verify", terminal);
  const auto training = open_dataset(training_set), verification = open_dataset(verification_set);

  std::string table = kScoreTableHeader;
  std::ostringstream notes;
  std::vector<cv::Mat> examples;
  const char* choices[] = {"depth", "color", "both"};
  for (const char* choice : choices) {
    std::fprintf(stderr, "2/4 training on %s features\n", choice);
    ModelTrainingOptions o = model_training_options(a);
    o.features = FeatureChoice::parse(choice);
    o.post_filter = std::string(choice) == "both";
    ModelTrainingReport report;
    const Model model = train_model(training, o, terminal.log(), terminal.progress(), &report);
    const fs::path model_path = out / (std::string(choice) + ".model");
    save_model(model, model_path);
    std::fprintf(stderr, "%s", training_summary(model, report).c_str());
    const Segmenter segmenter(model, o.forest.threads);
    const int threshold = segmenter.chosen_threshold();
    notes << "- `" << model_path.filename().string() << "`: " << model.selected.size()
          << " features, " << model.forest.node_count() << " nodes, out-of-bag accuracy "
          << static_cast<int>(1000 * report.oob_accuracy) / 10.0 << " %, chosen threshold "
          << threshold << " votes\n";

    std::fprintf(stderr, "3/4 evaluating the %s model on the verification set\n", choice);
    EvaluationOptions e;
    e.post_filter = o.post_filter;
    const bool keep_examples = std::string(choice) == "both";
    const Evaluation evaluation = evaluate_model(
        segmenter, verification, e, terminal.progress(),
        [&](const Session& s, const std::string& id, const Frame& frame, const cv::Mat& truth,
            const cv::Mat& votes, const cv::Mat&) {
          if (!keep_examples || examples.size() >= 4 * 8) return;
          examples.push_back(captioned(frame.color, s.name + "/" + id));
          examples.push_back(captioned(mask_overlay(frame.color, truth), "exact mask"));
          examples.push_back(captioned(votes_image(votes, segmenter.trees()), "votes"));
          examples.push_back(captioned(tint_overlay(frame.color, votes > threshold), "segmented"));
        });
    const std::string prefix = std::string(choice) + "_";
    table += write_sweep(evaluation.plain, model.skin_threshold, out, prefix,
                         std::string(choice) + " features");
    if (o.post_filter)
      table += write_sweep(evaluation.filtered, model.filtered_skin_threshold, out,
                           prefix + "filtered_", std::string(choice) + " features, post-filtered");
    write_importance_plot(model, out, prefix,
                          std::string("scaled importance, ") + choice + " features");
  }
  std::string real;
  if (a.has("real")) {
    std::fprintf(stderr, "4/4 the default model on the real frames of %s\n", a.get("real").c_str());
    real = show_default_model(a.get("real"), out, terminal);
  }
  std::fprintf(stderr, "writing the report\n");
  write_image_atomically(out / "examples.png", grid(examples, 4));
  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;
  std::ostringstream report;
  report << "# handseg demo\n\n"
         << "Generated desk scenes (`data/training`, `data/verification`, " << scene.cols << "x"
         << scene.rows << "), three forests of " << model_training_options(a).forest.trees
         << " trees trained on depth, color and both feature types (§3.2), each threshold chosen "
            "on the "
            "training set and scored on the verification set (mean per-image F1, §4).\n\n"
         << table << "\nModels:\n"
         << notes.str()
         << "\n## F1 over the threshold (verification "
            "set)\n\n![both](both_f1.png)\n\n![depth](depth_f1.png)\n\n![color](color_f1.png)\n"
         << "\n## Importance of the features (both)\n\n![importance](both_importance.png)\n"
         << "\n## Verification frames: color, exact mask, votes, "
            "segmentation\n\n![examples](examples.png)\n"
         << real << "\nDone in " << static_cast<int>(minutes * 10) / 10.0 << " minutes.\n";
  write_file_atomically(out / "report.md", report.str());
  std::printf(
      "\n%s\nThe demo is done. Look at:\n  %s   the report (tables, plots)\n  %s   verification "
      "frames: color, exact mask, votes, segmentation\n  %s   F1 over the threshold\n",
      table.c_str(), (out / "report.md").string().c_str(), (out / "examples.png").string().c_str(),
      (out / "both_f1.png").string().c_str());
  return 0;
}

}  // namespace handseg::cli

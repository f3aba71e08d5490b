// handseg demo: the README's main job. Generates a small training and verification set, trains
// depth, color and both-feature models, evaluates them, and writes a report with plots and
// overlays a person can look at.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli.hpp"
#include "evaluation_report.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/report/images.hpp"
#include "handseg/synth/scene.hpp"
#include "model_options.hpp"

namespace handseg::cli {

void generate_dataset(const std::filesystem::path& out, int sessions, int frames, std::uint64_t seed,
                      const SceneParameters& p, const std::string& prefix, Terminal& terminal);
SceneParameters scene_parameters(const Arguments& a);
extern const char* kScoreTableHeader;

int run_demo(const std::vector<std::string>& args) {
  Arguments a(args, {"roi", "replacement", "quiet"});
  auto known = model_training_option_names();
  known.insert(known.end(), {"out", "sessions", "frames", "size", "quiet", "family", "captures"});
  a.allow_only(known);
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
  const fs::path training_set = out / "data" / "training", verification_set = out / "data" / "verification";
  std::fprintf(stderr, "1/4 generating %d training and %d verification sessions of %d frames (%dx%d)\n",
               sessions - sessions / 4, sessions / 4 > 0 ? sessions / 4 : 1, frames, scene.cols, scene.rows);
  generate_dataset(training_set, sessions - std::max(1, sessions / 4), frames, seed, scene, "train", terminal);
  generate_dataset(verification_set, std::max(1, sessions / 4), frames, seed + 1000, scene, "verify", terminal);
  const auto training = open_dataset(training_set), verification = open_dataset(verification_set);

  std::string table = kScoreTableHeader;
  std::ostringstream notes;
  std::vector<cv::Mat> examples;
  const char* choices[] = {"depth", "color", "both"};
  for (const char* choice : choices) {
    std::fprintf(stderr, "2/4 training on %s features\n", choice);
    ModelTrainingOptions o = model_training_options(a);
    o.features = choice;
    o.post_filter = std::string(choice) == "both";
    ModelTrainingReport report;
    const Model model = train_model(training, o, terminal.log(), terminal.progress(), &report);
    const fs::path model_path = out / (std::string(choice) + ".model");
    save_model(model, model_path);
    std::fprintf(stderr, "%s", training_summary(model, report).c_str());
    notes << "- `" << model_path.filename().string() << "`: " << model.selected.size() << " features, "
          << model.forest.node_count() << " nodes, out-of-bag accuracy " << static_cast<int>(1000 * report.oob_accuracy) / 10.0
          << " %, chosen threshold " << model.skin_threshold << " votes\n";

    std::fprintf(stderr, "3/4 evaluating the %s model on the verification set\n", choice);
    const Segmenter segmenter(model, o.forest.threads);
    EvaluationOptions e;
    e.post_filter = o.post_filter;
    const bool keep_examples = std::string(choice) == "both";
    const Evaluation evaluation = evaluate_model(
        segmenter, verification, e, terminal.progress(),
        [&](const Session& s, const std::string& id, const Frame& frame, const cv::Mat& truth, const cv::Mat& votes, const cv::Mat&) {
          if (!keep_examples || examples.size() >= 4 * 8) return;
          examples.push_back(captioned(frame.color, s.name + "/" + id));
          examples.push_back(captioned(mask_overlay(frame.color, truth), "exact mask"));
          examples.push_back(captioned(votes_image(votes, segmenter.trees()), "votes"));
          examples.push_back(captioned(tint_overlay(frame.color, votes > model.skin_threshold), "segmented"));
        });
    const std::string prefix = std::string(choice) + "_";
    table += write_sweep(evaluation.plain, model.skin_threshold, out, prefix, std::string(choice) + " features");
    if (o.post_filter)
      table += write_sweep(evaluation.filtered, model.filtered_skin_threshold, out, prefix + "filtered_",
                           std::string(choice) + " features, post-filtered");
    write_importance_plot(model, out, prefix, std::string("scaled importance, ") + choice + " features");
  }
  std::fprintf(stderr, "4/4 writing the report\n");
  write_image_atomically(out / "examples.png", grid(examples, 4));
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;
  std::ostringstream report;
  report << "# handseg demo\n\n"
         << "Generated desk scenes (`data/training`, `data/verification`, " << scene.cols << "x" << scene.rows
         << "), three forests of " << model_training_options(a).forest.trees
         << " trees trained on depth, color and both feature types (SPEC §2), each threshold chosen on the "
            "training set and scored on the verification set (mean per-image F1, SPEC §5).\n\n"
         << table << "\nModels:\n" << notes.str()
         << "\n## F1 over the threshold (verification set)\n\n![both](both_f1.png)\n\n![depth](depth_f1.png)\n\n![color](color_f1.png)\n"
         << "\n## Importance of the features (both)\n\n![importance](both_importance.png)\n"
         << "\n## Verification frames: color, exact mask, votes, segmentation\n\n![examples](examples.png)\n"
         << "\nDone in " << static_cast<int>(minutes * 10) / 10.0 << " minutes.\n";
  write_file_atomically(out / "report.md", report.str());
  std::printf("\n%s\nThe demo is done. Look at:\n  %s   the report (tables, plots)\n  %s   verification frames: color, exact mask, votes, segmentation\n  %s   F1 over the threshold\n",
              table.c_str(), (out / "report.md").string().c_str(), (out / "examples.png").string().c_str(),
              (out / "both_f1.png").string().c_str());
  return 0;
}

}  // namespace handseg::cli

// handseg evaluate MODEL DATASET --out DIR: the threshold evaluation of §4.

#include <cstdio>

#include "cli.hpp"
#include "usage.hpp"
#include "evaluation_report.hpp"
#include "model_options.hpp"
#include "segmentation_model.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

const char* kScoreTableHeader =
    "| evaluation | chosen threshold | chosen F1 | optimal F1 | optimal threshold | pooled F1 | "
    "precision | recall |\n"
    "|---|---|---|---|---|---|---|---|\n";

int run_evaluate(const std::vector<std::string>& args) {
  const Arguments a(args, usage::evaluate);
  if (a.positional().size() != 2) throw UsageError("give a model and a data set");
  if (!a.has("out")) throw UsageError("give --out FOLDER for the tables and plots");
  std::vector<std::string> model_argument{a.positional()[0]};
  const std::string model_path =
      take_model_path(model_argument);  // a file, or an installed model's name
  if (!model_argument.empty())
    throw UsageError("'" + model_argument[0] +
                     "' is not a model file or an installed model's name");
  const std::vector<Perturbation> perturbations =
      a.has("perturb") ? perturbations_named(a.get("perturb")) : std::vector<Perturbation>{};
  const Model model = load_model(model_path);
  const auto sessions = open_dataset(a.positional()[1]);
  EvaluationOptions options;
  options.roi = a.has("roi");
  options.post_filter = a.has("post-filter");
  options.no_depth_anchor_cm2 = no_depth_anchor_option(a);
  options.min_hand_cm2 = min_hand_option(a);
  options.correct_registration = !a.has("as-registered");
  if (options.post_filter && !model.filtered_skin_threshold)
    std::fprintf(
        stderr,
        "note: the model has no post-filter threshold; its chosen F1 is at the optimal one\n");
  options.ground_truth = ground_truth_option(a);
  options.max_images = static_cast<std::size_t>(a.integer("max-images", 0));
  const std::filesystem::path out = a.get("out");
  std::filesystem::create_directories(out);
  Terminal terminal(a.has("quiet"));
  const Segmenter segmenter(model, static_cast<int>(a.integer("threads", 0)));
  const Evaluation e = evaluate_model(segmenter, sessions, options, terminal.progress());
  const std::string where = options.roi ? "RoI" : "entire image";
  std::string table = kScoreTableHeader;
  table += write_sweep(e.plain, model.skin_threshold, out, "", "votes, " + where);
  if (options.post_filter)
    table += write_sweep(e.filtered, model.filtered_skin_threshold, out, "filtered_",
                         "post-filtered, " + where);
  write_importance_plot(model, out, "", "scaled importance (Fig. 4.2)");
  std::printf("%zu images of %zu sessions\n\n%s\n", e.plain.images.size(), sessions.size(),
              table.c_str());
  std::printf("wrote thresholds.csv, images.csv, f1.png%s%s to %s\n",
              options.post_filter ? ", filtered_*" : "",
              model.importance.empty() ? "" : ", importance.png", out.string().c_str());
  if (perturbations.empty()) return 0;

  // The robustness report: the same scoring with every frame changed, each change in turn.
  std::vector<RobustnessRow> rows{{"none", summarize(e.plain, model.skin_threshold)}};
  for (const Perturbation p : perturbations) {
    const std::string name = perturbation_name(p);
    EvaluationOptions changed = options;
    changed.post_filter = false;
    changed.perturbation = p;
    if (!a.has("quiet")) std::fprintf(stderr, "perturbation %s\n", name.c_str());
    const Evaluation pe = evaluate_model(segmenter, sessions, changed, terminal.progress());
    const std::filesystem::path dir = out / ("perturb-" + name);
    std::filesystem::create_directories(dir);
    write_sweep(pe.plain, model.skin_threshold, dir, "", "votes, " + where + ", " + name);
    rows.push_back({name, summarize(pe.plain, model.skin_threshold)});
  }
  std::printf("\n%s\nwrote robustness.csv, robustness.png and perturb-NAME/ to %s\n",
              write_robustness(rows, out).c_str(), out.string().c_str());
  return 0;
}

}  // namespace handseg::cli

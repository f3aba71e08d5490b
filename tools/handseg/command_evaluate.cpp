// handseg evaluate MODEL DATASET --out DIR: the threshold evaluation of §4.

#include <cstdio>

#include "cli.hpp"
#include "usage.hpp"
#include "evaluation_report.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

const char* kScoreTableHeader =
    "| evaluation | chosen threshold | chosen F1 | optimal F1 | optimal threshold | pooled F1 | precision | recall |\n"
    "|---|---|---|---|---|---|---|---|\n";

int run_evaluate(const std::vector<std::string>& args) {
  const Arguments a(args, usage::evaluate);
  if (a.positional().size() != 2) throw UsageError("give a model and a data set");
  if (!a.has("out")) throw UsageError("give --out FOLDER for the tables and plots");
  const Model model = load_model(a.positional()[0]);
  if (model.features.kind != FeatureSpace::Kind::Hand) throw Error(a.positional()[0] + ": a tabular model cannot segment frames");
  const auto sessions = open_dataset(a.positional()[1]);
  EvaluationOptions options;
  options.roi = a.has("roi");
  options.post_filter = a.has("post-filter");
  if (options.post_filter && model.filtered_skin_threshold < 0)
    std::fprintf(stderr, "note: the model has no post-filter threshold; its chosen F1 is at the optimal one\n");
  options.ground_truth = a.get("ground-truth", "mask");
  options.max_images = static_cast<std::size_t>(a.integer("max-images", 0));
  const std::filesystem::path out = a.get("out");
  std::filesystem::create_directories(out);
  Terminal terminal(a.has("quiet"));
  const Segmenter segmenter(model, static_cast<int>(a.integer("threads", 0)));
  const Evaluation e = evaluate_model(segmenter, sessions, options, terminal.progress());
  const std::string where = options.roi ? "RoI" : "entire image";
  std::string table = kScoreTableHeader;
  table += write_sweep(e.plain, model.skin_threshold, out, "", "votes, " + where);
  if (options.post_filter) table += write_sweep(e.filtered, model.filtered_skin_threshold, out, "filtered_", "post-filtered, " + where);
  write_importance_plot(model, out, "", "scaled importance (Fig. 4.2)");
  std::printf("%zu images of %zu sessions\n\n%s\n", e.plain.images.size(), sessions.size(), table.c_str());
  std::printf("wrote thresholds.csv, images.csv, f1.png%s%s to %s\n", options.post_filter ? ", filtered_*" : "",
              model.importance.empty() ? "" : ", importance.png", out.string().c_str());
  return 0;
}

}  // namespace handseg::cli

// handseg experiment DATASET --out DIR: the thesis's experiments (chapter 4) on any data set:
// feature sets depth / color / both / subset, trained on the entire image (EI) and on the RoI,
// evaluated on the entire image and inside the RoI, with and without the post-filter; the
// forest-size study of §3.3.2; a Markdown report with tables shaped like Tab. 4.1, 4.2, 4.4, 4.5.

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli.hpp"
#include "usage.hpp"
#include "evaluation_report.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/report/images.hpp"
#include "plots.hpp"
#include "model_options.hpp"

namespace handseg::cli {
namespace {

std::string percent(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f %%", 100 * v);
  return s;
}

struct Trained {
  Model model;
  std::map<std::string, EvaluationSummary> scores;  // "EI", "RoI", "EI filtered", "RoI filtered"
};

}  // namespace

int run_experiment(const std::vector<std::string>& args) {
  const Arguments a(args, usage::experiment);
  if (a.positional().size() != 1) throw UsageError("give the data set folder");
  if (!a.has("out")) throw UsageError("give --out FOLDER for the report");
  namespace fs = std::filesystem;
  const fs::path out = a.get("out");
  Terminal terminal(a.has("quiet"));
  std::vector<Session> training, verification;
  split_sessions(open_dataset(a.positional()[0]), a.number("verify-fraction", 0.25), 1, training,
                 verification);
  if (training.empty() || verification.empty())
    throw Error(a.positional()[0] + ": the experiments need at least two sessions");
  std::vector<Session> extreme;
  if (a.has("extreme")) extreme = open_dataset(a.get("extreme"));
  fs::create_directories(out);
  const std::size_t subset_size = static_cast<std::size_t>(a.integer("subset-size", 60));

  std::map<std::string, Trained> results;  // "depth EI", "both RoI", ...
  std::vector<std::string> order;
  const std::vector<std::string> feature_sets = {"depth", "color", "both", "subset"};
  for (const std::string mode : {"EI", "RoI"}) {
    for (const auto& features : feature_sets) {
      const std::string name = features + " " + mode;
      std::fprintf(stderr, "training %s (%zu training, %zu verification sessions)\n", name.c_str(),
                   training.size(), verification.size());
      ModelTrainingOptions o = model_training_options(a);
      o.features = features == "subset" ? FeatureChoice::all() : FeatureChoice::parse(features);
      o.subset = features == "subset" ? subset_size : 0;
      o.roi = mode == "RoI";
      o.post_filter = features == "both";
      ModelTrainingReport report;
      Trained t;
      t.model = train_model(training, o, terminal.log(), terminal.progress(), &report);
      save_model(t.model, out / (features + "_" + mode + ".model"));
      const Segmenter segmenter(t.model, o.forest.threads);
      for (const bool roi : {false, true}) {
        EvaluationOptions e;
        e.roi = roi;
        e.post_filter = o.post_filter;
        e.min_hand_cm2 = 0;  // §4 scores the forest's votes, every region however small
        const Evaluation ev = evaluate_model(segmenter, verification, e, terminal.progress());
        const std::string area = roi ? "RoI" : "EI";
        t.scores[area] = summarize(ev.plain, t.model.skin_threshold);
        write_sweep(ev.plain, t.model.skin_threshold, out,
                    features + "_" + mode + "_on_" + area + "_", name + " on " + area);
        if (o.post_filter)
          t.scores[area + " filtered"] = summarize(ev.filtered, t.model.filtered_skin_threshold);
      }
      if (!extreme.empty() && mode == "RoI") {
        EvaluationOptions e;
        e.roi = true;
        e.min_hand_cm2 = 0;
        t.scores["extreme"] =
            summarize(evaluate_model(segmenter, extreme, e, terminal.progress()).plain,
                      t.model.skin_threshold);
      }
      write_importance_plot(t.model, out, features + "_" + mode + "_",
                            "scaled importance, " + name);
      results[name] = std::move(t);
      order.push_back(name);
    }
  }

  std::ostringstream md;
  md << "# handseg experiments\n\nData set `" << a.positional()[0] << "`: " << training.size()
     << " training sessions (" <<
      [&] {
        std::size_t n = 0;
        for (auto& s : training) n += s.frames.size();
        return n;
      }()
     << " frames), " << verification.size() << " verification sessions (" <<
      [&] {
        std::size_t n = 0;
        for (auto& s : verification) n += s.frames.size();
        return n;
      }()
     << " frames). Scores are the mean per-image F1 on the verification set; *chosen* at the "
        "threshold "
        "chosen on the training set, *optimal* at the verification set's best threshold (§4). "
        "`subset` is the "
     << subset_size << " most important features of a forest on all 229, retrained.\n\n";
  auto row = [&](const std::string& name, const std::string& area) {
    const EvaluationSummary& s = results[name].scores[area];
    return "| " + name + " | " + percent(s.optimal_f1) + " | " + percent(s.chosen_f1) + " | " +
           std::to_string(s.chosen_threshold) + " | " + percent(s.pooled_f1) + " |\n";
  };
  const std::string header =
      "| model | optimal F1 | chosen F1 | threshold | pooled F1 |\n|---|---|---|---|---|\n";
  md << "## Trained and evaluated on the entire image (like Tab. 4.1)\n\n" << header;
  for (const auto& f : feature_sets) md << row(f + " EI", "EI");
  md << "\n## Trained and evaluated in the RoI (like Tab. 4.2)\n\n" << header;
  for (const auto& f : feature_sets) md << row(f + " RoI", "RoI");
  md << "\n## Inside the RoI: trained on the entire image vs. on the RoI\n\n" << header;
  for (const auto& f : feature_sets) md << row(f + " EI", "RoI") << row(f + " RoI", "RoI");
  if (!extreme.empty()) {
    md << "\n## Extreme cases `" << a.get("extreme")
       << "`, RoI models in the RoI (like Tab. 4.4)\n\n"
       << header;
    for (const auto& f : feature_sets) md << row(f + " RoI", "extreme");
  }
  md << "\n## Post-processing, both features (like Tab. 4.5)\n\n| model | evaluated | without "
        "filter | with filter |\n|---|---|---|---|\n";
  for (const std::string mode : {"EI", "RoI"})
    for (const std::string area : {"EI", "RoI"}) {
      auto& s = results["both " + mode].scores;
      md << "| both " << mode << " | " << area << " | " << percent(s[area].chosen_f1) << " | "
         << percent(s[area + " filtered"].chosen_f1) << " |\n";
    }

  // The forest-size study (§3.3.2): the first k trees of the both-EI forest, and the thesis's
  // vote of groups of 10 trees (3.23).
  std::fprintf(stderr, "forest-size study\n");
  const Model& both = results["both EI"].model;
  md << "\n## Forest size (both features, EI; §3.3.2)\n\n| trees | optimal F1 | at threshold | "
        "group rule (3.23): F1 at t = T (floor(n/2)+1)/(n+1) |\n|---|---|---|---|\n";
  std::vector<PlotSeries> curves;
  const cv::Scalar palette[] = {{200, 90, 30}, {40, 140, 240}, {60, 170, 60},
                                {60, 60, 220}, {150, 60, 150}, {120, 120, 120}};
  for (std::size_t k = 10; k <= both.forest.tree_count(); k += 10) {
    Model part = both;
    part.forest =
        Forest(std::vector<Tree>(both.forest.trees().begin(),
                                 both.forest.trees().begin() + static_cast<std::ptrdiff_t>(k)),
               both.forest.feature_count());
    const Segmenter segmenter(part, model_training_options(a).forest.threads);
    EvaluationOptions e;
    e.min_hand_cm2 = 0;
    const ThresholdSweep sweep =
        evaluate_model(segmenter, verification, e, terminal.progress()).plain;
    const int groups = static_cast<int>(k / 10);
    const double group_fraction = (groups / 2 + 1.0) / (groups + 1.0);
    const int group_threshold =
        static_cast<int>(std::floor(group_fraction * static_cast<double>(k)));
    const auto mean = sweep.mean_f1();
    md << "| " << k << " | " << percent(mean[static_cast<std::size_t>(sweep.best_threshold())])
       << " | " << sweep.best_threshold() << " | "
       << percent(mean[static_cast<std::size_t>(group_threshold)]) << " (t = " << group_threshold
       << ") |\n";
    std::vector<double> scaled(61, 0.0);  // F1 over the threshold as a fraction of k
    for (std::size_t i = 0; i <= 60; ++i)
      scaled[i] = mean[std::min<std::size_t>(mean.size() - 1, i * k / 60)];
    curves.push_back({std::to_string(k) + " trees", scaled, palette[(k / 10 - 1) % 6]});
  }
  write_image_atomically(out / "forest_size.png",
                         line_plot(curves, "mean F1 over the threshold (x: 60 * t / trees)",
                                   "threshold scaled to 60 trees"));
  md << "\n![forest size](forest_size.png)\n";

  // What the thesis found, checked here.
  auto f1 = [&](const std::string& name, const std::string& area) {
    return results[name].scores[area].chosen_f1;
  };
  md << "\n## The thesis's findings on this data\n\n";
  auto finding = [&](bool holds, const std::string& text) {
    md << "- " << (holds ? "holds" : "**does not hold**") << ": " << text << "\n";
  };
  finding(f1("both EI", "EI") >= std::max(f1("depth EI", "EI"), f1("color EI", "EI")) - 0.005,
          "both feature types at least as good as the better of depth and color (EI: " +
              percent(f1("both EI", "EI")) + " vs " +
              percent(std::max(f1("depth EI", "EI"), f1("color EI", "EI"))) + ")");
  finding(f1("both RoI", "RoI") >= f1("both EI", "RoI") - 0.005,
          "training on the RoI is better inside the RoI (both: " + percent(f1("both RoI", "RoI")) +
              " vs " + percent(f1("both EI", "RoI")) + ")");
  finding(std::abs(f1("subset RoI", "RoI") - f1("both RoI", "RoI")) <= 0.01,
          "the " + std::to_string(subset_size) +
              "-feature subset within about a point of all 229 (RoI: " +
              percent(f1("subset RoI", "RoI")) + " vs " + percent(f1("both RoI", "RoI")) + ")");
  finding(f1("both EI", "EI") >= results["both EI"].scores["EI filtered"].chosen_f1,
          "the post-filter does not raise the mean F1 (the thesis: -1.4 points) (" +
              percent(results["both EI"].scores["EI filtered"].chosen_f1) + " with it)");
  const Model& subset = results["subset RoI"].model;
  std::map<std::string, int> groups_in_subset;
  const HandFeatures set = subset.features.hand_features();
  for (auto i : subset.selected) ++groups_in_subset[set.group_name(i)];
  md << "\nThe subset (RoI) holds";
  for (const auto& [g, n] : groups_in_subset) md << " " << n << " " << g;
  md << " features (the thesis: 13 color, 47 depth, no Gabor).\n\nImportance: "
        "![both](both_RoI_importance.png)\n";
  write_file_atomically(out / "report.md", md.str());
  std::printf("%s\nwrote %s\n", md.str().c_str(), (out / "report.md").string().c_str());
  return 0;
}

}  // namespace handseg::cli

// Writing an evaluation: tables, CSV files and plots.

#include "evaluation_report.hpp"

#include <cstdio>
#include <sstream>

#include "handseg/core/atomic_file.hpp"
#include "handseg/report/plots.hpp"

namespace handseg::cli {

EvaluationSummary summarize(const ThresholdSweep& sweep, int chosen) {
  EvaluationSummary s;
  const auto mean = sweep.mean_f1();
  const auto pooled = sweep.pooled_f1();
  s.optimal_threshold = sweep.best_threshold();
  s.optimal_f1 = mean[static_cast<std::size_t>(s.optimal_threshold)];
  s.chosen_threshold = chosen >= 0 ? chosen : s.optimal_threshold;
  s.chosen_f1 = mean[static_cast<std::size_t>(s.chosen_threshold)];
  s.pooled_f1 = pooled[static_cast<std::size_t>(s.chosen_threshold)];
  s.precision = sweep.pooled_precision(s.chosen_threshold);
  s.recall = sweep.pooled_recall(s.chosen_threshold);
  return s;
}

std::string write_sweep(const ThresholdSweep& sweep, int chosen, const std::filesystem::path& dir, const std::string& prefix,
                        const std::string& title) {
  const EvaluationSummary s = summarize(sweep, chosen);
  const auto mean = sweep.mean_f1();
  const auto pooled = sweep.pooled_f1();
  std::ostringstream csv;
  csv << "threshold,mean_f1,pooled_f1,pooled_precision,pooled_recall\n";
  for (int t = 0; t <= sweep.trees; ++t)
    csv << t << "," << mean[static_cast<std::size_t>(t)] << "," << pooled[static_cast<std::size_t>(t)] << ","
        << sweep.pooled_precision(t) << "," << sweep.pooled_recall(t) << "\n";
  write_file_atomically(dir / (prefix + "thresholds.csv"), csv.str());
  std::ostringstream images;
  images << "image,f1,precision,recall,skin_pixels\n";
  for (const auto& h : sweep.images) {
    std::uint64_t skin = 0;
    for (auto c : h.skin) skin += c;
    images << h.name << "," << h.f1(s.chosen_threshold) << "," << h.precision(s.chosen_threshold) << ","
           << h.recall(s.chosen_threshold) << "," << skin << "\n";
  }
  write_file_atomically(dir / (prefix + "images.csv"), images.str());
  const cv::Mat plot = line_plot({{"mean F1 per image", mean, cv::Scalar(200, 90, 30)}, {"pooled F1", pooled, cv::Scalar(40, 140, 240)}},
                                 title, "threshold (votes)", s.chosen_threshold);
  write_image_atomically(dir / (prefix + "f1.png"), plot);
  char row[256];
  std::snprintf(row, sizeof row, "| %s | %d | %.1f %% | %.1f %% | %d | %.1f %% | %.1f %% | %.1f %% |\n", title.c_str(),
                s.chosen_threshold, 100 * s.chosen_f1, 100 * s.optimal_f1, s.optimal_threshold, 100 * s.pooled_f1,
                100 * s.precision, 100 * s.recall);
  return row;
}

bool write_importance_plot(const Model& model, const std::filesystem::path& dir, const std::string& prefix,
                           const std::string& title) {
  if (model.importance.empty() || model.features.kind != FeatureSpace::Kind::Hand) return false;
  const HandFeatures set = model.features.hand_features();
  // In layout order, so that the groups read left to right as in Fig. 4.2.
  std::vector<std::pair<std::uint16_t, double>> by_index;
  for (std::size_t j = 0; j < model.selected.size(); ++j) by_index.emplace_back(model.selected[j], model.importance.scaled[j]);
  std::sort(by_index.begin(), by_index.end());
  std::vector<double> scaled;
  std::vector<std::string> groups;
  for (const auto& [index, value] : by_index) {
    scaled.push_back(value);
    groups.push_back(set.group_name(index));
  }
  write_image_atomically(dir / (prefix + "importance.png"), importance_plot(scaled, groups, title));
  return true;
}

}  // namespace handseg::cli

// Writing an evaluation: tables, CSV files and plots.

#include "evaluation_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "handseg/core/atomic_file.hpp"
#include "plots.hpp"

namespace handseg::cli {

EvaluationSummary summarize(const ThresholdSweep& sweep, std::optional<int> chosen) {
  EvaluationSummary s;
  const auto mean = sweep.mean_f1();
  const auto pooled = sweep.pooled_f1();
  s.optimal_threshold = sweep.best_threshold();
  s.optimal_f1 = mean[static_cast<std::size_t>(s.optimal_threshold)];
  s.chosen_threshold = chosen.value_or(s.optimal_threshold);
  s.chosen_f1 = mean[static_cast<std::size_t>(s.chosen_threshold)];
  s.pooled_f1 = pooled[static_cast<std::size_t>(s.chosen_threshold)];
  s.precision = sweep.pooled_precision(s.chosen_threshold);
  s.recall = sweep.pooled_recall(s.chosen_threshold);
  return s;
}

std::string write_sweep(const ThresholdSweep& sweep, std::optional<int> chosen,
                        const std::filesystem::path& dir, const std::string& prefix,
                        const std::string& title) {
  const EvaluationSummary s = summarize(sweep, chosen);
  const auto mean = sweep.mean_f1();
  const auto pooled = sweep.pooled_f1();
  std::ostringstream csv;
  csv << "threshold,mean_f1,pooled_f1,pooled_precision,pooled_recall\n";
  for (int t = 0; t <= sweep.trees; ++t)
    csv << t << "," << mean[static_cast<std::size_t>(t)] << ","
        << pooled[static_cast<std::size_t>(t)] << "," << sweep.pooled_precision(t) << ","
        << sweep.pooled_recall(t) << "\n";
  write_file_atomically(dir / (prefix + "thresholds.csv"), csv.str());
  std::ostringstream images;
  images << "image,f1,precision,recall,skin_pixels\n";
  for (const auto& h : sweep.images) {
    std::uint64_t skin = 0;
    for (auto c : h.skin) skin += c;
    images << h.name << "," << h.f1(s.chosen_threshold) << "," << h.precision(s.chosen_threshold)
           << "," << h.recall(s.chosen_threshold) << "," << skin << "\n";
  }
  write_file_atomically(dir / (prefix + "images.csv"), images.str());
  const cv::Mat plot = line_plot({{"mean F1 per image", mean, cv::Scalar(200, 90, 30)},
                                  {"pooled F1", pooled, cv::Scalar(40, 140, 240)}},
                                 title, "threshold (votes)", s.chosen_threshold);
  write_image_atomically(dir / (prefix + "f1.png"), plot);
  char row[256];
  std::snprintf(row, sizeof row,
                "| %s | %d | %.1f %% | %.1f %% | %d | %.1f %% | %.1f %% | %.1f %% |\n",
                title.c_str(), s.chosen_threshold, 100 * s.chosen_f1, 100 * s.optimal_f1,
                s.optimal_threshold, 100 * s.pooled_f1, 100 * s.precision, 100 * s.recall);
  return row;
}

std::string write_robustness(const std::vector<RobustnessRow>& rows,
                             const std::filesystem::path& dir) {
  if (rows.empty()) return "";
  const double base = rows.front().scores.chosen_f1;
  std::ostringstream csv, table;
  csv << "change,chosen_threshold,chosen_f1,loss_points,optimal_f1,optimal_threshold\n";
  table << "| change | F1 at threshold " << rows.front().scores.chosen_threshold
        << " | loss (points) | optimal F1 | optimal threshold |\n|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const EvaluationSummary& s = r.scores;
    csv << r.change << "," << s.chosen_threshold << "," << s.chosen_f1 << ","
        << 100 * (base - s.chosen_f1) << "," << s.optimal_f1 << "," << s.optimal_threshold << "\n";
    char line[200];
    std::snprintf(line, sizeof line, "| %s | %.1f %% | %+.1f | %.1f %% | %d |\n", r.change.c_str(),
                  100 * s.chosen_f1, 100 * (base - s.chosen_f1), 100 * s.optimal_f1,
                  s.optimal_threshold);
    table << line;
  }
  write_file_atomically(dir / "robustness.csv", csv.str());
  // Bars of F1 per change, the unchanged frames' level as a line across them.
  const int bar = 92, left = 60, top = 40, h = 300, bottom = 60;
  cv::Mat image(top + h + bottom, left + bar * static_cast<int>(rows.size()) + 20, CV_8UC3,
                cv::Scalar::all(255));
  auto py = [&](double f1) {
    return top + h - static_cast<int>(std::lround(std::clamp(f1, 0.0, 1.0) * h));
  };
  for (int k = 0; k <= 10; ++k) {
    cv::line(image, {left, py(k / 10.0)}, {image.cols - 20, py(k / 10.0)},
             cv::Scalar::all(k % 5 ? 235 : 210), 1);
    detail::axis_text(image, std::to_string(k * 10) + "%", {8, py(k / 10.0) + 4});
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int x0 = left + static_cast<int>(i) * bar + 10;
    const bool lost = base - rows[i].scores.chosen_f1 > 0.03;  // more than 3 points: red
    cv::rectangle(image, {x0, py(rows[i].scores.chosen_f1)}, {x0 + bar - 20, py(0)},
                  i == 0 ? cv::Scalar(150, 150, 150)
                  : lost ? cv::Scalar(60, 60, 220)
                         : cv::Scalar(200, 90, 30),
                  cv::FILLED);
    detail::axis_text(image, rows[i].change, {x0 - 4, top + h + 18}, 0.4);
    char f1[16];
    std::snprintf(f1, sizeof f1, "%.1f", 100 * rows[i].scores.chosen_f1);
    detail::axis_text(image, f1, {x0 + 4, py(rows[i].scores.chosen_f1) - 4}, 0.4);
  }
  cv::line(image, {left, py(base)}, {image.cols - 20, py(base)}, cv::Scalar(80, 80, 80), 1,
           cv::LINE_AA);
  detail::axis_text(image, "mean F1 per image under each change (red: loses more than 3 points)",
                    {left, 24}, 0.5);
  write_image_atomically(dir / "robustness.png", image);
  return table.str();
}

bool write_importance_plot(const Model& model, const std::filesystem::path& dir,
                           const std::string& prefix, const std::string& title) {
  if (model.importance.empty()) return false;
  const HandFeatures set = model.features.hand_features();
  // In layout order, so that the groups read left to right as in Fig. 4.2.
  std::vector<std::pair<std::uint16_t, double>> by_index;
  for (std::size_t j = 0; j < model.selected.size(); ++j)
    by_index.emplace_back(model.selected[j], model.importance.scaled[j]);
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

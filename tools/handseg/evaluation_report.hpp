#pragma once
// Writing an evaluation: tables, CSV files and plots.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "handseg/io/model.hpp"
#include "handseg/pipeline/evaluate_model.hpp"

namespace handseg::cli {

struct EvaluationSummary {
  int chosen_threshold = 0;
  double chosen_f1 = 0, optimal_f1 = 0, pooled_f1 = 0, precision = 0, recall = 0;
  int optimal_threshold = 0;
};

/// Chosen (the model's threshold; none: the optimal one) and optimal scores of a sweep.
EvaluationSummary summarize(const ThresholdSweep& sweep, std::optional<int> chosen_threshold);

/// Writes DIR/PREFIXthresholds.csv, DIR/PREFIXimages.csv and DIR/PREFIXf1.png; returns a
/// Markdown table of the scores.
std::string write_sweep(const ThresholdSweep& sweep, std::optional<int> chosen_threshold,
                        const std::filesystem::path& dir, const std::string& prefix,
                        const std::string& title);

/// One line of a robustness report: a perturbation ("none": the frames as they are) and its scores.
struct RobustnessRow {
  std::string change;
  EvaluationSummary scores;
};

/// Writes DIR/robustness.csv and DIR/robustness.png (F1 at the chosen threshold per change, the
/// unchanged frames first); returns a Markdown table with each change's loss in points.
std::string write_robustness(const std::vector<RobustnessRow>& rows,
                             const std::filesystem::path& dir);

/// Writes DIR/PREFIXimportance.png (scaled importance by feature, colored by group); false when
/// the model has no importance.
bool write_importance_plot(const Model& model, const std::filesystem::path& dir,
                           const std::string& prefix, const std::string& title);

}  // namespace handseg::cli

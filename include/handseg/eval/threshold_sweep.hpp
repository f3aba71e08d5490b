#pragma once
// Scores of a votes map against ground truth for every threshold (§4, (4.2)-(4.7)).

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace handseg {

/// Per-image class counts by vote value: skin[v] ground-truth skin pixels with v votes.
struct VoteHistogram {
  std::vector<std::uint64_t> skin;
  std::vector<std::uint64_t> non_skin;
  std::string name;

  /// F1 of [votes > t] (3.22). An image without ground-truth skin scores 1 when nothing is
  /// predicted and 0 otherwise.
  double f1(int t) const;
  double precision(int t) const;
  double recall(int t) const;
};

/// Counts the labelled ground-truth pixels (mask != 0) of `votes` (CV_8U, 0..trees) by vote
/// value, as the votes are: what the segmenter outputs is what is scored (a model that reads
/// depth gives invalid-depth pixels 0 votes itself).
VoteHistogram count_votes(const cv::Mat& votes, const cv::Mat& mask, int trees,
                          const cv::Rect& area = cv::Rect());

/// A data set's scores for t = 0..trees.
struct ThresholdSweep {
  int trees = 0;
  std::vector<VoteHistogram> images;

  std::vector<double> mean_f1() const;    // mean of per-image F1
  std::vector<double> pooled_f1() const;  // F1 of all pixels together
  /// argmax of the mean F1 (the lowest threshold among equals).
  int best_threshold() const;
  double pooled_precision(int t) const;
  double pooled_recall(int t) const;
};

}  // namespace handseg

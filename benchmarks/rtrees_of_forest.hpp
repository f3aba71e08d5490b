#pragma once
// Our trained forest as a cv::ml::RTrees, so that RTrees is timed on exactly the same trees: the
// forest written in OpenCV's own model format (the YAML that RTrees::save writes) and read back
// by RTrees. Both store a tree's nodes depth first with the left child next, and both send a
// value to the left child when it is <= the split's threshold, so the trees are the same and
// RTrees's majority vote is [votes > T / 2] (a tie goes to class 0 in both).

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <cstdio>
#include <string>

#include "handseg/forest/forest.hpp"

namespace handseg::bench {

inline cv::Ptr<cv::ml::RTrees> rtrees_of_forest(const Forest& forest) {
  const std::size_t features = forest.feature_count();
  std::string yaml = "%YAML:1.0\n---\nopencv_ml_rtrees:\n   format: 3\n   is_classifier: 1\n";
  auto line = [&yaml](const std::string& s) { yaml += s + "\n"; };
  line("   var_all: " + std::to_string(features + 1));
  line("   var_count: " + std::to_string(features));
  line("   ord_var_count: " + std::to_string(features));
  line("   cat_var_count: 1");
  line(
      "   training_params: { use_surrogates: 0, max_categories: 10, regression_accuracy: 0., "
      "max_depth: 64, "
      "min_sample_count: 1, cross_validation_folds: 0, nactive_vars: 0 }");
  line("   global_var_idx: 1");
  auto list = [&](const std::string& name, std::size_t n, const std::string& item,
                  const std::string& last) {
    std::string s = "   " + name + ": [ ";
    for (std::size_t i = 0; i < n; ++i) s += (item.empty() ? std::to_string(i) : item) + ", ";
    line(s + last + " ]");
  };
  list("var_idx", features - 1, "", std::to_string(features - 1));
  list("var_type", features, "0", "1");
  list("cat_ofs", 2 * features - 1, "0", "0");
  line("   class_labels: [ 0, 1 ]");
  list("missing_subst", features, "0.", "0.");
  line("   oob_error: 0.");
  line("   ntrees: " + std::to_string(forest.tree_count()));
  line("   trees:");
  char number[64];
  for (const Tree& tree : forest.trees()) {
    line("      -");
    line("         nodes:");
    // Depths by the depth-first order: a node's children follow it (left at i + 1).
    std::vector<int> depth(tree.nodes.size(), 0);
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
      const TreeNode& n = tree.nodes[i];
      const int leaf_class = n.is_leaf() ? static_cast<int>(n.leaf_class()) : 0;
      std::string node = "            - { depth: " + std::to_string(depth[i]) +
                         ", value: " + std::to_string(leaf_class) +
                         ".0, norm_class_idx: " + std::to_string(leaf_class);
      if (!n.is_leaf()) {
        depth[i + 1] = depth[n.right] = depth[i] + 1;
        std::snprintf(number, sizeof number, "%.9e",
                      static_cast<double>(n.threshold));  // exact for a float
        node += ", splits: [ { var: " + std::to_string(n.feature) +
                ", quality: 1.0, le: " + number + " } ]";
      }
      line(node + " }");
    }
  }
  return cv::Algorithm::loadFromString<cv::ml::RTrees>(yaml);
}

}  // namespace handseg::bench

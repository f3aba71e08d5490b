// handseg train DATASET --model M: a segmentation model from a data set.

#include <cstdio>
#include <sstream>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/io/model_file.hpp"
#include "model_options.hpp"

namespace handseg::cli {

std::string training_summary(const Model& model, const ModelTrainingReport& r) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "trained on " << r.points << " points (" << r.skin_points << " skin) from " << r.images
      << " images: " << model.selected.size() << " features, " << model.forest.tree_count()
      << " trees, " << model.forest.node_count() << " nodes\n";
  out << "  time: features " << r.extract_seconds << " s, forest " << r.train_seconds
      << " s, threshold " << r.threshold_seconds << " s";
  if (model.no_depth) out << ", no-depth forest " << r.no_depth_seconds << " s";
  out << "\n";
  if (model.no_depth)
    out << "  no-depth forest: " << model.no_depth->selected.size()
        << " color and texture features, " << model.no_depth->forest.node_count()
        << " nodes, threshold " << model.no_depth->skin_threshold
        << " votes; it votes on the pixels without valid depth\n";
  out.precision(2);
  out << "  out-of-bag accuracy " << 100 * r.oob_accuracy << " %";
  if (model.skin_threshold && r.training_evaluation.plain.images.empty())
    out << "; threshold " << *model.skin_threshold << " votes (given)";
  else if (model.skin_threshold)
    out << "; chosen threshold " << *model.skin_threshold << " votes (mean F1 on the training set "
        << 100 * r.training_f1 << " %)";
  if (model.filtered_skin_threshold)
    out << "; after the post-filter " << *model.filtered_skin_threshold << " votes";
  out << "\n";
  return out.str();
}

int run_train(const std::vector<std::string>& args) {
  const Arguments a(args, usage::train);
  if (a.positional().size() != 1) throw UsageError("give the data set folder");
  if (!a.has("model")) throw UsageError("give --model FILE to write the model to");
  Terminal terminal(a.has("quiet"));
  const auto sessions = open_dataset(a.positional()[0]);
  ModelTrainingReport report;
  const Model model = train_model(sessions, model_training_options(a), terminal.log(),
                                  terminal.progress(), &report);
  save_model(model, a.get("model"));
  std::fprintf(stderr, "%swrote %s\n", training_summary(model, report).c_str(),
               a.get("model").c_str());
  return 0;
}

}  // namespace handseg::cli

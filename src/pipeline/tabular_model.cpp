// tabular_model: a trained table forest as a model file's contents.

#include "handseg/pipeline/tabular_model.hpp"

namespace handseg {

TabularModel tabular_model(TrainingResult result, std::vector<std::string> column_names,
                           const ForestParameters& parameters, std::string description) {
  TabularModel model;
  model.column_names = std::move(column_names);
  model.forest = std::move(result.forest);
  model.importance = std::move(result.importance);
  model.training.parameters = parameters;
  model.training.parameters.threads = 0;
  model.training.points = result.points;
  model.training.skin_points = result.skin_points;
  model.training.oob_accuracy = result.oob_accuracy;
  model.training.description = std::move(description);
  check_model(model, "tabular model");
  return model;
}

}  // namespace handseg

// tabular_model: a trained table forest as a model file's contents.

#include "handseg/pipeline/tabular_model.hpp"

namespace handseg {

Model tabular_model(TrainingResult result, std::vector<std::string> column_names,
                    const ForestParameters& parameters, std::string description) {
  if (column_names.size() != result.forest.feature_count())
    detail::fail("tabular model: ", column_names.size(), " column names for ",
                 result.forest.feature_count(), " columns");
  Model model;
  for (std::size_t c = 0; c < column_names.size(); ++c)
    model.selected.push_back(static_cast<std::uint16_t>(c));
  model.features = FeatureSpace::tabular(std::move(column_names));
  model.forest = std::move(result.forest);
  model.importance = std::move(result.importance);
  model.training.parameters = parameters;
  model.training.parameters.threads = 0;
  model.training.points = result.points;
  model.training.skin_points = result.skin_points;
  model.training.oob_accuracy = result.oob_accuracy;
  model.training.description = std::move(description);
  return model;
}

}  // namespace handseg

#pragma once
// A model of a forest trained on a table (handseg forest train, handseg.train_forest): every
// column a feature, named, with how it was trained.

#include <string>
#include <vector>

#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/model.hpp"

namespace handseg {

/// The model of `result`, its columns named `column_names` (one per forest column), trained with
/// `parameters` (their thread count is not kept: it is no property of the model, and so the same
/// training gives the same bytes).
TabularModel tabular_model(TrainingResult result, std::vector<std::string> column_names,
                           const ForestParameters& parameters, std::string description);

}  // namespace handseg

// handseg register MODEL DATASET --model OUT: a model with the depth registration of a data set's
// frames, for a model trained without one (docs/features.md, "Depth registration").

#include <cstdio>

#include "cli.hpp"
#include "segmentation_model.hpp"
#include "usage.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/measure_depth_registration.hpp"

namespace handseg::cli {

int run_register(const std::vector<std::string>& args) {
  const Arguments a(args, usage::register_depth);
  std::vector<std::string> positional = a.positional();
  if (positional.size() != 2) throw UsageError("give the model and the data set it was trained on");
  if (!a.has("model")) throw UsageError("give --model FILE to write the model to");
  const std::filesystem::path model_path = take_model_path(positional);
  if (positional.size() != 1)
    throw UsageError("'" + positional[0] + "' is not a model file or an installed model's name");
  Model model = load_model(model_path);
  if (!model.uses_depth())
    throw UsageError(model_path.string() +
                     ": its forest reads no depth, so its depth registration means nothing");
  const auto sessions = open_dataset(positional[0]);
  const MeasuredRegistration m = measure_depth_registration(
      sessions, model.features.reference_focal_px, static_cast<int>(a.integer("threads", 0)));
  std::fprintf(stderr, "%s\n", describe_registration(m).c_str());
  if (!m.registration) {
    std::fprintf(stderr, "handseg register: error: %s: nothing written\n", positional[0].c_str());
    return 1;
  }
  model.features.depth_registration = m.registration;
  save_model(model, a.get("model"));
  std::fprintf(stderr, "wrote %s\n", a.get("model").c_str());
  return 0;
}

}  // namespace handseg::cli

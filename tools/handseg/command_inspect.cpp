// handseg inspect [MODEL]: a model file, or an installed model (the default one without MODEL)

#include <cstdio>

#include "cli.hpp"
#include "segmentation_model.hpp"
#include "usage.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

int run_inspect(const std::vector<std::string>& args) {
  const Arguments a(args, usage::inspect);
  if (a.positional().size() > 1)
    throw UsageError("give one model file (or none for the default model)");
  std::vector<std::string> positional = a.positional();
  const bool installed = positional.empty() || !is_model_file(positional[0]);
  const std::filesystem::path path = take_model_path(positional);
  if (!positional.empty())
    throw UsageError("'" + positional[0] +
                     "' is not a model file, nor an installed model (default, realtime)");
  if (installed) std::printf("%s\n", path.string().c_str());
  // A model with extractors of a program of its own is described, though this tool cannot make
  // them.
  const auto top = static_cast<std::size_t>(a.integer("top", 20));
  if (model_file_kind(path) == ModelKind::Tabular) {
    std::printf("%s", describe_model(load_tabular_model(path), top).c_str());
    return 0;
  }
  const Model model = load_model(path, ExtractorCatalog().keep_unknown());
  std::printf("%s", describe_model(model, top).c_str());
  return 0;
}

}  // namespace handseg::cli

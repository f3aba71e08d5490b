// handseg inspect [MODEL]: a model file, or the installed default model

#include <cstdio>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

int run_inspect(const std::vector<std::string>& args) {
  const Arguments a(args, usage::inspect);
  if (a.positional().size() > 1) throw UsageError("give one model file (or none for the default model)");
  const std::filesystem::path path = a.positional().empty() ? default_model_path() : std::filesystem::path(a.positional()[0]);
  if (a.positional().empty()) std::printf("%s\n", path.string().c_str());
  const Model model = load_model(path);
  std::printf("%s", describe_model(model, static_cast<std::size_t>(a.integer("top", 20))).c_str());
  return 0;
}

}  // namespace handseg::cli

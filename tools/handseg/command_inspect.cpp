// handseg inspect MODEL

#include <cstdio>

#include "cli.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {

int run_inspect(const std::vector<std::string>& args) {
  Arguments a(args, {});
  a.allow_only({"top"});
  if (a.positional().size() != 1) throw UsageError("give one model file");
  const Model model = load_model(a.positional()[0]);
  std::printf("%s", describe_model(model, static_cast<std::size_t>(a.integer("top", 20))).c_str());
  return 0;
}

}  // namespace handseg::cli

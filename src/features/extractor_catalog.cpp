// The extractors a program knows, and how a model's saved extractors are made from them.

#include "handseg/features/extractor_catalog.hpp"

#include <sstream>

#include "handseg/core/error.hpp"
#include "handseg/features/custom_extractors.hpp"

namespace handseg {

SavedExtractor SavedExtractor::of(std::shared_ptr<const Extractor> extractor) {
  if (!extractor) detail::fail("extractors: a null extractor was given");
  SavedExtractor saved;
  saved.name = extractor->name();
  saved.version = extractor->version();
  saved.parameters = extractor->parameters();
  saved.features = extractor->size();
  saved.uses_depth = extractor->uses_depth();
  saved.extractor = std::move(extractor);
  return saved;
}

ExtractorCatalog& ExtractorCatalog::add(const std::string& name, Factory factory) {
  if (!is_valid_extractor_name(name))
    detail::fail("extractor catalog: '", name,
                 "' is not a name of 1 to 64 letters, digits and '_'");
  if (!factory) detail::fail("extractor catalog: the factory of '", name, "' is empty");
  factories_[name] = std::move(factory);
  return *this;
}

std::vector<std::string> ExtractorCatalog::names() const {
  std::vector<std::string> out;
  for (const auto& entry : factories_) out.push_back(entry.first);
  return out;
}

void ExtractorCatalog::make(SavedExtractor& saved, const std::string& what) const {
  const std::string extractor =
      "extractor '" + saved.name + "' (version " + std::to_string(saved.version) + ")";
  const auto found = factories_.find(saved.name);
  if (found == factories_.end()) {
    if (keep_unknown_) return;
    std::ostringstream known;
    for (const auto& entry : factories_) known << (known.tellp() > 0 ? ", " : "") << entry.first;
    detail::fail(what, ": the model's features include the ", extractor,
                 ", which this program does not provide (its extractor catalog has ",
                 factories_.empty() ? std::string("none") : known.str(),
                 "; docs/custom-features.md)");
  }
  std::shared_ptr<const Extractor> made;
  try {
    made = found->second(saved.version, saved.parameters);
  } catch (const std::exception& e) {
    detail::fail(what, ": the ", extractor, " cannot be made: ", e.what());
  }
  if (!made) detail::fail(what, ": the catalog's factory made no ", extractor);
  if (made->name() != saved.name || made->version() != saved.version ||
      made->parameters() != saved.parameters || made->size() != saved.features ||
      made->uses_depth() != saved.uses_depth)
    detail::fail(what, ": the catalog made '", made->name(), "' version ", made->version(),
                 " with ", made->size(), " features and other parameters for the saved ", extractor,
                 " of ", saved.features, " features");
  saved.extractor = std::move(made);
}

}  // namespace handseg

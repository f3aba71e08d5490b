#pragma once
// ExtractorCatalog: the extractors a program knows, by name, for loading models whose features
// include extractors written outside the library (docs/custom-features.md). No global
// registry: a program passes its catalog to load_model.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "handseg/features/extractor.hpp"

namespace handseg {

/// An extractor as a model holds it: what the model file saves, and the extractor itself once
/// a catalog has made it (null before: the model can be described, not segmented).
struct SavedExtractor {
  std::string name;
  std::uint32_t version = 0;
  std::string parameters;
  std::size_t features = 0;
  bool uses_depth = false;
  std::shared_ptr<const Extractor> extractor;

  static SavedExtractor of(std::shared_ptr<const Extractor> extractor);
};

class ExtractorCatalog {
 public:
  /// Makes the extractor of a saved version and parameters; throws (an Error naming what is
  /// wrong) for a version or parameters it cannot read.
  using Factory = std::function<std::shared_ptr<const Extractor>(std::uint32_t version,
                                                                 const std::string& parameters)>;

  /// Adds (or replaces) the factory of extractors named `name`.
  ExtractorCatalog& add(const std::string& name, Factory factory);
  bool has(const std::string& name) const { return factories_.count(name) != 0; }
  std::vector<std::string> names() const;

  /// With `keep` true, a model whose extractors the catalog lacks still loads, those extractors
  /// unmade: it can be described (names, importance), not segmented or trained on.
  ExtractorCatalog& keep_unknown(bool keep = true) {
    keep_unknown_ = keep;
    return *this;
  }
  bool keeps_unknown() const { return keep_unknown_; }

  /// Makes `saved.extractor` from the catalog; checks that what it made has the saved name,
  /// version, parameters and feature count. `what` names the model for messages.
  void make(SavedExtractor& saved, const std::string& what) const;

 private:
  std::map<std::string, Factory> factories_;
  bool keep_unknown_ = false;
};

}  // namespace handseg

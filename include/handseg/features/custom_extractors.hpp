#pragma once
// CustomExtractors: extractors written outside the library (features/extractor.hpp), chosen at
// run time, as one member of a FeatureSet: their features follow the members before them (the
// 229 of (3.21) in HandFeatures), their planes follow the built-in planes and those of the
// extractors before them. A FeatureSet composes an extractor given as its template argument
// through the same class. Compiled in src/features/custom_extractors.cpp.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"
#include "handseg/features/extractor.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

class CustomExtractors {
 public:
  CustomExtractors() : CustomExtractors(std::vector<std::shared_ptr<const Extractor>>{}) {}
  /// Checks each extractor (a valid, unique name; features on its own planes within
  /// kPlaneBorder; planes within plane::capacity) and fails naming the one that is wrong.
  explicit CustomExtractors(std::vector<std::shared_ptr<const Extractor>> extractors);

  /// Puts the extractors' planes from plane `first` on (plane::count until told); FeatureSet
  /// calls it so that its members' planes follow each other. Fails when they pass
  /// plane::capacity.
  void place_planes(std::size_t first);
  /// The planes the extractors prepare, in all.
  std::size_t plane_count() const { return first_plane_.back() - first_plane_.front(); }

  const std::vector<std::shared_ptr<const Extractor>>& extractors() const { return extractors_; }
  bool empty() const { return extractors_.empty(); }

  std::size_t size() const { return first_feature_.empty() ? 0 : first_feature_.back(); }
  FeatureDescriptor descriptor(std::size_t i) const;
  std::string name(std::size_t i) const;
  /// The extractor's name: features group by extractor in importance plots.
  std::string group_name(std::size_t i) const;
  bool uses_depth(std::size_t i) const;

  /// Adds the built-in planes read by the extractors that prepare a plane of `needed`.
  void add_inputs(PlaneMask& needed) const;
  /// The farthest an extractor preparing a plane of `needed` reads (Extractor::reach).
  int reach(const PlaneMask& needed) const;
  /// Makes the extractors' needed planes over `area` (or the whole frame), after the built-in
  /// planes they read.
  void prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads,
               const std::optional<cv::Rect>& area = std::nullopt) const;

 private:
  // Which extractor holds feature i, and feature i's index within it.
  std::pair<std::size_t, std::size_t> locate(std::size_t i) const;
  bool any_plane_needed(std::size_t e, const PlaneMask& needed) const;

  std::vector<std::shared_ptr<const Extractor>> extractors_;
  std::vector<std::size_t> first_feature_;  // per extractor, then the total
  std::vector<std::uint16_t> first_plane_;  // per extractor, then the end
};

/// Whether `name` may name an extractor: 1 to 64 letters, digits and '_'.
bool is_valid_extractor_name(const std::string& name);

}  // namespace handseg

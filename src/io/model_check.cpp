// The rules every model keeps (io/model.hpp, check_model): one place, for models made in code,
// saved or loaded.

#include <cmath>

#include "handseg/core/error.hpp"
#include "handseg/io/model.hpp"

namespace handseg {
namespace {

void check_selection(const std::vector<std::uint16_t>& selected, const Forest& forest,
                     const FeatureSpace& space, const std::string& what, const char* which) {
  if (selected.empty()) detail::fail(what, ": the ", which, "selects no features");
  for (const auto i : selected)
    if (i >= space.size())
      detail::fail(what, ": the ", which, "selects feature ", i, " of a space of ", space.size());
  if (forest.tree_count() == 0) detail::fail(what, ": the ", which, "has no trees");
  if (forest.feature_count() != selected.size())
    detail::fail(what, ": the ", which, "forest reads ", forest.feature_count(), " columns for ",
                 selected.size(), " selected features");
}

void check_threshold(const std::optional<int>& t, int trees, const std::string& what,
                     const char* which) {
  if (t && (*t < 0 || *t > trees))
    detail::fail(what, ": the ", which, "threshold ", *t, " is outside 0..", trees,
                 ", the votes of its trees");
}

// Importance lists empty or one finite value per forest column, all three alike.
void check_importance(const Importance& i, std::size_t columns, const std::string& what) {
  for (const auto* list : {&i.normalized, &i.scaled, &i.spread}) {
    if (!list->empty() && list->size() != columns)
      detail::fail(what, ": an importance list has ", list->size(), " values for ", columns,
                   " selected features");
    for (const double v : *list)
      if (!std::isfinite(v)) detail::fail(what, ": an importance value is not a finite number");
  }
  if (i.normalized.size() != i.scaled.size() || i.scaled.size() != i.spread.size())
    detail::fail(what, ": the importance lists differ in length");
}

}  // namespace

void check_model(const TabularModel& m, const std::string& what) {
  if (m.forest.tree_count() == 0) detail::fail(what, ": the tabular model has no trees");
  if (m.column_names.empty() || m.forest.feature_count() != m.column_names.size())
    detail::fail(what, ": the tabular model's forest reads ", m.forest.feature_count(),
                 " columns and it names ", m.column_names.size());
  check_importance(m.importance, m.column_names.size(), what);
}

void check_model(const Model& m, const std::string& what) {
  check_selection(m.selected, m.forest, m.features, what, "model ");
  const int trees = static_cast<int>(m.forest.tree_count());
  check_threshold(m.skin_threshold, trees, what, "skin ");
  check_threshold(m.filtered_skin_threshold, trees, what, "post-filter ");
  check_importance(m.importance, m.selected.size(), what);
  if (const auto& c = m.features.color_constancy)
    if (!is_valid_shades_of_gray(*c))
      detail::fail(what, ": the color constancy's norm p is ", c->p, ", not within 1..16");
  const double smoothing = m.features.color_smoothing_px;
  if (!is_valid_color_smoothing(smoothing))
    detail::fail(what, ": the color smoothing's sigma is ", smoothing, " px, not within 0..",
                 kMaxColorSmoothingPx);
  if (const auto& r = m.features.depth_registration) {
    if (!is_valid_depth_registration(*r))
      detail::fail(what, ": the depth registration's offsets ", r->min_dx, "..", r->max_dx, ", ",
                   r->min_dy, "..", r->max_dy, " px are not ranges within -", kDepthOffsetSearchPx,
                   "..", kDepthOffsetSearchPx);
    if (!m.uses_depth())
      detail::fail(what, ": a depth registration beside a forest that reads no depth");
  }
  if (!m.no_depth) return;
  const NoDepthForest& n = *m.no_depth;
  if (!m.uses_depth())
    detail::fail(what, ": a no-depth forest beside a forest that reads no depth");
  check_selection(n.selected, n.forest, m.features, what, "no-depth ");
  for (const auto f : n.selected)
    if (m.features.uses_depth(f))
      detail::fail(what, ": the no-depth forest reads feature ", f,
                   ", which is not a color or texture feature");
  if (n.forest.tree_count() != m.forest.tree_count())
    detail::fail(what, ": the no-depth forest has ", n.forest.tree_count(),
                 " trees; it must have the model's ", trees);
  if (!m.skin_threshold || *m.skin_threshold >= trees || n.skin_threshold < 0 ||
      n.skin_threshold >= trees)
    detail::fail(what, ": a model with a no-depth forest needs both skin thresholds within 0..",
                 trees - 1, " (",
                 m.skin_threshold ? std::to_string(*m.skin_threshold) : std::string("none"), ", ",
                 n.skin_threshold, ")");
}

}  // namespace handseg

#pragma once
// The known name closest to a mistyped one, for "did you mean" in error messages.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace handseg::cli {

/// Levenshtein distance: insertions, deletions and substitutions of one character.
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The candidate nearest to `name` when it is near enough to be a typo of it (at most a third
/// of its characters, and at least 1, changed), or one that `name` begins; else nothing.
inline std::optional<std::string> closest_name(const std::string& name,
                                               const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(1, name.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = c.rfind(name, 0) == 0 && !name.empty() ? 1 : edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

}  // namespace handseg::cli

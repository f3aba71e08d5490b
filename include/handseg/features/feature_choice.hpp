#pragma once
// Which features of a layout a model trains on (docs/features.md): groups of families (every
// feature, the color and texture ones, the depth ones), index ranges and feature names, in any
// mix. `handseg train --features` text parses into one.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "handseg/core/error.hpp"

namespace handseg {

class FeatureChoice {
 public:
  /// Every feature of the layout, extractors written outside the library included.
  static FeatureChoice all() { return FeatureChoice({Item(Item::Kind::All)}); }
  /// The features that read color or texture only (no depth).
  static FeatureChoice color() { return FeatureChoice({Item(Item::Kind::Color)}); }
  /// The features that read depth.
  static FeatureChoice depth() { return FeatureChoice({Item(Item::Kind::Depth)}); }
  /// The features first..last (both included) of the layout.
  static FeatureChoice range(std::size_t first, std::size_t last);
  /// These features, in this order.
  static FeatureChoice indices(const std::vector<std::uint16_t>& indices);
  /// The feature of this name ("lab[0,0].a", "depth.3"; docs/features.md).
  static FeatureChoice named(std::string name);

  /// Text as `--features` takes it: "both" (or "all"), "color", "depth", index ranges and names
  /// separated by commas ("0-26,81,lab[-1,0].a,depth.3"). Throws, naming the item, on an empty
  /// item or a range that runs backwards.
  static FeatureChoice parse(const std::string& text);
  /// The text that parses back to this choice.
  std::string text() const;

  /// This choice followed by `more`.
  FeatureChoice then(const FeatureChoice& more) const;

  /// The chosen features' indices in `set` (a FeatureSet), in the order chosen. Throws on an
  /// index out of range, an unknown name, or a feature chosen twice.
  template <class Set>
  std::vector<std::uint16_t> resolve(const Set& set) const {
    std::vector<std::uint16_t> out;
    for (const Item& item : items_) {
      std::vector<std::uint16_t> some;
      switch (item.kind) {
        case Item::Kind::All:
          some = set.all();
          break;
        case Item::Kind::Color:
          some = set.color_only();
          break;
        case Item::Kind::Depth:
          some = set.depth_only();
          break;
        case Item::Kind::Range:
          for (std::size_t i = item.first; i <= item.last; ++i) some.push_back(set.check(i));
          break;
        case Item::Kind::Name:
          some.push_back(set.index_of(item.name));
          break;
      }
      out.insert(out.end(), some.begin(), some.end());
    }
    std::vector<bool> seen(set.size(), false);
    for (const std::uint16_t i : out) {
      if (seen[i])
        detail::fail("feature choice '", text(), "' chooses feature ", i, " (", set.name(i),
                     ") twice");
      seen[i] = true;
    }
    return out;
  }

  friend bool operator==(const FeatureChoice& a, const FeatureChoice& b) {
    return a.text() == b.text();
  }

 private:
  struct Item {
    enum class Kind { All, Color, Depth, Range, Name };
    explicit Item(Kind k, std::size_t f = 0, std::size_t l = 0, std::string n = {})
        : kind(k), first(f), last(l), name(std::move(n)) {}
    Kind kind;
    std::size_t first, last;  // Range
    std::string name;         // Name
  };
  explicit FeatureChoice(std::vector<Item> items) : items_(std::move(items)) {}

  std::vector<Item> items_;
};

}  // namespace handseg

// FeatureChoice's text form: parsing `--features` and writing it back (docs/features.md).

#include "handseg/features/feature_choice.hpp"

#include <stdexcept>
#include <utility>

namespace handseg {

FeatureChoice FeatureChoice::range(std::size_t first, std::size_t last) {
  if (last < first) detail::fail("feature range ", first, "-", last, " runs backwards");
  return FeatureChoice({Item(Item::Kind::Range, first, last)});
}

FeatureChoice FeatureChoice::indices(const std::vector<std::uint16_t>& indices) {
  std::vector<Item> items;
  for (const std::uint16_t i : indices) items.emplace_back(Item::Kind::Range, i, i);
  return FeatureChoice(std::move(items));
}

FeatureChoice FeatureChoice::named(std::string name) {
  if (name.empty()) detail::fail("a feature name is empty");
  return FeatureChoice({Item(Item::Kind::Name, 0, 0, std::move(name))});
}

FeatureChoice FeatureChoice::then(const FeatureChoice& more) const {
  std::vector<Item> items = items_;
  items.insert(items.end(), more.items_.begin(), more.items_.end());
  return FeatureChoice(std::move(items));
}

FeatureChoice FeatureChoice::parse(const std::string& text) {
  std::vector<Item> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    // Names contain commas inside brackets ("rgb[-1,0].r"): split on commas outside them.
    std::size_t end = start;
    int brackets = 0;
    while (end < text.size() && (text[end] != ',' || brackets > 0)) {
      if (text[end] == '[') ++brackets;
      if (text[end] == ']') --brackets;
      ++end;
    }
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    if (item.empty()) detail::fail("feature choice '", text, "' has an empty item");
    if (item == "both" || item == "all") {
      items.emplace_back(Item::Kind::All);
    } else if (item == "color") {
      items.emplace_back(Item::Kind::Color);
    } else if (item == "depth") {
      items.emplace_back(Item::Kind::Depth);
    } else if (item.find_first_not_of("0123456789-") == std::string::npos) {
      const auto dash = item.find('-');
      std::size_t first = 0, last = 0;
      try {
        first = std::stoul(item.substr(0, dash));
        last = dash == std::string::npos ? first : std::stoul(item.substr(dash + 1));
      } catch (const std::logic_error&) {
        detail::fail("feature choice '", text, "': '", item, "' is not an index or a range");
      }
      if (last < first) detail::fail("feature range '", item, "' runs backwards");
      items.emplace_back(Item::Kind::Range, first, last);
    } else {
      items.push_back(named(item).items_.front());
    }
  }
  return FeatureChoice(std::move(items));
}

std::string FeatureChoice::text() const {
  std::string out;
  for (const Item& item : items_) {
    if (!out.empty()) out += ',';
    switch (item.kind) {
      case Item::Kind::All:
        out += "both";
        break;
      case Item::Kind::Color:
        out += "color";
        break;
      case Item::Kind::Depth:
        out += "depth";
        break;
      case Item::Kind::Range:
        out += std::to_string(item.first);
        if (item.last != item.first) out += "-" + std::to_string(item.last);
        break;
      case Item::Kind::Name:
        out += item.name;
        break;
    }
  }
  return out;
}

}  // namespace handseg

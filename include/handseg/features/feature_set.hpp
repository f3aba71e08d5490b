#pragma once
// FeatureSet<Families...>: feature families composed at compile time into one feature layout,
// with a stable name per feature, subsets, per-frame preparation of only the needed planes, and
// the one evaluation path shared by bulk extraction and lazy per-pixel evaluation. A family is a
// built-in one (ColorPatch, GaborBank, DepthDifference), the run-time list CustomExtractors, or
// any extractor of the concept of features/extractor_of.hpp, composed through CustomExtractors:
// an extractor of one's own is the same class as a template argument and in a model file.

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/features/color_constancy.hpp"
#include "handseg/features/color_patch.hpp"
#include "handseg/features/color_smoothing.hpp"
#include "handseg/features/custom_extractors.hpp"
#include "handseg/features/depth_difference.hpp"
#include "handseg/features/extractor_of.hpp"
#include "handseg/features/gabor_bank.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

/// A pixel position: x is the column, y the row.
using Pixel = cv::Point;

namespace detail {

/// An extractor of the concept as a member of a FeatureSet: a CustomExtractors of one, which
/// gives it its planes, names and checks as it gives them to the extractors of a model file.
template <class E>
class ExtractorMember : public CustomExtractors {
  using Held = std::conditional_t<std::is_base_of_v<Extractor, E>, E, ExtractorOf<E>>;

 public:
  ExtractorMember() : ExtractorMember(E{}) {}
  explicit ExtractorMember(E extractor)
      : ExtractorMember(std::make_shared<const Held>(std::move(extractor))) {}

  const E& get() const {
    if constexpr (std::is_base_of_v<Extractor, E>)
      return *held_;
    else
      return held_->get();
  }

 private:
  explicit ExtractorMember(std::shared_ptr<const Held> held)
      : CustomExtractors({held}), held_(std::move(held)) {}
  std::shared_ptr<const Held> held_;
};

template <class Family>
using feature_family_t =
    std::conditional_t<is_extractor_v<Family>, ExtractorMember<Family>, Family>;

// A family that reads built-in planes and around the pixel (CustomExtractors) has add_inputs.
template <class F>
using add_inputs_member = decltype(std::declval<const F&>().add_inputs(std::declval<PlaneMask&>()));

}  // namespace detail

template <class... Families>
class FeatureSet {
 public:
  FeatureSet() { place_planes(); }
  explicit FeatureSet(Families... families) : extractors_(std::move(families)...) {
    place_planes();
  }

  /// The member of type Family (an extractor of the concept: the extractor given).
  template <class Family>
  const Family& get() const {
    if constexpr (is_extractor_v<Family>)
      return std::get<detail::ExtractorMember<Family>>(extractors_).get();
    else
      return std::get<Family>(extractors_);
  }

  /// Color constancy applied to each frame's color before its planes (features/
  /// color_constancy.hpp); none by default. The extractors see the balanced colors.
  void set_color_constancy(std::optional<ShadesOfGray> c) { color_constancy_ = c; }
  const std::optional<ShadesOfGray>& color_constancy() const { return color_constancy_; }

  /// A Gaussian smoothing of each frame's color (after its balance) before every plane, of this
  /// sigma in pixels; 0 (the default) leaves the colors as they are. It averages the camera's
  /// noise out of the per-pixel color features, which a dim room raises (docs/features.md).
  void set_color_smoothing(double sigma_px) {
    if (!is_valid_color_smoothing(sigma_px))
      detail::fail("a color smoothing of sigma ", sigma_px, " px is not within 0..",
                   kMaxColorSmoothingPx);
    color_smoothing_px_ = sigma_px;
  }
  double color_smoothing() const { return color_smoothing_px_; }

  /// Number of features in the full layout.
  std::size_t size() const {
    return std::apply([](const auto&... e) { return (std::size_t{0} + ... + e.size()); },
                      extractors_);
  }

  FeatureDescriptor descriptor(std::size_t index) const {
    return visit(index, [](const auto& e, std::size_t local) { return e.descriptor(local); });
  }
  std::vector<FeatureDescriptor> descriptors(const std::vector<std::uint16_t>& indices) const {
    std::vector<FeatureDescriptor> out;
    out.reserve(indices.size());
    for (auto i : indices) out.push_back(descriptor(i));
    return out;
  }
  std::string name(std::size_t index) const {
    return visit(index, [](const auto& e, std::size_t local) { return e.name(local); });
  }
  /// "rgb", "hsv", "lab", "gabor", "depth", or the name of an extractor written outside the
  /// library.
  std::string group_name(std::size_t index) const {
    return visit(index,
                 [](const auto& e, std::size_t local) { return std::string(e.group_name(local)); });
  }
  bool uses_depth(std::size_t index) const {
    return visit(index, [](const auto& e, std::size_t local) { return e.uses_depth(local); });
  }

  /// The index of a feature by its name; throws when no feature has it.
  std::uint16_t index_of(const std::string& name_wanted) const {
    for (std::size_t i = 0; i < size(); ++i)
      if (name(i) == name_wanted) return static_cast<std::uint16_t>(i);
    detail::fail("no feature is named '", name_wanted, "'");
  }

  /// Indices of every feature, of the depth features only, or of the image features only.
  std::vector<std::uint16_t> all() const {
    return where([](bool) { return true; });
  }
  std::vector<std::uint16_t> depth_only() const {
    return where([](bool depth) { return depth; });
  }
  std::vector<std::uint16_t> color_only() const {
    return where([](bool depth) { return !depth; });
  }

  /// The planes that these features read, and the built-in planes from which an extractor
  /// written outside the library computes its own.
  PlaneMask planes_needed(const std::vector<std::uint16_t>& indices) const {
    PlaneMask mask;
    for (auto i : indices) {
      const FeatureDescriptor d = descriptor(check(i));
      if (d.kind == FeatureDescriptor::Kind::PlaneSample) mask.set(d.plane);
    }
    std::apply([&](const auto&... e) { (add_inputs_of(e, mask), ...); }, extractors_);
    return mask;
  }

  /// Validates the frame and computes the planes in `needed` (keeping buffers of `out`), over
  /// the whole frame or only over `area` (features of a pixel then need the pixel and its
  /// plane-sample neighbours inside it). Gabor planes over an area come from a transform of the
  /// area alone: equal to the whole frame's up to the transform's rounding (both 1e-5 from (3.18)).
  void prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out, int threads = 0,
               const std::string& what = "frame",
               std::optional<cv::Rect> area = std::nullopt) const {
    validate(frame, what);
    // An extractor that reads around a pixel (Extractor::reach) gets the area grown by it, so
    // that its values in the area equal the whole frame's.
    int reach = 0;
    std::apply([&](const auto&... e) { ((reach = std::max(reach, reach_of(e, needed))), ...); },
               extractors_);
    if (area && reach > 0)
      area = cv::Rect(area->x - reach, area->y - reach, area->width + 2 * reach,
                      area->height + 2 * reach);
    Frame adjusted;
    const bool adjust = color_constancy_ || color_smoothing_px_ > 0.0;
    if (adjust) {
      adjusted = frame;
      if (color_constancy_) adjusted.color = balance_colors(frame.color, *color_constancy_);
      if (color_smoothing_px_ > 0.0)
        adjusted.color = smoothed_colors(adjusted.color, color_smoothing_px_);
    }
    const Frame& input = adjust ? adjusted : frame;
    out.ready.reset();
    out.area = area_to_prepare(frame, area);
    out.rows = frame.rows();
    out.cols = frame.cols();
    out.depth = frame.depth;
    out.color = input.color;
    double max_depth = 0.0;
    cv::minMaxLoc(frame.depth, nullptr, &max_depth);
    out.max_depth = static_cast<std::uint16_t>(max_depth);
    std::apply([&](const auto&... e) { (e.prepare(input, needed, out, threads, area), ...); },
               extractors_);
    fill_plane_borders(out);
  }

  /// Bulk extraction: values[j * pixels.size() + p] = feature j of `features` at pixels[p]
  /// (column-major, as training wants it). The same `evaluate` as lazy traversal.
  static void extract(const PreparedFrame& frame, const std::vector<FeatureDescriptor>& features,
                      const std::vector<Pixel>& pixels, float* values, std::size_t column_stride) {
    for (std::size_t j = 0; j < features.size(); ++j) {
      float* column = values + j * column_stride;
      for (std::size_t p = 0; p < pixels.size(); ++p)
        column[p] = evaluate(frame, features[j], pixels[p].x, pixels[p].y);
    }
  }

  std::uint16_t check(std::size_t index) const {
    if (index >= size())
      detail::fail("feature index ", index, " is out of range (", size(), " features)");
    return static_cast<std::uint16_t>(index);
  }

 private:
  // Extractors (CustomExtractors) read built-in planes and around the pixel; the built-in
  // families read neither.
  template <class Family>
  static void add_inputs_of(const Family& f, PlaneMask& mask) {
    if constexpr (detail::detected<Family, detail::add_inputs_member>::value) f.add_inputs(mask);
  }
  template <class Family>
  static int reach_of(const Family& f, const PlaneMask& needed) {
    if constexpr (detail::detected<Family, detail::add_inputs_member>::value)
      return f.reach(needed);
    else
      return 0;
  }
  // The extractors' planes follow the built-in ones, member after member; their names are
  // unique across the members, as within one.
  void place_planes() {
    std::size_t next = plane::count;
    std::set<std::string> names;
    auto place = [&](auto& f) {
      if constexpr (std::is_base_of_v<CustomExtractors, std::decay_t<decltype(f)>>) {
        f.place_planes(next);
        next += f.plane_count();
        for (const auto& e : f.extractors())
          if (!names.insert(e->name()).second)
            detail::fail("extractor '", e->name(), "' is given twice");
      }
    };
    std::apply([&](auto&... f) { (place(f), ...); }, extractors_);
  }

  template <class Function, std::size_t... I>
  auto visit_impl(std::size_t index, Function&& f, std::index_sequence<I...>) const {
    using Result = decltype(f(std::get<0>(extractors_), std::size_t{0}));
    Result result{};
    bool found = false;
    auto try_one = [&](const auto& e) {
      if (found) return;
      if (index < e.size()) {
        result = f(e, index);
        found = true;
      } else {
        index -= e.size();
      }
    };
    (try_one(std::get<I>(extractors_)), ...);
    if (!found) detail::fail("feature index is out of range (", size(), " features)");
    return result;
  }
  template <class Function>
  auto visit(std::size_t index, Function&& f) const {
    return visit_impl(index, std::forward<Function>(f), std::index_sequence_for<Families...>{});
  }
  template <class Predicate>
  std::vector<std::uint16_t> where(Predicate keep) const {
    std::vector<std::uint16_t> out;
    for (std::size_t i = 0; i < size(); ++i)
      if (keep(uses_depth(i))) out.push_back(static_cast<std::uint16_t>(i));
    return out;
  }

  std::tuple<detail::feature_family_t<Families>...> extractors_;
  std::optional<ShadesOfGray> color_constancy_;
  double color_smoothing_px_ = 0.0;
};

/// The thesis's 229-feature layout (3.21): RGB, HSV, CIELAB patches, Gabor bank, depth pairs;
/// then the features of extractors written outside the library, if any (features/extractor.hpp).
using HandFeatures = FeatureSet<ColorPatch<RgbSpace>, ColorPatch<HsvSpace>, ColorPatch<LabSpace>,
                                GaborBank, DepthDifference, CustomExtractors>;

/// The layout with given Gabor and depth parameters, extractors of one's own after the 229, and
/// the colors balanced per frame when `color_constancy` is given, and smoothed by a Gaussian of
/// `color_smoothing_px` when it is above 0.
inline HandFeatures make_hand_features(
    const GaborBank::Parameters& gabor = {}, const DepthDifference& depth = DepthDifference(),
    std::vector<std::shared_ptr<const Extractor>> extractors = {},
    std::optional<ShadesOfGray> color_constancy = std::nullopt, double color_smoothing_px = 0.0) {
  HandFeatures set(ColorPatch<RgbSpace>(), ColorPatch<HsvSpace>(), ColorPatch<LabSpace>(),
                   GaborBank(gabor), depth, CustomExtractors(std::move(extractors)));
  set.set_color_constancy(color_constancy);
  set.set_color_smoothing(color_smoothing_px);
  return set;
}

}  // namespace handseg

#pragma once
// The extractor concept (docs/custom-features.md): any class with an extractor's methods, no
// base class needed, is an extractor. It composes at compile time as an argument of
// FeatureSet<...> (features/feature_set.hpp), and ExtractorOf<E> / make_extractor make it the
// run-time Extractor (features/extractor.hpp) that model files name and an ExtractorCatalog
// makes: one declaration of an extractor, both ways of composing it.
//
// Required: name(), version(), plane_count(), size(), prepare(const ExtractorPlanes&), all const.
// Optional, with the defaults of Extractor's: parameters(), feature_name(k), feature(k),
// uses_depth(), reach(), inputs().

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "handseg/features/extractor.hpp"

namespace handseg {

namespace detail {

// Whether Op<E> names a type: E has the member Op asks for.
template <class E, template <class> class Op, class = void>
struct detected : std::false_type {};
template <class E, template <class> class Op>
struct detected<E, Op, std::void_t<Op<E>>> : std::true_type {};

// The optional members of the concept.
template <class E>
using parameters_member = decltype(std::declval<const E&>().parameters());
template <class E>
using feature_name_member = decltype(std::declval<const E&>().feature_name(std::size_t{0}));
template <class E>
using feature_member = decltype(std::declval<const E&>().feature(std::size_t{0}));
template <class E>
using uses_depth_member = decltype(std::declval<const E&>().uses_depth());
template <class E>
using reach_member = decltype(std::declval<const E&>().reach());
template <class E>
using inputs_member = decltype(std::declval<const E&>().inputs());

}  // namespace detail

/// Whether E has the extractor concept's required methods.
template <class E, class = void>
struct is_extractor : std::false_type {};
template <class E>
struct is_extractor<E, std::void_t<decltype(std::string(std::declval<const E&>().name())),
                                   decltype(std::uint32_t(std::declval<const E&>().version())),
                                   decltype(std::size_t(std::declval<const E&>().plane_count())),
                                   decltype(std::size_t(std::declval<const E&>().size())),
                                   decltype(std::declval<const E&>().prepare(
                                       std::declval<const ExtractorPlanes&>()))>> : std::true_type {
};
template <class E>
constexpr bool is_extractor_v = is_extractor<E>::value;

/// An extractor of the concept as the run-time Extractor: each method is E's, or Extractor's
/// default where E has none.
template <class E>
class ExtractorOf final : public Extractor {
  static_assert(is_extractor_v<E>,
                "an extractor needs const name(), version(), plane_count(), size() and "
                "prepare(const ExtractorPlanes&) (docs/custom-features.md)");

 public:
  explicit ExtractorOf(E extractor) : extractor_(std::move(extractor)) {}

  /// The extractor it holds.
  const E& get() const { return extractor_; }

  std::string name() const override { return extractor_.name(); }
  std::uint32_t version() const override { return extractor_.version(); }
  std::string parameters() const override {
    if constexpr (detail::detected<E, detail::parameters_member>::value)
      return extractor_.parameters();
    else
      return Extractor::parameters();
  }
  std::size_t plane_count() const override { return extractor_.plane_count(); }
  std::size_t size() const override { return extractor_.size(); }
  std::string feature_name(std::size_t k) const override {
    if constexpr (detail::detected<E, detail::feature_name_member>::value)
      return extractor_.feature_name(k);
    else
      return Extractor::feature_name(k);
  }
  ExtractorFeature feature(std::size_t k) const override {
    if constexpr (detail::detected<E, detail::feature_member>::value)
      return extractor_.feature(k);
    else
      return Extractor::feature(k);
  }
  bool uses_depth() const override {
    if constexpr (detail::detected<E, detail::uses_depth_member>::value)
      return extractor_.uses_depth();
    else
      return Extractor::uses_depth();
  }
  int reach() const override {
    if constexpr (detail::detected<E, detail::reach_member>::value)
      return extractor_.reach();
    else
      return Extractor::reach();
  }
  PlaneMask inputs() const override {
    if constexpr (detail::detected<E, detail::inputs_member>::value)
      return extractor_.inputs();
    else
      return Extractor::inputs();
  }
  void prepare(const ExtractorPlanes& planes) const override { extractor_.prepare(planes); }

 private:
  E extractor_;
};

/// The run-time Extractor of an extractor of the concept (for ModelTrainingOptions::extractors
/// and an ExtractorCatalog's factories). A class derived from Extractor is kept as it is.
template <class E>
std::shared_ptr<const Extractor> make_extractor(E extractor) {
  if constexpr (std::is_base_of_v<Extractor, E>)
    return std::make_shared<const E>(std::move(extractor));
  else
    return std::make_shared<const ExtractorOf<E>>(std::move(extractor));
}

}  // namespace handseg

// The extractors written outside the library, composed after the built-in ones.

#include "handseg/features/custom_extractors.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "handseg/core/error.hpp"

namespace handseg {

bool is_valid_extractor_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

const cv::Mat& ExtractorPlanes::input(std::uint16_t id) const {
  if (id >= plane::count || !prepared_.ready[id])
    detail::fail("extractor: built-in plane ", id,
                 " was read but not prepared; list it in the extractor's inputs()");
  return prepared_.planes[id];
}

cv::Mat& ExtractorPlanes::output(std::size_t k) const {
  if (k >= count_) detail::fail("extractor: output plane ", k, " of ", count_, " planes");
  return prepared_.planes[first_ + k];
}

CustomExtractors::CustomExtractors(std::vector<std::shared_ptr<const Extractor>> extractors)
    : extractors_(std::move(extractors)) {
  std::set<std::string> names;
  std::size_t features = 0;
  std::size_t planes = plane::count;
  for (const auto& e : extractors_) {
    if (!e) detail::fail("extractors: a null extractor was given");
    const std::string name = e->name();
    const std::string what = "extractor '" + name + "'";
    if (!is_valid_extractor_name(name))
      detail::fail(what,
                   ": a name is 1 to 64 letters, digits and '_' (it is saved in model files)");
    if (!names.insert(name).second) detail::fail(what, " is given twice");
    if (e->size() == 0) detail::fail(what, " has no features");
    if (e->plane_count() == 0) detail::fail(what, " prepares no planes");
    if (e->reach() < 0 || e->reach() > 1024)
      detail::fail(what, ": its reach ", e->reach(), " is not in [0, 1024] pixels");
    if ((e->inputs() >> plane::count).any())
      detail::fail(what, ": its inputs() may list built-in planes only");
    for (std::size_t k = 0; k < e->size(); ++k) {
      const ExtractorFeature f = e->feature(k);
      if (f.plane >= e->plane_count())
        detail::fail(what, ": feature ", k, " reads plane ", f.plane, " of its ", e->plane_count());
      if (std::abs(f.dx) > kPlaneBorder || std::abs(f.dy) > kPlaneBorder)
        detail::fail(what, ": feature ", k, " reads ", std::max(std::abs(f.dx), std::abs(f.dy)),
                     " pixels away; offsets reach ", kPlaneBorder,
                     " (compute farther values into a plane)");
    }
    first_feature_.push_back(features);
    first_plane_.push_back(static_cast<std::uint16_t>(planes));
    features += e->size();
    planes += e->plane_count();
    if (planes > plane::capacity)
      detail::fail(what, ": the extractors' planes exceed ", plane::capacity - plane::count,
                   " in all");
    if (features > 65536 - 512)
      detail::fail(what, ": the extractors' features exceed what a model holds");
  }
  first_feature_.push_back(features);
  first_plane_.push_back(static_cast<std::uint16_t>(planes));
}

void CustomExtractors::place_planes(std::size_t first) {
  if (first + plane_count() > plane::capacity)
    detail::fail("extractors: their ", plane_count(), " planes after the first ", first,
                 " exceed the ", plane::capacity, " planes a frame holds");
  const auto shift = static_cast<long>(first) - static_cast<long>(first_plane_.front());
  for (auto& p : first_plane_) p = static_cast<std::uint16_t>(p + shift);
}

std::pair<std::size_t, std::size_t> CustomExtractors::locate(std::size_t i) const {
  if (i >= size()) detail::fail("custom feature ", i, " is out of range (", size(), " features)");
  const auto e =
      static_cast<std::size_t>(std::upper_bound(first_feature_.begin(), first_feature_.end(), i) -
                               first_feature_.begin()) -
      1;
  return {e, i - first_feature_[e]};
}

FeatureDescriptor CustomExtractors::descriptor(std::size_t i) const {
  const auto [e, k] = locate(i);
  const ExtractorFeature f = extractors_[e]->feature(k);
  FeatureDescriptor d;
  d.kind = FeatureDescriptor::Kind::PlaneSample;
  d.plane = static_cast<std::uint16_t>(first_plane_[e] + f.plane);
  d.dx = static_cast<std::int8_t>(f.dx);
  d.dy = static_cast<std::int8_t>(f.dy);
  return d;
}

std::string CustomExtractors::name(std::size_t i) const {
  const auto [e, k] = locate(i);
  return extractors_[e]->feature_name(k);
}

std::string CustomExtractors::group_name(std::size_t i) const {
  return extractors_[locate(i).first]->name();
}

bool CustomExtractors::uses_depth(std::size_t i) const {
  return extractors_[locate(i).first]->uses_depth();
}

bool CustomExtractors::any_plane_needed(std::size_t e, const PlaneMask& needed) const {
  for (std::size_t id = first_plane_[e]; id < first_plane_[e + 1]; ++id)
    if (needed[id]) return true;
  return false;
}

void CustomExtractors::add_inputs(PlaneMask& needed) const {
  for (std::size_t e = 0; e < extractors_.size(); ++e)
    if (any_plane_needed(e, needed)) needed |= extractors_[e]->inputs();
}

int CustomExtractors::reach(const PlaneMask& needed) const {
  int most = 0;
  for (std::size_t e = 0; e < extractors_.size(); ++e)
    if (any_plane_needed(e, needed)) most = std::max(most, extractors_[e]->reach());
  return most;
}

void CustomExtractors::prepare(const Frame& frame, const PlaneMask& needed, PreparedFrame& out,
                               int threads, const std::optional<cv::Rect>& area) const {
  const cv::Rect a = area_to_prepare(frame, area);
  for (std::size_t e = 0; e < extractors_.size(); ++e) {
    if (!any_plane_needed(e, needed)) continue;
    const std::size_t count = first_plane_[e + 1] - first_plane_[e];
    for (std::size_t k = 0; k < count; ++k)
      create_plane(out, static_cast<std::uint16_t>(first_plane_[e] + k), frame.color.size());
    try {
      extractors_[e]->prepare(ExtractorPlanes(frame, out, a, first_plane_[e], count, threads));
    } catch (
        const std::exception& error) {  // cv::Exception and the extractor's own, as handseg::Error
      detail::fail("extractor '", extractors_[e]->name(), "': ", error.what());
    }
    for (std::size_t k = 0; k < count; ++k) {
      const cv::Mat& p = out.planes[first_plane_[e] + k];
      if (p.type() != CV_32F || p.size() != frame.color.size() ||
          p.data != out.bordered[first_plane_[e] + k].ptr<std::uint8_t>(kPlaneBorder) +
                        kPlaneBorder * sizeof(float))
        detail::fail(
            "extractor '", extractors_[e]->name(), "': plane ", k,
            " was replaced; fill the plane output() gives (copyTo into it, or write its rows)");
      out.ready.set(first_plane_[e] + k);
    }
  }
}

}  // namespace handseg

// The depth registration of a data set's frames
// (handseg/pipeline/measure_depth_registration.hpp).

#include "handseg/pipeline/measure_depth_registration.hpp"

#include <algorithm>
#include <cmath>

#include "handseg/core/parallel.hpp"

namespace handseg {

MeasuredRegistration measure_depth_registration(const std::vector<Session>& sessions,
                                                double reference_focal_px, int threads) {
  std::vector<std::pair<const Session*, const std::string*>> frames;
  for (const Session& s : sessions)
    for (const std::string& id : s.frames) frames.emplace_back(&s, &id);
  std::vector<std::optional<cv::Point>> offsets(frames.size());
  parallel_for(frames.size(), resolve_threads(threads), [&](std::size_t i) {
    const Frame f = frames[i].first->read_frame(*frames[i].second);
    if (!f.intrinsics.has_focal_length()) return;
    const auto d = estimate_depth_offset(f, reference_focal_px);
    if (!d) return;
    const double to_reference = reference_focal_px / f.intrinsics.fx;
    auto at_reference = [&](int v) {
      return std::clamp(static_cast<int>(std::lround(v * to_reference)), -kDepthOffsetSearchPx,
                        kDepthOffsetSearchPx);
    };
    offsets[i] = cv::Point(at_reference(d->dx), at_reference(d->dy));
  });
  std::vector<cv::Point> told;
  for (const auto& d : offsets)
    if (d) told.push_back(*d);
  return {registration_of(told), frames.size(), told.size()};
}

std::string describe_registration(const MeasuredRegistration& m) {
  if (!m.registration)
    return "no depth registration: the offset of only " + std::to_string(m.told) + " of " +
           std::to_string(m.frames) + " frames could be told (10 needed)";
  const DepthRegistration& r = *m.registration;
  return "depth registration of " + std::to_string(m.told) +
         " frames: " + std::to_string(r.min_dx) + ".." + std::to_string(r.max_dx) + " px right, " +
         std::to_string(r.min_dy) + ".." + std::to_string(r.max_dy) + " px below the color";
}

}  // namespace handseg

#pragma once
// DepthDifference: depth-normalised probe pairs f_k = d(x + u_k/d(x)) - d(x + v_k/d(x))
// (§3.2.2, (3.19)-(3.20), Shotton et al. 2013; docs/features.md).

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/core/random.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

/// How the offset components are drawn (Tab. 3.3 compares the three).
enum class OffsetDistribution : std::uint8_t {
  Normal35 = 0,   // Normal(0, 35 px*m): the thesis's choice
  Normal70 = 1,   // Normal(0, 70 px*m)
  Uniform210 = 2  // Uniform(-210, 210) px*m = 0.4 m * 525 px
};

inline const char* to_string(OffsetDistribution d) {
  switch (d) {
    case OffsetDistribution::Normal35:
      return "normal35";
    case OffsetDistribution::Normal70:
      return "normal70";
    case OffsetDistribution::Uniform210:
      return "uniform210";
  }
  return "?";
}

inline OffsetDistribution offset_distribution_from_string(const std::string& s) {
  if (s == "normal35") return OffsetDistribution::Normal35;
  if (s == "normal70") return OffsetDistribution::Normal70;
  if (s == "uniform210") return OffsetDistribution::Uniform210;
  detail::fail("offset distribution '", s, "' is unknown (use normal35, normal70 or uniform210)");
}

/// The focal length, in pixels, at which probe offsets are drawn and at which a model stores
/// them unless trained otherwise: the Kinect / Xtion VGA value of the thesis's offsets (§3.2.2).
constexpr double kReferenceFocalPx = 525.0;

/// The depth probes (3.19) among `features` for a camera of focal length (fx, fy): offsets in
/// pixel x metre at `reference_focal_px` scale by f / reference_focal_px (columns by fx, rows
/// by fy), so that a probe reaches the same metric distance at any camera and resolution. Other
/// features, and a scale of exactly 1, stay as they are (the same values bit for bit). Throws
/// naming `what` when a depth feature is among them and the focal length is unknown.
inline std::vector<FeatureDescriptor> depth_probes_for_camera(
    std::vector<FeatureDescriptor> features, const Intrinsics& camera, double reference_focal_px,
    const std::string& what) {
  bool any = false;
  for (const FeatureDescriptor& d : features)
    any |= d.kind == FeatureDescriptor::Kind::DepthDifference;
  if (!any) return features;
  if (!camera.has_focal_length())
    detail::fail(what,
                 ": the camera's focal length is unknown, and the depth features need it (their "
                 "probes reach a "
                 "metric distance); give the frame's intrinsics (Frame::intrinsics: the color "
                 "camera's focal length in pixels)");
  const double sx = camera.fx / reference_focal_px, sy = camera.fy / reference_focal_px;
  if (sx == 1.0 && sy == 1.0) return features;
  for (FeatureDescriptor& d : features) {
    if (d.kind != FeatureDescriptor::Kind::DepthDifference) continue;
    d.u[0] = static_cast<float>(d.u[0] * sx);
    d.v[0] = static_cast<float>(d.v[0] * sx);
    d.u[1] = static_cast<float>(d.u[1] * sy);
    d.v[1] = static_cast<float>(d.v[1] * sy);
  }
  return features;
}

/// One probe pair in pixel*metre at the reference focal length, (column, row) components.
struct ProbePair {
  float u[2] = {0.f, 0.f};
  float v[2] = {0.f, 0.f};
};

class DepthDifference {
 public:
  struct Parameters {
    std::size_t count = 100;
    OffsetDistribution distribution = OffsetDistribution::Normal35;
    std::uint64_t seed = 2017;  // drawn once, stored with the model (§3.2.2)
    /// A probe outside the image or on a pixel without valid depth reads the frame's maximum
    /// depth (§3.2.2), or this many millimetres when that is more: under a range filter or
    /// the short range of a close camera the frame's maximum is near the hand, and the
    /// background it stands for would read as a surface just behind it. 0 keeps the thesis's
    /// rule exactly (docs/features.md).
    std::uint16_t missing_depth_floor_mm = 0;
  };

  DepthDifference() : DepthDifference(Parameters{}) {}
  explicit DepthDifference(const Parameters& parameters)
      : parameters_(parameters), pairs_(draw(parameters)) {}
  /// Explicit pairs, e.g. read from a model file.
  DepthDifference(const Parameters& parameters, std::vector<ProbePair> pairs)
      : parameters_(parameters), pairs_(std::move(pairs)) {
    if (pairs_.size() != parameters_.count)
      detail::fail("depth features: ", pairs_.size(), " probe pairs given for ", parameters_.count,
                   " features");
  }

  const Parameters& parameters() const { return parameters_; }
  const std::vector<ProbePair>& pairs() const { return pairs_; }

  std::size_t size() const { return pairs_.size(); }
  bool uses_depth(std::size_t = 0) const { return true; }
  const char* group_name(std::size_t = 0) const { return "depth"; }

  FeatureDescriptor descriptor(std::size_t k) const {
    FeatureDescriptor d;
    d.kind = FeatureDescriptor::Kind::DepthDifference;
    for (int c = 0; c < 2; ++c) {
      d.u[c] = pairs_[k].u[c];
      d.v[c] = pairs_[k].v[c];
    }
    return d;
  }

  std::string name(std::size_t k) const { return "depth." + std::to_string(k); }

  /// Depth features read the depth image only: nothing to prepare but the value a missing
  /// probe reads.
  void prepare(const Frame&, const PlaneMask&, PreparedFrame& out, int,
               const std::optional<cv::Rect>& = std::nullopt) const {
    out.max_depth = std::max(out.max_depth, parameters_.missing_depth_floor_mm);
  }

  /// The pairs of `parameters`: each component from the distribution; for half of the pairs,
  /// chosen at random, u or v (a coin flip) is set to (0, 0) (§3.2.2).
  static std::vector<ProbePair> draw(const Parameters& parameters) {
    Random random(parameters.seed);
    auto component = [&]() -> float {
      switch (parameters.distribution) {
        case OffsetDistribution::Normal35:
          return static_cast<float>(35.0 * random.normal());
        case OffsetDistribution::Normal70:
          return static_cast<float>(70.0 * random.normal());
        case OffsetDistribution::Uniform210:
          return static_cast<float>(random.uniform(-210.0, 210.0));
      }
      return 0.f;
    };
    std::vector<ProbePair> pairs(parameters.count);
    for (auto& p : pairs) p = {{component(), component()}, {component(), component()}};
    std::vector<std::size_t> order(parameters.count);
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[random.below(k)]);
    for (std::size_t h = 0; h < parameters.count / 2; ++h) {
      ProbePair& p = pairs[order[h]];
      float* zero = (random.next() >> 63) ? p.u : p.v;
      zero[0] = zero[1] = 0.f;
    }
    return pairs;
  }

 private:
  Parameters parameters_;
  std::vector<ProbePair> pairs_;
};

}  // namespace handseg

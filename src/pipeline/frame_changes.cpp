// Changes of RGB-D frames: fixed perturbations for robustness reports, random ones for training.

#include "handseg/pipeline/frame_changes.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>

#include "handseg/core/random.hpp"
#include "handseg/features/depth_registration.hpp"
#include "handseg/io/dataset.hpp"

namespace handseg {
namespace {

struct NamedPerturbation {
  Perturbation perturbation;
  const char* name;
};

constexpr std::array<NamedPerturbation, 11> kPerturbations{
    {{Perturbation::Dark, "dark"},
     {Perturbation::Dim, "dim"},
     {Perturbation::Bright, "bright"},
     {Perturbation::Warm, "warm"},
     {Perturbation::Cool, "cool"},
     {Perturbation::Blur, "blur"},
     {Perturbation::Jpeg, "jpeg"},
     {Perturbation::DepthNoise, "depth-noise"},
     {Perturbation::Shift, "shift"},
     {Perturbation::Holes, "holes"},
     {Perturbation::Range, "range"}}};

// The color through a curve per channel (B, G, R) of the value in [0, 1], by a lookup table.
void apply_curves(cv::Mat& color, const std::array<std::function<double(double)>, 3>& curve) {
  cv::Mat lut(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v)
    for (int c = 0; c < 3; ++c)
      lut.at<cv::Vec3b>(0, v)[c] =
          cv::saturate_cast<std::uint8_t>(255.0 * curve[static_cast<std::size_t>(c)](v / 255.0));
  cv::LUT(color, lut, color);
}

void scale_channels(cv::Mat& color, double blue, double green, double red) {
  apply_curves(color, {[=](double x) { return x * blue; }, [=](double x) { return x * green; },
                       [=](double x) { return x * red; }});
}

// Sensor noise of the color: Gaussian, `sigma` 8-bit levels, from OpenCV's RNG (the same on
// every machine for a seed).
void add_color_noise(cv::Mat& color, double sigma, std::uint64_t seed) {
  if (sigma <= 0) return;
  cv::Mat noise(color.size(), CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
  cv::Mat noisy;
  cv::add(color, noise, noisy, cv::noArray(), CV_8UC3);
  color = noisy;
}

// A dim room after the camera's gain: the light times `light`, with the sensor's shot noise
// (variance 0.6 levels per level of signal) and read noise (2 levels), correlated over
// `correlation_px` as demosaicing and the camera's noise reduction leave it, then amplified to
// `brightness` times the original values.
void low_light(cv::Mat& color, double light, double brightness, double correlation_px,
               std::uint64_t seed) {
  cv::Mat noise(color.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  if (correlation_px > 0) {
    cv::GaussianBlur(noise, noise, {0, 0}, correlation_px);
    cv::Scalar mean, deviation;
    cv::meanStdDev(noise, mean, deviation);
    cv::divide(noise, deviation, noise);  // each channel back to unit variance
  }
  cv::Mat signal;
  color.convertTo(signal, CV_32FC3, light);
  cv::Mat deviation;
  cv::sqrt(signal * 0.6 + cv::Scalar::all(4.0), deviation);
  const cv::Mat out = (signal + noise.mul(deviation)) * (brightness / light);
  out.convertTo(color, CV_8UC3);
}

void through_jpeg(cv::Mat& color, int quality) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", color, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  color = cv::imdecode(bytes, cv::IMREAD_COLOR);
}

// Depth noise that grows with the square of the distance, as structured-light and stereo
// depth does: sigma = k z^2 (z in mm). Valid pixels stay valid, invalid ones stay invalid.
void add_depth_noise(cv::Mat& depth, double k, std::uint64_t seed) {
  if (k <= 0) return;
  cv::Mat noise(depth.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  for (int y = 0; y < depth.rows; ++y) {
    auto* d = depth.ptr<std::uint16_t>(y);
    const float* n = noise.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (!is_valid_depth(d[x])) continue;
      const double z = d[x];
      const double noisy = std::round(z + k * z * z * n[x]);
      d[x] = static_cast<std::uint16_t>(std::clamp(noisy, double(kInvalidDepthMm + 1), 65535.0));
    }
  }
}

// No depth within `radius` px of a jump of more than `jump_mm` between valid neighbours: the
// holes structured-light and time-of-flight cameras leave at object edges.
void edge_holes(cv::Mat& depth, int radius, int jump_mm) {
  cv::Mat edges = cv::Mat::zeros(depth.size(), CV_8U);
  for (int y = 0; y < depth.rows; ++y) {
    const auto* d = depth.ptr<std::uint16_t>(y);
    const auto* below = y + 1 < depth.rows ? depth.ptr<std::uint16_t>(y + 1) : nullptr;
    auto* e = edges.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      if (!is_valid_depth(d[x])) continue;
      if (x + 1 < depth.cols && is_valid_depth(d[x + 1]) &&
          std::abs(int(d[x]) - int(d[x + 1])) > jump_mm)
        e[x] = 255;
      if (below && is_valid_depth(below[x]) && std::abs(int(d[x]) - int(below[x])) > jump_mm)
        e[x] = 255;
    }
  }
  cv::dilate(edges, edges,
             cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1}));
  depth.setTo(0, edges);
}

// The q-quantile of the valid depths (0 when there is none).
double valid_depth_quantile(const cv::Mat& depth, const cv::Mat& where, double q) {
  std::vector<std::uint16_t> values;
  for (int y = 0; y < depth.rows; ++y) {
    const auto* d = depth.ptr<std::uint16_t>(y);
    const auto* w = where.empty() ? nullptr : where.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth.cols; ++x)
      if (is_valid_depth(d[x]) && (!w || w[x])) values.push_back(d[x]);
  }
  if (values.empty()) return 0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

// No depth farther than `cut_mm`: what a range (threshold) filter leaves.
void cut_far_depth(cv::Mat& depth, double cut_mm) {
  if (cut_mm > 0) depth.setTo(0, depth > cut_mm);
}

void mirror(Frame& frame, cv::Mat& truth) {
  cv::flip(frame.color, frame.color, 1);
  cv::flip(frame.depth, frame.depth, 1);
  if (!truth.empty()) cv::flip(truth, truth, 1);
  if (frame.intrinsics.cx) frame.intrinsics.cx = frame.cols() - 1 - *frame.intrinsics.cx;
}

// The view of a camera with `scale` times the focal length, turned by `degrees` about the image
// centre: color bilinear, depth and truth nearest (a depth is never blended across an edge);
// what comes in from outside the image has no depth and no truth. Depth values stay: the scene
// is as far away, its image `scale` times larger, and the focal length says so.
void zoom_and_turn(Frame& frame, cv::Mat& truth, double scale, double degrees) {
  const cv::Point2f centre(0.5f * static_cast<float>(frame.cols() - 1),
                           0.5f * static_cast<float>(frame.rows() - 1));
  const cv::Mat m = cv::getRotationMatrix2D(centre, degrees, scale);
  const cv::Size size = frame.color.size();
  cv::warpAffine(frame.color, frame.color, m, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpAffine(frame.depth, frame.depth, m, size, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                 cv::Scalar(0));
  if (!truth.empty())
    cv::warpAffine(truth, truth, m, size, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                   cv::Scalar(mask_value::invalid));
  Intrinsics& k = frame.intrinsics;
  if (k.fx > 0) k.fx *= scale;
  if (k.fy > 0) k.fy *= scale;
  if (k.cx && k.cy) {  // the principal point moves with the image
    const double x = *k.cx, y = *k.cy;
    k.cx = m.at<double>(0, 0) * x + m.at<double>(0, 1) * y + m.at<double>(0, 2);
    k.cy = m.at<double>(1, 0) * x + m.at<double>(1, 1) * y + m.at<double>(1, 2);
  }
}

}  // namespace

const std::vector<Perturbation>& all_perturbations() {
  static const std::vector<Perturbation> all = [] {
    std::vector<Perturbation> v;
    for (const auto& p : kPerturbations) v.push_back(p.perturbation);
    return v;
  }();
  return all;
}

std::string perturbation_name(Perturbation p) {
  for (const auto& n : kPerturbations)
    if (n.perturbation == p) return n.name;
  detail::fail("perturbation ", static_cast<int>(p), " is unknown");
}

Perturbation perturbation_named(const std::string& name) {
  for (const auto& n : kPerturbations)
    if (name == n.name) return n.perturbation;
  std::ostringstream allowed;
  for (const auto& n : kPerturbations)
    allowed << (&n == kPerturbations.data() ? "" : ", ") << n.name;
  detail::fail("perturbation '", name, "' is unknown (use ", allowed.str(), ", or all)");
}

std::vector<Perturbation> perturbations_named(const std::string& list) {
  if (list == "all") return all_perturbations();
  std::vector<Perturbation> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const Perturbation p = perturbation_named(name);
    if (std::find(out.begin(), out.end(), p) != out.end())
      detail::fail("perturbation '", name, "' is given twice");
    out.push_back(p);
  }
  if (out.empty())
    detail::fail("no perturbation given (use names such as dark,warm,shift, or all)");
  return out;
}

void perturb(Frame& frame, Perturbation p, std::uint64_t seed) {
  validate(frame, "perturbed frame");
  frame.color = frame.color.clone();  // never the caller's shared pixels
  frame.depth = frame.depth.clone();
  switch (p) {
    case Perturbation::Dark:
      scale_channels(frame.color, 0.3, 0.3, 0.3);
      break;
    case Perturbation::Dim:
      low_light(frame.color, 0.08, 0.6, 1.2, seed);
      break;
    case Perturbation::Bright:
      scale_channels(frame.color, 1.6, 1.6, 1.6);
      break;
    case Perturbation::Warm:
      scale_channels(frame.color, 0.8, 1.0, 1.15);
      break;
    case Perturbation::Cool:
      scale_channels(frame.color, 1.15, 1.0, 0.8);
      break;
    case Perturbation::Blur:
      cv::GaussianBlur(frame.color, frame.color, {0, 0}, 1.5);
      break;
    case Perturbation::Jpeg:
      through_jpeg(frame.color, 30);
      break;
    case Perturbation::DepthNoise:
      add_depth_noise(frame.depth, 2.85e-6, seed);
      break;
    case Perturbation::Shift:
      frame.depth = shifted_depth(frame.depth, {4, 0});
      break;
    case Perturbation::Holes:
      edge_holes(frame.depth, 2, 40);
      break;
    case Perturbation::Range:
      cut_far_depth(frame.depth, valid_depth_quantile(frame.depth, cv::Mat(), 0.05) + 300);
      break;
  }
}

std::string augmentation_changes(const AugmentationOptions& o) {
  std::vector<std::string> names;
  if (o.photometric) names.emplace_back("photometric");
  if (o.white_balance && !o.photometric) names.emplace_back("white-balance");
  const bool gaps = o.edge_holes && o.min_range && o.range_filter;
  if (gaps && o.misregistration && o.depth_noise) {
    names.emplace_back("sensor");
  } else {
    if (o.misregistration) names.emplace_back("misregistration");
    if (o.depth_noise) names.emplace_back("depth-noise");
    if (gaps) {
      names.emplace_back("depth-gaps");
    } else {
      if (o.edge_holes) names.emplace_back("edge-holes");
      if (o.min_range) names.emplace_back("min-range");
      if (o.range_filter) names.emplace_back("range-filter");
    }
  }
  if (o.low_light) names.emplace_back("low-light");
  if (o.mirror) names.emplace_back("mirror");
  if (o.geometric) names.emplace_back("geometric");
  if (names.empty()) return "none";
  std::string out = names.front();
  for (std::size_t i = 1; i < names.size(); ++i) out += " " + names[i];
  return out;
}

void augment(Frame& frame, cv::Mat& truth, const AugmentationOptions& o, std::uint64_t seed) {
  validate(frame, "augmented frame");
  frame.color = frame.color.clone();
  frame.depth = frame.depth.clone();
  truth = truth.clone();
  Random random(seed);
  // Every draw is made whatever is enabled, so a copy's photometric change does not depend on
  // whether the sensor changes are on.
  const double gain = std::exp(random.uniform(std::log(0.25), std::log(2.0)));
  const double gamma = std::exp(random.uniform(std::log(0.7), std::log(1.4)));
  const double red = std::exp(random.uniform(-0.3, 0.3)),
               blue = std::exp(random.uniform(-0.3, 0.3));
  const double color_noise = random.uniform(0.0, 5.0);
  const bool blur = random.uniform() < 0.3;
  const double blur_sigma = random.uniform(0.6, 1.5);
  const bool jpeg = random.uniform() < 0.3;
  const int quality = 30 + static_cast<int>(random.below(61));
  const bool shift = random.uniform() < 0.5;
  const int dx = static_cast<int>(random.below(9)) - 4, dy = static_cast<int>(random.below(9)) - 4;
  const bool depth_noise = random.uniform() < 0.5;
  const double depth_k = random.uniform(0.0, 4e-6);
  const bool holes = random.uniform() < 0.3;
  const int hole_radius = 1 + static_cast<int>(random.below(3));
  const bool near_missing = random.uniform() < 0.25;
  const double near_mm = random.uniform(400.0, 800.0);
  const bool mirrored = random.uniform() < 0.5;
  const std::uint64_t noise_seed = random.next();
  const bool far_cut = random.uniform() < 0.2;
  const double behind_mm = random.uniform(100.0, 600.0);
  const double scale = std::exp(random.uniform(std::log(0.6), std::log(1.6)));
  const double degrees = random.uniform(-30.0, 30.0);
  const bool dim = random.uniform() < 0.5;
  const double light_share = std::exp(random.uniform(std::log(0.05), std::log(0.4)));
  const double brightness = random.uniform(0.4, 1.0);
  const double correlation_px = random.uniform(0.5, 1.5);

  // The view first (another camera), then what that camera's sensor does to it.
  if (o.geometric) zoom_and_turn(frame, truth, scale, degrees);
  if (o.photometric || o.white_balance) {
    const double light = o.photometric ? gain : 1.0, curve = o.photometric ? gamma : 1.0;
    const std::array<double, 3> gains{light * blue, light, light * red};
    apply_curves(frame.color, {[&](double x) { return gains[0] * std::pow(x, curve); },
                               [&](double x) { return gains[1] * std::pow(x, curve); },
                               [&](double x) { return gains[2] * std::pow(x, curve); }});
  }
  if (o.low_light && dim)
    low_light(frame.color, light_share, brightness, correlation_px, noise_seed + 2);
  if (o.photometric) {
    add_color_noise(frame.color, color_noise, noise_seed);
    if (blur) cv::GaussianBlur(frame.color, frame.color, {0, 0}, blur_sigma);
    if (jpeg) through_jpeg(frame.color, quality);
  }
  if (o.misregistration && shift) frame.depth = shifted_depth(frame.depth, {dx, dy});
  if (o.depth_noise && depth_noise) add_depth_noise(frame.depth, depth_k, noise_seed + 1);
  if (o.edge_holes && holes) edge_holes(frame.depth, hole_radius, 40);
  if (o.min_range && near_missing) frame.depth.setTo(0, frame.depth < near_mm);
  if (o.range_filter && far_cut) {
    // Behind the hand (the median depth of its pixels; the nearest surfaces without one).
    const double hand_mm =
        truth.empty() ? 0 : valid_depth_quantile(frame.depth, truth == mask_value::skin, 0.5);
    const double from_mm =
        hand_mm > 0 ? hand_mm : valid_depth_quantile(frame.depth, cv::Mat(), 0.05);
    if (from_mm > 0) cut_far_depth(frame.depth, from_mm + behind_mm);
  }
  if (o.mirror && mirrored) mirror(frame, truth);
}

}  // namespace handseg

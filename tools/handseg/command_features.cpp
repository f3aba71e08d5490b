// handseg features COLOR DEPTH --pixels ...: feature values as CSV, so that anyone can check our
// features against another implementation.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/features/feature_choice.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/frame_io.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg::cli {
namespace {

std::vector<Pixel> parse_pixels(const std::string& text, const std::string& source) {
  std::vector<Pixel> pixels;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ';')) {
    std::istringstream lines(item);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      int x = 0, y = 0;
      char comma = 0, extra = 0;
      std::istringstream p(line);
      if (!(p >> x >> comma >> y) || comma != ',' || (p >> extra))
        throw UsageError(source + ": '" + line + "' is not a pixel 'x,y'");
      pixels.emplace_back(x, y);
    }
  }
  return pixels;
}

// Feature names hold commas ("rgb[-1,0].r"): quote them as RFC 4180 says.
std::string csv_quoted(const std::string& s) {
  return "\"" + s + "\"";
}

std::string format_value(float v) {
  if (std::isnan(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(v));
  return buffer;
}

// The feature space: a model's (with its probes' reference focal length), or the default layout.
FeatureSpace feature_space(const Arguments& a) {
  if (a.has("model")) return load_model(a.get("model")).features;
  DepthDifference::Parameters depth;
  depth.seed =
      static_cast<std::uint64_t>(a.integer("depth-seed", static_cast<long long>(depth.seed)));
  if (a.has("depth-distribution"))
    depth.distribution = offset_distribution_from_string(a.get("depth-distribution"));
  return FeatureSpace::hand(make_hand_features({}, DepthDifference(depth)));
}

std::string list_features(const HandFeatures& set) {
  std::ostringstream out;
  out << "index,name,group,parameters\n";
  const GaborBank& gabor = set.get<GaborBank>();
  for (std::size_t i = 0; i < set.size(); ++i) {
    const FeatureDescriptor d = set.descriptor(i);
    out << i << "," << csv_quoted(set.name(i)) << "," << set.group_name(i) << ",";
    if (d.kind == FeatureDescriptor::Kind::DepthDifference) {
      out << "u=(" << format_value(d.u[0]) << " " << format_value(d.u[1]) << ") v=("
          << format_value(d.v[0]) << " " << format_value(d.v[1]) << ") px*m";
    } else if (set.group_name(i) == "gabor") {
      const std::size_t local = i - 81;
      const auto k = gabor.kernel(GaborBank::scale_of(local), GaborBank::orientation_of(local));
      out << "sigma=" << k.sigma << " lambda=" << k.lambda << " theta=" << k.theta
          << " gamma=" << gabor.parameters().gamma
          << " size=" << 2 * gabor.parameters().half_size + 1;
    } else {
      out << "dy=" << int(d.dy) << " dx=" << int(d.dx);
    }
    out << "\n";
  }
  return out.str();
}

void emit(const Arguments& a, const std::string& text) {
  if (a.has("out"))
    write_file_atomically(a.get("out"), text);
  else
    std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace

int run_features(const std::vector<std::string>& args) {
  const Arguments a(args, usage::features);
  const FeatureSpace space = feature_space(a);
  const HandFeatures set = space.hand_features();
  if (a.has("list")) {
    emit(a, list_features(set));
    return 0;
  }
  if (a.positional().size() != 2) throw UsageError("give a color image and a depth image");
  std::vector<Pixel> pixels;
  if (a.has("pixels")) pixels = parse_pixels(a.get("pixels"), "--pixels");
  if (a.has("pixels-file")) {
    std::ifstream in(a.get("pixels-file"));
    if (!in) throw Error(a.get("pixels-file") + ": cannot open the pixel list");
    std::stringstream text;
    text << in.rdbuf();
    const auto more = parse_pixels(text.str(), a.get("pixels-file"));
    pixels.insert(pixels.end(), more.begin(), more.end());
  }
  if (pixels.empty()) throw UsageError("give the pixels with --pixels or --pixels-file");
  const Frame frame = read_frame(a.positional()[0], a.positional()[1]);
  for (const Pixel& p : pixels)
    if (p.x < 0 || p.y < 0 || p.x >= frame.cols() || p.y >= frame.rows())
      throw Error("pixel " + std::to_string(p.x) + "," + std::to_string(p.y) + " is outside the " +
                  std::to_string(frame.cols()) + "x" + std::to_string(frame.rows()) + " frame");
  const auto chosen = FeatureChoice::parse(a.get("features", "both")).resolve(set);
  PreparedFrame prepared;
  set.prepare(frame, set.planes_needed(chosen), prepared, 0, a.positional()[0]);
  // Depth probes at the frame's focal length when given (docs/features.md), else as stored.
  const auto descriptors =
      a.has("focal")
          ? depth_probes_for_camera(set.descriptors(chosen),
                                    Intrinsics::with_focal_length(a.number("focal", 0.0)),
                                    space.reference_focal_px, a.positional()[0])
          : set.descriptors(chosen);
  std::vector<float> values(descriptors.size() * pixels.size());
  HandFeatures::extract(prepared, descriptors, pixels, values.data(), pixels.size());
  std::ostringstream out;
  out << "x,y";
  for (auto i : chosen) out << "," << csv_quoted(set.name(i));
  out << "\n";
  for (std::size_t p = 0; p < pixels.size(); ++p) {
    out << pixels[p].x << "," << pixels[p].y;
    for (std::size_t j = 0; j < descriptors.size(); ++j)
      out << "," << format_value(values[j * pixels.size() + p]);
    out << "\n";
  }
  emit(a, out.str());
  return 0;
}

}  // namespace handseg::cli

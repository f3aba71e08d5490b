// handseg generate OUT: a data set of generated desk scenes with exact masks.

#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/core/parallel.hpp"
#include "handseg/core/random.hpp"
#include "handseg/synth/scene.hpp"

namespace handseg::cli {

SceneParameters scene_parameters(const Arguments& a) {
  SceneParameters p;
  if (a.has("size")) {
    const std::string size = a.get("size");
    const auto x = size.find('x');
    try {
      p.cols = std::stoi(size.substr(0, x));
      p.rows = std::stoi(size.substr(x + 1));
    } catch (const std::exception&) {
      throw UsageError("--size needs WIDTHxHEIGHT, e.g. 320x240, not '" + size + "'");
    }
  }
  if (a.has("family")) p.family = scene_family_from_string(a.get("family"));
  if (a.has("focal")) {  // the camera's focal length at the chosen size; the scenes keep it at 640
                         // px of width
    const double f = a.number("focal", 0.0);
    if (!(f >= 10.0 && f <= 100000.0))
      throw UsageError("--focal needs a focal length in pixels, 10 to 100000");
    p.focal_length = f * 640.0 / p.cols;
  }
  p.captures = static_cast<int>(a.integer("captures", 1));
  return p;
}

void generate_dataset(const std::filesystem::path& out, int sessions, int frames,
                      std::uint64_t seed, const SceneParameters& p, const std::string& prefix,
                      Terminal& terminal) {
  std::filesystem::create_directories(out);
  std::size_t done = 0;
  std::mutex m;
  auto progress = terminal.progress();
  parallel_for(static_cast<std::size_t>(sessions), 0, [&](std::size_t s) {
    const SyntheticSession session = generate_session(p, frames, derive_seed(seed, s));
    char name[64];
    std::snprintf(name, sizeof name, "%s%03zu", prefix.c_str(), s);
    write_session(session, out / name);
    std::lock_guard<std::mutex> lock(m);
    progress(++done, static_cast<std::size_t>(sessions), "sessions");
  });
}

int run_generate(const std::vector<std::string>& args) {
  const Arguments a(args, usage::generate);
  if (a.positional().size() != 1) throw UsageError("give the output folder");
  const int sessions = static_cast<int>(a.integer("sessions", 4));
  const int frames = static_cast<int>(a.integer("frames", 10));
  if (sessions < 1 || frames < 1) throw UsageError("--sessions and --frames must be at least 1");
  Terminal terminal(a.has("quiet"));
  const SceneParameters p = scene_parameters(a);
  generate_dataset(a.positional()[0], sessions, frames,
                   static_cast<std::uint64_t>(a.integer("seed", 1)), p, "session", terminal);
  std::fprintf(stderr, "wrote %d sessions of %d frames (%dx%d, %s) to %s\n", sessions, frames,
               p.cols, p.rows, to_string(p.family), a.positional()[0].c_str());
  return 0;
}

}  // namespace handseg::cli

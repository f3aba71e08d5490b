// handseg segment MODEL INPUTS... --out DIR: votes map, mask and overlay per frame.

#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/io/frame_io.hpp"
#include "segmentation_model.hpp"
#include "handseg/report/images.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg::cli {
namespace {

namespace fs = std::filesystem;

struct Input {
  std::string name;
  fs::path color, depth;
  Intrinsics intrinsics;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A data set or session folder, a folder of NAME_color.{png,jpg} + NAME_depth.png pairs, or
// COLOR DEPTH file pairs.
std::vector<Input> collect_inputs(const std::vector<std::string>& items,
                                  const Intrinsics& intrinsics) {
  std::vector<Input> inputs;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const fs::path p = items[i];
    if (!fs::exists(p)) detail::fail(p.string(), ": no such file or folder");
    if (fs::is_directory(p)) {
      const bool is_dataset = fs::exists(p / "camera.yml") || [&] {
        for (const auto& e : fs::directory_iterator(p))
          if (e.is_directory() && fs::exists(e.path() / "camera.yml")) return true;
        return false;
      }();
      if (is_dataset) {
        for (const auto& s : open_dataset(p))
          for (const auto& id : s.frames)
            inputs.push_back({s.name + "_" + id, s.color(id), s.depth(id), s.intrinsics});
        continue;
      }
      if (fs::is_directory(p / "frames")) {  // a session without its camera file
        if (!intrinsics.has_focal_length())
          detail::fail((p / "camera.yml").string(),
                       ": the session's camera file is missing; write one "
                       "(docs/dataset.md) or give the camera's --focal");
        const Session s = open_session(p, intrinsics);
        for (const auto& id : s.frames)
          inputs.push_back({s.name + "_" + id, s.color(id), s.depth(id), s.intrinsics});
        continue;
      }
      std::vector<fs::path> colors;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string name = e.path().filename().string();
        if (ends_with(name, "_color.png") || ends_with(name, "_color.jpg"))
          colors.push_back(e.path());
      }
      std::sort(colors.begin(), colors.end());
      if (colors.empty())
        detail::fail(p.string(),
                     ": no data set, session or NAME_color.png / .jpg files in this folder");
      for (const auto& c : colors) {
        const std::string name = c.filename().string();
        const std::string base = name.substr(0, name.size() - std::string("_color.png").size());
        inputs.push_back({base, c, p / (base + "_depth.png"), intrinsics});
      }
      continue;
    }
    if (i + 1 >= items.size())
      detail::fail(p.string(), ": a color image needs its depth image after it");
    inputs.push_back({p.stem().string(), p, items[i + 1], intrinsics});
    ++i;
  }
  return inputs;
}

}  // namespace

int run_segment(const std::vector<std::string>& args) {
  const Arguments a(args, usage::segment);
  std::vector<std::string> items = a.positional();
  const std::string model_path = take_model_path(items);
  if (items.empty()) throw UsageError("give at least one input");
  if (!a.has("out")) throw UsageError("give --out FOLDER for the images");
  const auto [model, threshold, post_filter, no_depth_anchor_cm2, min_hand_cm2] =
      load_segmentation_model(a, model_path);
  // Files and plain folders carry no intrinsics: --focal gives them (sessions have camera.yml).
  const Intrinsics intrinsics =
      a.has("focal") ? Intrinsics::with_focal_length(a.number("focal", 0.0)) : Intrinsics{};
  const auto inputs = collect_inputs(items, intrinsics);
  for (const Input& in : inputs) {  // every input is there before anything is written
    for (const fs::path& f : {in.color, in.depth})
      if (!fs::exists(f)) throw Error(f.string() + ": the file does not exist");
    if (model.uses_depth() && !in.intrinsics.has_focal_length())
      throw Error(in.color.string() +
                  ": the camera's focal length is unknown, and the model's depth features need it: "
                  "give --focal F (the color camera's focal length in pixels; a Kinect v1 at "
                  "640x480: 525)");
  }
  const fs::path out = a.get("out");
  fs::create_directories(out);
  const Segmenter segmenter(model, static_cast<int>(a.integer("threads", 0)));
  Segmenter::Workspace workspace;
  Terminal terminal(a.has("quiet"));
  auto progress = terminal.progress();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Input& in = inputs[i];
    const Frame frame = read_frame(in.color, in.depth, in.intrinsics);
    // The votes image is written too: the exact votes, post-filtered when the model asks.
    SegmentRequest request(post_filter ? SegmentOutput::filtered_votes : SegmentOutput::votes);
    request.name = in.color.string();
    request.no_depth_anchor_cm2 = no_depth_anchor_cm2;
    request.min_hand_cm2 = min_hand_cm2;
    const cv::Mat votes = segmenter.segment(frame, workspace, request);
    const cv::Mat mask = votes > threshold;
    write_image_atomically(out / (in.name + "_votes.png"), votes_image(votes, segmenter.trees()));
    write_image_atomically(out / (in.name + "_mask.png"), mask);
    write_image_atomically(out / (in.name + "_overlay.png"), tint_overlay(frame.color, mask));
    progress(i + 1, inputs.size(), "frames");
  }
  std::fprintf(stderr,
               "segmented %zu frames at threshold %d votes of %d; wrote NAME_votes.png, "
               "NAME_mask.png and NAME_overlay.png to %s\n",
               inputs.size(), threshold, segmenter.trees(), out.string().c_str());
  return 0;
}

}  // namespace handseg::cli

// handseg capture SOURCE --out SESSION: the thesis's collection workflow (§3.1). First the
// reference frame without the hand, then a training frame per key press (Enter) or every N
// frames, into a session folder of the data-set format; then `handseg label` on it.

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli.hpp"
#include "usage.hpp"
#include "frame_source.hpp"
#include "handseg/io/session_writer.hpp"
#ifdef HANDSEG_HAS_OPENNI2
#include "handseg/camera/openni2_grabber.hpp"
#endif

namespace handseg::cli {
namespace {

// Key presses from standard input: each line asks for a frame, "q" ends the capture. A live
// camera keeps streaming while nobody presses, so a thread reads the lines.
class KeyPresses {
 public:
  explicit KeyPresses(bool background) {
    if (background)
      std::thread([this] {
        std::string line;
        while (std::getline(std::cin, line)) {
          if (line == "q" || line == "quit") break;
          requests_.fetch_add(1);
        }
        quit_.store(true);
      }).detach();  // blocked in getline until the process ends
  }
  // Live: whether a frame was asked for since the last call; `quit` when input ended.
  bool poll(bool& quit) {
    quit = quit_.load() && requests_.load() == taken_;
    if (requests_.load() > taken_) {
      ++taken_;
      return true;
    }
    return false;
  }
  // Recorded sources: waits for the next line; false at "q" or the end of input.
  static bool wait() {
    std::string line;
    return std::getline(std::cin, line) && line != "q" && line != "quit";
  }

 private:
  std::atomic<long long> requests_{0};
  std::atomic<bool> quit_{false};
  long long taken_ = 0;
};

}  // namespace

int run_capture(const std::vector<std::string>& args) {
  const Arguments a(args, usage::capture);
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  if (!a.has("out")) throw UsageError("give --out SESSION_FOLDER");
  const long long reference_captures = a.integer("reference-captures", 1);
  if (reference_captures < 1) throw UsageError("--reference-captures must be at least 1");
  const long long max_frames = a.integer("frames", -1);
  const std::chrono::milliseconds timeout(a.integer("timeout", 5000));

  Terminal terminal(a.has("quiet"));
  const LogCallback log = terminal.log();
  SessionWriter writer(a.get("out"),
                       a.has("overwrite"));  // a taken folder fails before the camera opens
  std::unique_ptr<Grabber> grabber = open_frame_source(a, log, /*allow_folder=*/false);
  const bool live = grabber->is_live();
  const bool keys = a.has("keys") || (live && !a.has("every"));
  if (keys && !a.has("keys") && !isatty(STDIN_FILENO))
    throw UsageError(
        "a camera captures on key presses, but standard input is not a terminal: give --every N or "
        "--keys");
  const long long every = a.integer("every", 1);
  if (every < 1) throw UsageError("--every must be at least 1");

  if (a.has("record")) {
#ifdef HANDSEG_HAS_OPENNI2
    auto* camera = dynamic_cast<OpenNI2Grabber*>(grabber.get());
    if (!camera) throw UsageError("--record writes an .oni file from --device or --oni only");
    camera->start_recording(a.get("record"));
    log(LogLevel::Info, "recording both streams to " + a.get("record"));
#else
    throw Error("--record needs OpenNI2, and this handseg was built without it");
#endif
  }
  auto next = [&]() -> std::optional<GrabbedFrame> { return grabber->next(timeout); };
  for (long long i = a.integer("skip", 0); i > 0; --i)  // let a camera's exposure settle
    if (!next()) throw Error(grabber->description() + ": ended while skipping the first frames");

  // The reference: the scene without the hand, as one or several depth captures.
  if (keys) {
    log(LogLevel::Info,
        "Move the hand out of view and press Enter to capture the reference frame.");
    if (!live && !KeyPresses::wait())
      throw Error("capture: input ended before the reference frame");
  }
  KeyPresses presses(keys && live);
  if (keys && live) {
    bool quit = false;
    while (!presses.poll(quit)) {
      if (quit) throw Error("capture: input ended before the reference frame");
      if (!next()) throw Error(grabber->description() + ": ended before the reference frame");
    }
  }
  std::optional<GrabbedFrame> g = next();
  if (!g) throw Error(grabber->description() + ": gave no frame for the reference");
  const Frame reference = g->frame;
  std::vector<cv::Mat> extra;
  for (long long k = 1; k < reference_captures; ++k) {
    std::optional<GrabbedFrame> c = next();
    if (!c) throw Error(grabber->description() + ": ended during the reference's depth captures");
    extra.push_back(c->frame.depth);
  }
  writer.write_reference(reference, extra);
  log(LogLevel::Info, "reference written to " + (writer.folder() / "reference_color.png").string());

  // Training frames.
  if (keys)
    log(LogLevel::Info, "Now with the hand: press Enter for each frame, q and Enter to finish.");
  long long seen = 0;
  while (max_frames < 0 || writer.frames_written() < max_frames) {
    if (keys && !live && !KeyPresses::wait()) break;
    g = next();
    if (!g) break;
    bool take = !keys ? seen++ % every == 0 : true;
    if (keys && live) {
      bool quit = false;
      take = presses.poll(quit);
      if (quit) break;
    }
    if (!take) continue;
    if (g->frame.color.size() != reference.color.size())
      throw Error(grabber->description() + ": the frame size changed from the reference's");
    const std::string id = writer.write_frame(g->frame);
    log(LogLevel::Info, "frame " + id + " written");
  }
#ifdef HANDSEG_HAS_OPENNI2
  if (auto* camera = dynamic_cast<OpenNI2Grabber*>(grabber.get()); camera && a.has("record"))
    camera->stop_recording();
#endif
  grabber.reset();  // release the camera before labelling
  std::printf("captured a reference and %d frames into %s\n", writer.frames_written(),
              writer.folder().string().c_str());
  if (writer.frames_written() == 0 || a.has("no-label")) return 0;
  std::vector<std::string> label_args = {writer.folder().string()};
  if (reference_captures > 1) label_args.push_back("--average");
  if (a.has("quiet")) label_args.push_back("--quiet");
  return run_label(label_args);
}

}  // namespace handseg::cli

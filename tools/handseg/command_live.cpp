// handseg live MODEL SOURCE: segments each frame as it comes, the RoI following the hand from
// the previous frame's mask (§3.4 at run time); shows a window where there is a display, else
// writes overlay images and/or a video; prints frames per second.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <opencv2/imgproc.hpp>
#ifdef HANDSEG_HAS_HIGHGUI
#include <opencv2/highgui.hpp>
#endif

#include "cli.hpp"
#include "handseg/features/depth_registration.hpp"
#include "usage.hpp"
#include "frame_source.hpp"
#include "mjpeg_avi_writer.hpp"
#include "segmentation_model.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/segment/roi.hpp"
#include "handseg/report/images.hpp"
#include "handseg/segment/hand_tracker.hpp"

namespace handseg::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool display_available() {
#ifdef HANDSEG_HAS_HIGHGUI
  return std::getenv("DISPLAY") != nullptr || std::getenv("WAYLAND_DISPLAY") != nullptr;
#else
  return false;
#endif
}

}  // namespace

int run_live(const std::vector<std::string>& args) {
  const Arguments a(args, usage::live);
  std::vector<std::string> positional = a.positional();
  const std::string model_path = take_model_path(positional);
  if (!positional.empty())
    throw UsageError("'" + positional[0] +
                     "' is not a model file (give one model file, or none for the default model)");
  const auto [model, threshold, post_filter, no_depth_anchor, min_hand] =
      load_segmentation_model(a, model_path);
  const bool display = a.has("display") || (!a.has("no-display") && display_available());
  if (a.has("display") && !display_available())
    throw Error(
        "--display: no display (DISPLAY is not set, or this handseg was built without OpenCV's "
        "highgui)");
  fs::path out = a.get("out");
  if (out.empty() && !display && !a.has("video"))
    out = "handseg-live";  // something to look at afterwards
  if (!out.empty()) fs::create_directories(out);
  const long long max_frames = a.integer("frames", -1);
  const std::chrono::milliseconds timeout(a.integer("timeout", 5000));
  const long long full_every = a.integer("full-every", 15);

  Terminal terminal(a.has("quiet"));
  const LogCallback log = terminal.log();
  std::unique_ptr<Grabber> grabber = open_frame_source(a, log, /*allow_folder=*/true);
  const auto segmenter_ptr =
      std::make_shared<const Segmenter>(model, static_cast<int>(a.integer("threads", 0)));
  HandTrackerOptions tracking;
  tracking.threshold = threshold;
  tracking.post_filter = post_filter;
  tracking.track_roi = !a.has("no-roi");
  tracking.full_every = static_cast<int>(full_every);
  tracking.lost_after = static_cast<int>(a.integer("lost-after", tracking.lost_after));
  tracking.min_hand_cm2 = min_hand;
  tracking.votes = false;  // the mask alone is shown, written and scored
  tracking.exact = a.has("exact");
  tracking.exit_risk = a.number("exit-risk", tracking.exit_risk);
  tracking.no_depth_anchor_cm2 = no_depth_anchor;
  HandTracker tracker(segmenter_ptr, tracking);
  std::unique_ptr<MjpegAviWriter> video;  // written under a temporary name, renamed when complete
  log(LogLevel::Info, "segmenting " + grabber->description() +
                          (display ? " (press q or Esc in the window to stop)" : ""));

  long long frames = 0, roi_frames = 0, depth_missing_frames = 0;
  double segment_seconds = 0, f1_sum = 0, roi_f1_sum = 0;
  long long scored = 0, roi_scored = 0;
  const auto start = Clock::now();
  auto last_report = start;
  long long frames_at_report = 0;
  while (max_frames < 0 || frames < max_frames) {
    std::optional<GrabbedFrame> g = grabber->next(timeout);
    if (!g) break;
    const Frame& frame = g->frame;
    const auto t0 = Clock::now();
    const TrackedFrame tracked =
        tracker.track(frame, grabber->description() + ", frame " + std::to_string(g->index));
    const cv::Mat& mask = tracked.mask;
    const std::optional<cv::Rect>& area = tracked.area;
    segment_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    roi_frames += area ? 1 : 0;
    if (frames % 30 == 0) {  // the camera's registration, on the first frame and every 30th
      const cv::Point moved = segmenter_ptr->registration_shift(frame);
      if (moved != cv::Point(0, 0))
        log(LogLevel::Warning,
            "frame " + std::to_string(g->index) + ": " + describe_registration_shift(moved));
    }
    if (tracked.depth_missing) {
      // Said on the first such frame and then every 30th, not on every frame.
      if (depth_missing_frames++ % 30 == 0) {
        char note[200];
        std::snprintf(note, sizeof note,
                      "frame %lld: %.0f %% of the %s has no depth (too close to the camera? "
                      "sunlight? docs/cameras.md): "
                      "a model that reads depth sees no hand there",
                      static_cast<long long>(g->index), 100 * (1 - tracked.valid_depth),
                      area ? "RoI" : "frame");
        log(LogLevel::Warning, note);
      }
    }
    if (!g->mask.empty()) {
      const cv::Mat skin =
          mask / 255;  // scored as votes 0/1 of one tree: [votes > threshold] is the mask
      f1_sum += count_votes(skin, g->mask, 1).f1(0);
      ++scored;
      // The thesis's RoI experiment (Tab. 4.2) scores the RoI of the true mask: the hand without
      // the forearm, which a RoI that follows the hand leaves out on purpose.
      if (const auto hand = roi_from_mask(g->mask, frame.depth, frame.intrinsics.fx)) {
        roi_f1_sum += count_votes(skin, g->mask, 1, hand->rect).f1(0);
        ++roi_scored;
      }
    }
    ++frames;

    cv::Mat view = tint_overlay(frame.color, mask);
    if (area) cv::rectangle(view, *area, cv::Scalar(0, 200, 255), 2);
    const double fps_so_far =
        static_cast<double>(frames) / std::chrono::duration<double>(Clock::now() - start).count();
    char caption[128];
    std::snprintf(caption, sizeof caption, "frame %lld  %.1f fps%s",
                  static_cast<long long>(g->index), fps_so_far, area ? "  RoI" : "");
    cv::putText(view, caption, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    if (!out.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "%06lld_overlay.png", static_cast<long long>(g->index));
      write_image_atomically(out / name, view);
    }
    if (a.has("video")) {
      if (!video) video = std::make_unique<MjpegAviWriter>(a.get("video"), view.size(), 30);
      video->write(view);
    }
#ifdef HANDSEG_HAS_HIGHGUI
    if (display) {
      cv::imshow("handseg live", view);
      const int key = cv::waitKey(1);
      if (key == 'q' || key == 27) break;
    }
#endif
    const auto now = Clock::now();
    if (now - last_report >= std::chrono::seconds(1)) {
      const double fps = static_cast<double>(frames - frames_at_report) /
                         std::chrono::duration<double>(now - last_report).count();
      char line[128];
      std::snprintf(line, sizeof line, "frame %lld: %.1f fps (%.0f ms segmenting per frame)",
                    frames, fps, 1000 * segment_seconds / static_cast<double>(frames));
      log(LogLevel::Info, line);
      last_report = now;
      frames_at_report = frames;
    }
  }
  if (video) video->close();
  const double total = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf(
      "%lld frames in %.1f s: %.2f fps; %.0f ms segmenting per frame; %lld of them in the RoI of "
      "the previous frame\n",
      frames, total, total > 0 ? static_cast<double>(frames) / total : 0.0,
      frames > 0 ? 1000 * segment_seconds / static_cast<double>(frames) : 0.0, roi_frames);
  if (scored > 0)
    std::printf(
        "F1 against the source's ground truth at threshold %d: %.2f %% over the whole frame (mean "
        "over %lld frames)\n",
        threshold, 100 * f1_sum / static_cast<double>(scored), scored);
  if (roi_scored > 0)
    std::printf(
        "F1 inside the true hand's RoI (the thesis's RoI experiment): %.2f %% (mean over the %lld "
        "frames with a hand)\n",
        100 * roi_f1_sum / static_cast<double>(roi_scored), roi_scored);
  if (depth_missing_frames > 0)
    std::printf(
        "%lld frames had no depth on most of what was segmented (docs/cameras.md: each camera's "
        "minimum range)\n",
        depth_missing_frames);
  if (!out.empty()) std::printf("overlays: %s/NNNNNN_overlay.png\n", out.string().c_str());
  if (a.has("video")) std::printf("video: %s\n", a.get("video").c_str());
  if (frames == 0) throw Error(grabber->description() + ": gave no frame");
  return 0;
}

}  // namespace handseg::cli

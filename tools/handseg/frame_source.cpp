// Opening the frame source named on the command line.

#include "frame_source.hpp"

#include "handseg/camera/folder_grabber.hpp"
#include "handseg/camera/synthetic_grabber.hpp"
#ifdef HANDSEG_HAS_OPENNI2
#include "handseg/camera/openni2_grabber.hpp"
#endif
#ifdef HANDSEG_HAS_FREENECT
#include "handseg/camera/freenect_grabber.hpp"
#endif

namespace handseg::cli {

#ifdef HANDSEG_HAS_OPENNI2
namespace {

// The camera options that take yes or no (only the OpenNI2 source has them).
std::optional<bool> yes_no(const Arguments& a, const std::string& name) {
  if (!a.has(name)) return std::nullopt;
  const std::string v = a.get(name);
  if (v == "yes" || v == "on" || v == "1") return true;
  if (v == "no" || v == "off" || v == "0") return false;
  throw UsageError("option --" + name + " takes yes or no, not '" + v + "'");
}

}  // namespace
#endif

std::unique_ptr<Grabber> open_frame_source(const Arguments& a, const LogCallback& log,
                                           bool allow_folder) {
  int given = 0;
  for (const char* o : {"device", "oni", "freenect", "folder", "synthetic"})
    given += a.has(o) ? 1 : 0;
  if (given != 1)
    throw UsageError(
        std::string("give exactly one frame source: --device[=URI], --oni FILE, --freenect[=N], ") +
        (allow_folder ? "--folder SESSION, " : "") + "or --synthetic");
  if (a.has("folder")) {
    if (!allow_folder)
      throw UsageError("--folder is not a capture source; use --oni, --device or --synthetic");
    if (a.has("focal"))
      return std::make_unique<FolderGrabber>(a.get("folder"),
                                             Intrinsics::with_focal_length(a.number("focal", 0)));
    return std::make_unique<FolderGrabber>(a.get("folder"));
  }
  if (a.has("synthetic")) {
    SceneParameters scene;
    scene.rows = static_cast<int>(a.integer("height", 480));
    scene.cols = static_cast<int>(a.integer("width", 640));
    return std::make_unique<SyntheticGrabber>(scene,
                                              static_cast<int>(a.integer("synthetic-frames", 30)),
                                              static_cast<std::uint64_t>(a.integer("seed", 1)));
  }
  if (a.has("freenect")) {
#ifdef HANDSEG_HAS_FREENECT
    FreenectOptions o;
    const long long n = a.integer("freenect", 1);  // the n-th Kinect, from 1; alone: the first
    if (n < 1) throw UsageError("--freenect=N counts Kinects from 1");
    o.device_index = static_cast<int>(n - 1);
    auto grabber = std::make_unique<FreenectGrabber>(o);
    for (const std::string& note : grabber->notes()) log(LogLevel::Info, note);
    return grabber;
#else
    throw Error(
        "this handseg was built without libfreenect, so --freenect is not available; install "
        "libfreenect-dev and build again (docs/cameras.md)");
#endif
  }
#ifdef HANDSEG_HAS_OPENNI2
  OpenNI2Options o;
  if (a.has("oni")) {
    o.uri = a.get("oni");
    if (o.uri.empty() || o.uri == "1") throw UsageError("--oni needs a recording file");
  } else {
    o.uri = a.get("device") == "1" ? "" : a.get("device");  // --device alone: the first camera
  }
  o.width = static_cast<int>(a.integer("width", o.width));
  o.height = static_cast<int>(a.integer("height", o.height));
  o.fps = static_cast<int>(a.integer("fps", o.fps));
  o.mirror = yes_no(a, "mirror").value_or(false);
  o.recording_mirrored = yes_no(a, "recording-mirrored");
  o.recording_registered = yes_no(a, "recording-registered");
  auto grabber = std::make_unique<OpenNI2Grabber>(o);
  for (const std::string& note : grabber->notes()) log(LogLevel::Info, note);
  return grabber;
#else
  (void)log;
  throw Error(
      "this handseg was built without OpenNI2, so --device and --oni are not available; install "
      "libopenni2-dev and build again (docs/cameras.md)");
#endif
}

}  // namespace handseg::cli

// OpenNI2Grabber: both streams started together and read with waitForAnyStream (reading one
// stream of a recording to its end before starting the other blocks in OpenNI2 2.2), frames
// paired by timestamp, every wait bounded, and a tear-down in the one order that lets
// OpenNI::shutdown return (recorder, streams, device; the runtime stays, see below).

#include "handseg/camera/openni2_grabber.hpp"

#include <OpenNI.h>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "handseg/camera/oni_recording_info.hpp"

namespace handseg {
namespace {

namespace fs = std::filesystem;

// OpenNI2's runtime is one per process. It is initialised on first use and stays until the
// process ends: shutting it down and initialising it again (one grabber after another) crashed
// Debian's OpenNI2 2.2 now and then in its file player.
void acquire_runtime() {
  static std::mutex mutex;
  static bool initialised = false;
  std::lock_guard<std::mutex> lock(mutex);
  if (initialised) return;
  if (openni::OpenNI::initialize() != openni::STATUS_OK)
    detail::fail("OpenNI2: cannot initialise: ", openni::OpenNI::getExtendedError());
  initialised = true;
}

std::string last_error() {
  std::string e = openni::OpenNI::getExtendedError();
  while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
  while (!e.empty() && (e.front() == '\t' || e.front() == ' ')) e.erase(e.begin());
  return e.empty() ? "no detail from OpenNI2" : e;
}

const char* pixel_format_name(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM:
      return "depth 1 mm";
    case openni::PIXEL_FORMAT_DEPTH_100_UM:
      return "depth 100 um";
    case openni::PIXEL_FORMAT_SHIFT_9_2:
      return "depth shift 9.2";
    case openni::PIXEL_FORMAT_SHIFT_9_3:
      return "depth shift 9.3";
    case openni::PIXEL_FORMAT_RGB888:
      return "RGB888";
    case openni::PIXEL_FORMAT_YUV422:
      return "YUV422";
    case openni::PIXEL_FORMAT_GRAY8:
      return "gray 8";
    case openni::PIXEL_FORMAT_GRAY16:
      return "gray 16";
    case openni::PIXEL_FORMAT_JPEG:
      return "JPEG";
    case openni::PIXEL_FORMAT_YUYV:
      return "YUYV";
    default:
      return "unknown";
  }
}

}  // namespace

struct OpenNI2Grabber::Impl {
  OpenNI2Options options;
  bool is_file = false;
  bool streams_started = false;
  std::string name;
  openni::Device device;
  openni::VideoStream depth, color;
  openni::Recorder recorder;
  fs::path recording_path, recording_temporary;
  bool registered = false;
  bool flip = false;
  Intrinsics intrinsics;
  std::vector<std::string> notes;
  std::int64_t depth_frames = 0, color_frames = 0;  // in a recording
  std::int64_t depth_read = 0, color_read = 0;
  std::int64_t emitted = 0;
  struct Pending {
    cv::Mat image;
    std::int64_t timestamp_us = 0;
    bool present = false;
  } pending_depth, pending_color;

  explicit Impl(const OpenNI2Options& o) : options(o) {}

  ~Impl() { close(); }

  void open() {
    acquire_runtime();
    std::string uri = options.uri;
    is_file = !uri.empty() && (fs::is_regular_file(uri) || fs::path(uri).extension() == ".oni");
    OniRecordingInfo info;
    if (is_file) {
      if (!fs::exists(uri)) detail::fail(uri, ": the recording does not exist");
      info = read_oni_recording_info(uri);  // a clear error for a file that is no recording
      name = "recording " + uri;
    } else if (uri.empty()) {
      // The first *camera*: OpenNI's "any device" also opens Debian's DummyDevice driver,
      // which makes up frames, so without a listed camera this is an error.
      const auto uris = device_uris();
      if (uris.empty())
        detail::fail(
            "OpenNI2: no camera found. Is it plugged in, and may this user open it "
            "(docs/cameras.md: udev rules)?");
      uri = uris.front();
      name = "camera " + uri;
    } else {
      name = "camera " + uri;
    }
    if (device.open(uri.c_str()) != openni::STATUS_OK)
      detail::fail(name, ": cannot open", is_file ? " (a damaged or truncated recording?)" : "",
                   ": ", last_error());
    if (!device.hasSensor(openni::SENSOR_DEPTH)) detail::fail(name, ": has no depth stream");
    if (!device.hasSensor(openni::SENSOR_COLOR)) detail::fail(name, ": has no color stream");
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      detail::fail(name, ": cannot create the depth stream: ", last_error());
    if (color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK)
      detail::fail(name, ": cannot create the color stream: ", last_error());
    if (is_file)
      configure_playback(info);
    else
      configure_camera();
    set_intrinsics();
  }

  // The streams start at the first next(), not in open(): a recording started before it
  // (start_recording) then gets every frame. Started in open(), a file's first frame could
  // pass before the recorder was attached, and the copy lost it (1 run in 15 under load).
  void start_streams() {
    if (streams_started) return;
    if (depth.start() != openni::STATUS_OK)
      detail::fail(name, ": cannot start the depth stream: ", last_error());
    if (color.start() != openni::STATUS_OK)
      detail::fail(name, ": cannot start the color stream: ", last_error());
    streams_started = true;
  }

  void configure_playback(const OniRecordingInfo& info) {
    openni::PlaybackControl* playback = device.getPlaybackControl();
    if (!playback) detail::fail(name, ": OpenNI2 gives no playback control for it");
    playback->setSpeed(-1.0f);  // as fast as the caller reads: no real-time pacing
    playback->setRepeatEnabled(false);
    depth_frames = playback->getNumberOfFrames(depth);
    color_frames = playback->getNumberOfFrames(color);
    if (depth_frames <= 0) detail::fail(name, ": the recording holds no depth frame");
    if (color_frames <= 0) detail::fail(name, ": the recording holds no color frame");
    const bool reported_registration =
        device.getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
    if (options.recording_registered) {
      registered = *options.recording_registered;
    } else if (!reported_registration && info.depth_registered.value_or(false)) {
      registered = true;
      notes.push_back(
          name +
          ": OpenNI2 reports registration off, but the recording's own properties say the camera "
          "registered depth to color (AlternativeViewPoint); treating depth as registered");
    } else {
      registered = reported_registration || info.depth_registered.value_or(false);
    }
    if (!registered) notes.push_back(name + ": depth is not registered to color in this recording");
    const bool mirrored = options.recording_mirrored
                              ? *options.recording_mirrored
                              : info.mirrored.value_or(false) || depth.getMirroringEnabled() ||
                                    color.getMirroringEnabled();
    flip = mirrored != options.mirror;
    if (mirrored && flip) notes.push_back(name + ": the recording is mirrored; flipping it back");
  }

  void configure_camera() {
    auto set_mode = [&](openni::VideoStream& stream, openni::PixelFormat format, const char* what) {
      const openni::SensorInfo& sensor = stream.getSensorInfo();
      const auto& modes = sensor.getSupportedVideoModes();
      std::string available;
      for (int i = 0; i < modes.getSize(); ++i) {
        const openni::VideoMode& m = modes[i];
        if (m.getResolutionX() == options.width && m.getResolutionY() == options.height &&
            m.getFps() == options.fps && m.getPixelFormat() == format) {
          if (stream.setVideoMode(m) != openni::STATUS_OK)
            detail::fail(name, ": cannot set the ", what, " mode: ", last_error());
          return;
        }
        available += " " + std::to_string(m.getResolutionX()) + "x" +
                     std::to_string(m.getResolutionY()) + "@" + std::to_string(m.getFps()) + " (" +
                     pixel_format_name(m.getPixelFormat()) + ")";
      }
      detail::fail(name, ": the ", what, " stream has no mode ", options.width, "x", options.height,
                   "@", options.fps, " in ", pixel_format_name(format), "; it offers:", available);
    };
    set_mode(depth, openni::PIXEL_FORMAT_DEPTH_1_MM, "depth");
    set_mode(color, openni::PIXEL_FORMAT_RGB888, "color");
    registered = false;
    if (options.register_depth) {
      if (device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) &&
          device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) ==
              openni::STATUS_OK)
        registered = true;
      else
        notes.push_back(
            name + ": the device cannot register depth to color; depth and color are not aligned");
    }
    if (device.setDepthColorSyncEnabled(true) != openni::STATUS_OK)
      notes.push_back(
          name + ": the device cannot synchronise depth and color; frames are paired by timestamp");
    for (openni::VideoStream* s : {&depth, &color})
      if (s->setMirroringEnabled(options.mirror) != openni::STATUS_OK)
        notes.push_back(name + ": cannot set mirroring " + (options.mirror ? "on" : "off") + ": " +
                        last_error());
    flip = false;
  }

  void set_intrinsics() {
    const openni::VideoMode mode = color.getVideoMode();
    const double w = mode.getResolutionX(), h = mode.getResolutionY();
    const double hfov = color.getHorizontalFieldOfView(), vfov = color.getVerticalFieldOfView();
    if (hfov > 0.1 && hfov < 3.0 && vfov > 0.1 && vfov < 3.0) {
      intrinsics.fx = (w / 2) / std::tan(hfov / 2);  // pinhole: the field of view spans the width
      intrinsics.fy = (h / 2) / std::tan(vfov / 2);
    } else {
      intrinsics.fx = intrinsics.fy = 525.0 * w / 640.0;
      notes.push_back(name + ": no color field of view; using the Kinect / Xtion focal length " +
                      std::to_string(static_cast<int>(intrinsics.fx)) + " px");
    }
  }

  void close() {
    stop_recording();
    // Order matters: the recorder first, streams stopped before they are destroyed, all before
    // the device closes; another order can make OpenNI::shutdown (at process end) hang.
    if (color.isValid()) color.stop();
    if (depth.isValid()) depth.stop();
    if (color.isValid()) color.destroy();
    if (depth.isValid()) depth.destroy();
    if (device.isValid()) device.close();
  }

  void stop_recording() {
    if (!recorder.isValid()) return;
    recorder.stop();
    recorder.destroy();
    std::error_code ec;
    fs::rename(recording_temporary, recording_path, ec);
    if (ec)
      detail::fail(recording_path.string(), ": cannot rename the finished recording from ",
                   recording_temporary.string(), ": ", ec.message());
  }

  cv::Mat convert(const openni::VideoFrameRef& f, bool is_depth) const {
    const int w = f.getWidth(), h = f.getHeight();
    const openni::PixelFormat format = f.getVideoMode().getPixelFormat();
    void* data = const_cast<void*>(f.getData());
    const std::size_t stride = static_cast<std::size_t>(f.getStrideInBytes());
    cv::Mat out;
    if (is_depth) {
      if (format == openni::PIXEL_FORMAT_DEPTH_1_MM) {
        cv::Mat(h, w, CV_16UC1, data, stride).copyTo(out);
      } else if (format == openni::PIXEL_FORMAT_DEPTH_100_UM) {
        cv::Mat(h, w, CV_16UC1, data, stride).convertTo(out, CV_16U, 0.1);
      } else {
        detail::fail(name, ": depth comes as ", pixel_format_name(format),
                     "; only millimetre or 100 um depth is supported");
      }
    } else {
      if (format == openni::PIXEL_FORMAT_RGB888)
        cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, stride), out, cv::COLOR_RGB2BGR);
      else if (format == openni::PIXEL_FORMAT_GRAY8)
        cv::cvtColor(cv::Mat(h, w, CV_8UC1, data, stride), out, cv::COLOR_GRAY2BGR);
      else
        detail::fail(name, ": color comes as ", pixel_format_name(format),
                     "; only RGB888 is supported");
    }
    if (flip) cv::flip(out, out, 1);
    return out;
  }

  bool recording_ended() const {
    return is_file && ((depth_read >= depth_frames && !pending_depth.present) ||
                       (color_read >= color_frames && !pending_color.present));
  }

  std::optional<GrabbedFrame> next(std::chrono::milliseconds timeout) {
    start_streams();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    openni::VideoStream* streams[2] = {&depth, &color};
    for (;;) {
      if (pending_depth.present && pending_color.present) {
        const std::int64_t gap = pending_color.timestamp_us - pending_depth.timestamp_us;
        if (std::llabs(gap) <= options.max_pair_gap_us) return take_pair();
        (gap > 0 ? pending_depth : pending_color).present = false;  // the older one has no partner
      }
      if (recording_ended()) return std::nullopt;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      int which = -1;
      const openni::Status s = openni::OpenNI::waitForAnyStream(
          streams, 2, &which, static_cast<int>(std::max<std::int64_t>(left.count(), 0)));
      if (s != openni::STATUS_OK || which < 0) {
        if (is_file && (depth_read >= depth_frames || color_read >= color_frames))
          return std::nullopt;
        detail::fail(
            name, ": no frame within ", timeout.count(), " ms",
            is_file ? " (the recording stalled or is damaged)" : " (was the camera unplugged?)");
      }
      openni::VideoFrameRef f;
      if (streams[which]->readFrame(&f) != openni::STATUS_OK || !f.isValid())
        detail::fail(name, ": cannot read a ", which == 0 ? "depth" : "color",
                     " frame: ", last_error());
      Pending& p = which == 0 ? pending_depth : pending_color;
      p.image = convert(f, which == 0);
      p.timestamp_us = static_cast<std::int64_t>(f.getTimestamp());
      p.present = true;
      ++(which == 0 ? depth_read : color_read);
    }
  }

  GrabbedFrame take_pair() {
    GrabbedFrame g;
    g.frame.color = pending_color.image;
    g.frame.depth = pending_depth.image;
    g.frame.intrinsics = intrinsics;
    g.color_timestamp_us = pending_color.timestamp_us;
    g.depth_timestamp_us = pending_depth.timestamp_us;
    g.index = emitted++;
    pending_color.present = pending_depth.present = false;
    validate(g.frame, name + ", frame " + std::to_string(g.index));
    return g;
  }
};

OpenNI2Grabber::OpenNI2Grabber(const OpenNI2Options& options)
    : impl_(std::make_unique<Impl>(options)) {
  impl_->open();
}

OpenNI2Grabber::~OpenNI2Grabber() {
  try {
    impl_->close();
  } catch (...) {  // a destructor must not throw; the recording's temporary file stays
  }
}

std::optional<GrabbedFrame> OpenNI2Grabber::next(std::chrono::milliseconds timeout) {
  return impl_->next(timeout);
}

std::optional<std::int64_t> OpenNI2Grabber::frame_count() const {
  if (!impl_->is_file) return std::nullopt;
  return std::min(impl_->depth_frames, impl_->color_frames);
}

void OpenNI2Grabber::seek(std::int64_t index) {
  if (!impl_->is_file) detail::fail(impl_->name, ": a live camera cannot seek");
  check_seek_index(index);
  if (impl_->recorder.isValid()) detail::fail(impl_->name, ": cannot seek while recording");
  if (index < impl_->emitted) {  // start again from the beginning
    const OpenNI2Options options = impl_->options;
    impl_->close();
    impl_ = std::make_unique<Impl>(options);
    impl_->open();
  }
  while (impl_->emitted < index)
    if (!impl_->next(std::chrono::milliseconds(5000)))
      detail::fail(impl_->name, ": the recording ended before frame ", index);
}

bool OpenNI2Grabber::is_live() const {
  return !impl_->is_file;
}
std::string OpenNI2Grabber::description() const {
  return impl_->name;
}
bool OpenNI2Grabber::depth_registered() const {
  return impl_->registered;
}
std::vector<std::string> OpenNI2Grabber::notes() const {
  return impl_->notes;
}

void OpenNI2Grabber::start_recording(const std::filesystem::path& oni_file) {
  if (impl_->recorder.isValid())
    detail::fail(oni_file.string(), ": already recording to ", impl_->recording_path.string());
  impl_->recording_path = oni_file;
  impl_->recording_temporary = oni_file.string() + ".part";
  if (impl_->recorder.create(impl_->recording_temporary.string().c_str()) != openni::STATUS_OK)
    detail::fail(oni_file.string(), ": cannot create the recording: ", last_error());
  if (impl_->recorder.attach(impl_->depth, false) != openni::STATUS_OK ||
      impl_->recorder.attach(impl_->color, false) != openni::STATUS_OK ||
      impl_->recorder.start() != openni::STATUS_OK) {
    const std::string why = last_error();
    impl_->recorder.destroy();
    detail::fail(oni_file.string(), ": cannot record: ", why);
  }
  // OpenNI2's recorder starts on a thread of its own and drops every frame that arrives before it
  // has: wait until it has written both streams' "data begin" records. It sets its started flag
  // right after writing them, hence the short pause after.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (oni_streams_begun(impl_->recording_temporary) < 2) {
    if (std::chrono::steady_clock::now() > deadline) {
      impl_->recorder.destroy();
      detail::fail(oni_file.string(), ": the recorder did not start within 10 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

void OpenNI2Grabber::stop_recording() {
  impl_->stop_recording();
}

std::vector<std::string> OpenNI2Grabber::device_uris() {
  acquire_runtime();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::vector<std::string> uris;
  for (int i = 0; i < devices.getSize(); ++i) uris.emplace_back(devices[i].getUri());
  return uris;
}

}  // namespace handseg

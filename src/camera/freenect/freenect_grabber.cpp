// FreenectGrabber: libfreenect's callbacks, driven by freenect_process_events in next().

#include "handseg/camera/freenect_grabber.hpp"

#include <libfreenect.h>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace handseg {

std::uint16_t kinect_raw_depth_to_mm(std::uint16_t raw) {
  if (raw >= FREENECT_DEPTH_RAW_NO_VALUE) return 0;
  const double denominator = 3.3309495161 - 0.0030711016 * raw;
  if (denominator <= 0.0) return 0;
  const double mm = std::round(1000.0 / denominator);
  return mm > 0.0 && mm <= FREENECT_DEPTH_MM_MAX_VALUE ? static_cast<std::uint16_t>(mm) : 0;
}

struct FreenectGrabber::Impl {
  FreenectOptions options;
  bool registered = true;
  freenect_context* context = nullptr;
  freenect_device* device = nullptr;
  cv::Mat rgb, depth;  // the newest images from the callbacks
  std::uint32_t rgb_time = 0, depth_time = 0;
  bool rgb_new = false, depth_new = false;
  std::int64_t index = 0;
  std::vector<std::string> notes;

  static Impl& of(freenect_device* d) { return *static_cast<Impl*>(freenect_get_user(d)); }

  static void on_video(freenect_device* d, void* data, std::uint32_t timestamp) {
    Impl& self = of(d);
    std::memcpy(self.rgb.data, data, self.rgb.total() * self.rgb.elemSize());
    self.rgb_time = timestamp;
    self.rgb_new = true;
  }
  static void on_depth(freenect_device* d, void* data, std::uint32_t timestamp) {
    Impl& self = of(d);
    const auto* in = static_cast<const std::uint16_t*>(data);
    auto* out = self.depth.ptr<std::uint16_t>();
    const std::size_t n = self.depth.total();
    if (self.registered) {
      std::memcpy(out, in, n * sizeof(std::uint16_t));  // millimetres already, 0 = no data
    } else {
      for (std::size_t i = 0; i < n; ++i) out[i] = kinect_raw_depth_to_mm(in[i]);
    }
    self.depth_time = timestamp;
    self.depth_new = true;
  }

  ~Impl() {
    if (device) {
      freenect_stop_video(device);
      freenect_stop_depth(device);
      freenect_close_device(device);
    }
    if (context) freenect_shutdown(context);
  }
};

FreenectGrabber::FreenectGrabber(const FreenectOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  const bool fakenect = std::getenv("FAKENECT_PATH") != nullptr;
  FreenectDepth depth = options.depth;
  if (depth == FreenectDepth::Auto)
    depth = fakenect ? FreenectDepth::Raw11Bit : FreenectDepth::Registered;
  s.registered = depth == FreenectDepth::Registered;
  if (fakenect && s.registered)
    detail::fail(
        "freenect: FAKENECT_PATH is set, and fakenect recordings play back raw 11-bit depth only; "
        "use the raw depth mode (FreenectDepth::Raw11Bit)");
  if (fakenect)
    s.notes.push_back(std::string("freenect: playing back the fakenect recording ") +
                      std::getenv("FAKENECT_PATH") +
                      ": raw 11-bit depth in millimetres by the OpenKinect approximation, not "
                      "registered to color");
  else if (!s.registered)
    s.notes.push_back(
        "freenect: raw 11-bit depth converted to millimetres, not registered to color");
  if (freenect_init(&s.context, nullptr) < 0 || !s.context)
    detail::fail("freenect: libfreenect did not start");
  freenect_set_log_level(s.context, FREENECT_LOG_FATAL);  // the library never prints
  freenect_select_subdevices(s.context, FREENECT_DEVICE_CAMERA);
  const int count = freenect_num_devices(s.context);
  if (options.device_index < 0 || options.device_index >= count)
    detail::fail("freenect: no Kinect at index ", options.device_index, " (", count,
                 " found; is it plugged in, and may this user open it? docs/cameras.md)");
  if (freenect_open_device(s.context, &s.device, options.device_index) < 0 || !s.device) {
    s.device = nullptr;
    detail::fail("freenect: cannot open the Kinect at index ", options.device_index);
  }
  freenect_set_user(s.device, &s);
  const freenect_frame_mode video =
      freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
  const freenect_frame_mode depth_mode = freenect_find_depth_mode(
      FREENECT_RESOLUTION_MEDIUM, s.registered ? FREENECT_DEPTH_REGISTERED : FREENECT_DEPTH_11BIT);
  if (!video.is_valid || !depth_mode.is_valid || freenect_set_video_mode(s.device, video) < 0 ||
      freenect_set_depth_mode(s.device, depth_mode) < 0)
    detail::fail("freenect: the Kinect does not offer 640x480 RGB and ",
                 s.registered ? "registered" : "11-bit", " depth");
  s.rgb.create(video.height, video.width, CV_8UC3);
  s.depth.create(depth_mode.height, depth_mode.width, CV_16UC1);
  freenect_set_video_callback(s.device, &Impl::on_video);
  freenect_set_depth_callback(s.device, &Impl::on_depth);
  if (freenect_start_video(s.device) < 0 || freenect_start_depth(s.device) < 0)
    detail::fail("freenect: the Kinect's streams do not start");
  if (options.focal_px <= 0.0)
    s.notes.push_back("freenect: the Kinect v1's focal length of 525 px at 640x480 is assumed");
}

FreenectGrabber::~FreenectGrabber() = default;

std::optional<GrabbedFrame> FreenectGrabber::next(std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  s.rgb_new = s.depth_new = false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!(s.rgb_new && s.depth_new)) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero())
      detail::fail(description(), ": no ",
                   s.rgb_new     ? "depth"
                   : s.depth_new ? "color"
                                 : "color or depth",
                   " image within ", timeout.count(), " ms");
    timeval wait{0, 100000};  // 0.1 s, so that the deadline is kept
    if (freenect_process_events_timeout(s.context, &wait) < 0)
      detail::fail(description(), ": the Kinect stopped");
  }
  GrabbedFrame out;
  cv::cvtColor(s.rgb, out.frame.color, cv::COLOR_RGB2BGR);
  out.frame.depth = s.depth.clone();
  const double f = s.options.focal_px > 0.0 ? s.options.focal_px : 525.0 * s.rgb.cols / 640.0;
  out.frame.intrinsics = Intrinsics::with_focal_length(f);
  out.index = s.index++;
  // libfreenect's timestamps count the camera's 60 MHz clock.
  out.color_timestamp_us = static_cast<std::int64_t>(s.rgb_time) / 60;
  out.depth_timestamp_us = static_cast<std::int64_t>(s.depth_time) / 60;
  return out;
}

std::string FreenectGrabber::description() const {
  return "Kinect " + std::to_string(impl_->options.device_index) + " (libfreenect)";
}

bool FreenectGrabber::depth_registered() const {
  return impl_->registered;
}

std::vector<std::string> FreenectGrabber::notes() const {
  return impl_->notes;
}

int FreenectGrabber::device_count() {
  freenect_context* context = nullptr;
  if (freenect_init(&context, nullptr) < 0 || !context) return 0;
  freenect_set_log_level(context, FREENECT_LOG_FATAL);
  const int count = freenect_num_devices(context);
  freenect_shutdown(context);
  return count;
}

}  // namespace handseg

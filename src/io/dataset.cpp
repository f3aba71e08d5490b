// Data-set folders: reading, writing, splitting.

#include "handseg/io/dataset.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "handseg/core/atomic_file.hpp"
#include "handseg/core/error.hpp"
#include "handseg/core/random.hpp"
#include "handseg/io/frame_io.hpp"

namespace handseg {

namespace fs = std::filesystem;

void validate_mask(const cv::Mat& mask, const cv::Size& size, const std::string& what) {
  if (mask.empty()) detail::fail(what, ": the mask is empty");
  if (mask.type() != CV_8UC1)
    detail::fail(what, ": a mask must be 8-bit, one channel; got ", cv::typeToString(mask.type()));
  if (mask.size() != size)
    detail::fail(what, ": the mask is ", mask.cols, "x", mask.rows, " but the frame is ",
                 size.width, "x", size.height);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (row[x] != mask_value::invalid && row[x] != mask_value::skin &&
          row[x] != mask_value::non_skin)
        detail::fail(what, ": pixel (", x, ", ", y, ") is ", int(row[x]),
                     "; a mask holds only 0 (invalid), 128 (skin) and 255 (non-skin)");
  }
}

fs::path Session::reference_depth(int capture) const {
  return folder / (capture == 0 ? std::string("reference_depth.png")
                                : "reference_depth_" + std::to_string(capture) + ".png");
}
fs::path Session::color(const std::string& id) const {
  const fs::path png = folder / "frames" / (id + "_color.png");
  if (fs::exists(png)) return png;
  const fs::path jpg = folder / "frames" / (id + "_color.jpg");  // e.g. as a camera's SDK saved it
  return fs::exists(jpg) ? jpg : png;
}
bool Session::has_reference() const {
  return fs::exists(reference_color());
}
fs::path Session::depth(const std::string& id, int capture) const {
  return folder / "frames" /
         (capture == 0 ? id + "_depth.png" : id + "_depth_" + std::to_string(capture) + ".png");
}

cv::Mat average_valid_depth(const std::vector<cv::Mat>& captures) {
  if (captures.empty()) detail::fail("averaging depth: no capture");
  cv::Mat sum(captures[0].size(), CV_64F, cv::Scalar(0)),
      count(captures[0].size(), CV_32S, cv::Scalar(0));
  for (const cv::Mat& d : captures) {
    if (d.size() != captures[0].size() || d.type() != CV_16UC1)
      detail::fail("averaging depth: captures differ in size or type");
    for (int y = 0; y < d.rows; ++y)
      for (int x = 0; x < d.cols; ++x) {
        const std::uint16_t v = d.at<std::uint16_t>(y, x);
        if (!is_valid_depth(v)) continue;
        sum.at<double>(y, x) += v;
        ++count.at<int>(y, x);
      }
  }
  cv::Mat out(captures[0].size(), CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x)
      if (count.at<int>(y, x) > 0)
        out.at<std::uint16_t>(y, x) =
            static_cast<std::uint16_t>(std::lround(sum.at<double>(y, x) / count.at<int>(y, x)));
  return out;
}

namespace {

cv::Mat read_depth_captures(const std::function<fs::path(int)>& path, bool average) {
  cv::Mat first = read_depth_image(path(0));
  if (!average) return first;
  std::vector<cv::Mat> all{first};
  for (int k = 1; fs::exists(path(k)); ++k) {
    all.push_back(read_depth_image(path(k)));
    if (all.back().size() != first.size() || all.back().type() != CV_16UC1)
      detail::fail(path(k).string(), ": this capture differs in size or type from ",
                   path(0).string());
  }
  return average_valid_depth(all);
}

}  // namespace

Frame Session::read_reference(bool average_captures) const {
  Frame f;
  f.color = read_color_image(reference_color());
  f.depth = read_depth_captures([&](int k) { return reference_depth(k); }, average_captures);
  f.intrinsics = intrinsics;
  validate(f, reference_color().string());
  return f;
}

Frame Session::read_frame(const std::string& id, bool average_captures) const {
  Frame f;
  f.color = read_color_image(color(id));
  f.depth = read_depth(id, average_captures);
  f.intrinsics = intrinsics;
  validate(f, color(id).string());
  return f;
}

cv::Mat Session::read_mask(const std::string& id) const {
  const cv::Mat m = read_image(mask(id), cv::IMREAD_UNCHANGED, "mask");
  validate_mask(m, m.size(),
                mask(id).string());  // the size is checked against the frame by its user
  return m;
}

cv::Mat Session::read_depth(const std::string& id, bool average_captures) const {
  return read_depth_captures([&](int k) { return depth(id, k); }, average_captures);
}

cv::Mat Session::read_label(const std::string& id) const {
  const cv::Mat m = read_image(label(id), cv::IMREAD_UNCHANGED, "label");
  validate_mask(m, m.size(), label(id).string());
  return m;
}

namespace {

Session open_session_with(const fs::path& folder, const std::optional<Intrinsics>& given) {
  Session s;
  s.folder = folder;
  s.name = folder.filename().string();
  if (s.name.empty()) s.name = folder.parent_path().filename().string();
  if (!fs::exists(folder)) detail::fail(folder.string(), ": no such folder");
  if (!fs::is_directory(folder)) detail::fail(folder.string(), ": not a folder");
  if (given) {
    s.intrinsics = *given;
  } else {
    const fs::path camera = folder / "camera.yml";
    if (!fs::exists(camera))
      detail::fail(camera.string(), ": the session's camera file is missing");
    s.intrinsics = read_camera_file(camera);
  }
  // The reference frame is optional (only reference labeling reads it), but never half there.
  if (fs::exists(s.reference_color()) != fs::exists(s.reference_depth()))
    detail::fail(
        (fs::exists(s.reference_color()) ? s.reference_depth() : s.reference_color()).string(),
        ": missing (a reference frame is a color and a depth image)");
  const fs::path frames = folder / "frames";
  if (!fs::is_directory(frames))
    detail::fail(frames.string(), ": the session has no frames folder");
  for (const auto& entry : fs::directory_iterator(frames)) {
    const std::string name = entry.path().filename().string();
    for (const std::string suffix : {"_color.png", "_color.jpg"})
      if (name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string id = name.substr(0, name.size() - suffix.size());
        if (!fs::exists(s.depth(id)))
          detail::fail(s.depth(id).string(), ": missing (the frame has a color image)");
        s.frames.push_back(id);
      }
  }
  if (s.frames.empty())
    detail::fail(frames.string(),
                 ": the session has no frames (NNNNNN_color.png or .jpg + NNNNNN_depth.png)");
  std::sort(s.frames.begin(), s.frames.end());
  if (const auto twice = std::adjacent_find(s.frames.begin(), s.frames.end());
      twice != s.frames.end())
    detail::fail((frames / (*twice + "_color.jpg")).string(),
                 ": the frame also has a _color.png; keep one of them");
  return s;
}

}  // namespace

Session open_session(const fs::path& folder) {
  return open_session_with(folder, std::nullopt);
}

Session open_session(const fs::path& folder, const Intrinsics& intrinsics) {
  if (!(intrinsics.has_focal_length() && intrinsics.fx < 1e6 && intrinsics.fy < 1e6))
    detail::fail(folder.string(), ": the given focal length (", intrinsics.fx, ", ", intrinsics.fy,
                 ") must be positive and finite");
  return open_session_with(folder, intrinsics);
}

std::vector<Session> open_dataset(const fs::path& folder) {
  if (!fs::is_directory(folder))
    detail::fail(folder.string(), ": the data set folder does not exist");
  if (fs::exists(folder / "camera.yml")) return {open_session(folder)};
  std::vector<fs::path> candidates;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_directory()) continue;
    if (fs::exists(entry.path() / "camera.yml"))
      candidates.push_back(entry.path());
    else if (fs::is_directory(entry.path() /
                              "frames"))  // a session that lost its camera file: not skipped unseen
      detail::fail((entry.path() / "camera.yml").string(),
                   ": the session's camera file is missing (it has frames/)");
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<Session> sessions;
  for (const auto& c : candidates) sessions.push_back(open_session(c));
  if (sessions.empty())
    detail::fail(folder.string(),
                 ": no session in the data set (a session folder holds camera.yml)");
  return sessions;
}

void split_sessions(const std::vector<Session>& sessions, double verification_fraction,
                    std::uint64_t seed, std::vector<Session>& training,
                    std::vector<Session>& verification) {
  if (!(verification_fraction >= 0.0 && verification_fraction < 1.0))
    detail::fail("the verification fraction must be in [0, 1), not ", verification_fraction);
  std::vector<std::size_t> order(sessions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  Random random(seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[random.below(i)]);
  std::size_t verify = static_cast<std::size_t>(
      std::lround(verification_fraction * static_cast<double>(sessions.size())));
  if (verification_fraction > 0 && verify == 0 && sessions.size() >= 2) verify = 1;
  training.clear();
  verification.clear();
  for (std::size_t i = 0; i < order.size(); ++i)
    (i < verify ? verification : training).push_back(sessions[order[i]]);
  auto by_name = [](const Session& a, const Session& b) { return a.name < b.name; };
  std::sort(training.begin(), training.end(), by_name);
  std::sort(verification.begin(), verification.end(), by_name);
}

}  // namespace handseg

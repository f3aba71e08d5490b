// handseg.Model, load_model, Segmenter and the features of a frame's pixels.

#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/segment/hand_tracker.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg::python {
namespace {

std::optional<cv::Rect> roi_of(const std::optional<std::tuple<int, int, int, int>>& roi) {
  if (!roi) return std::nullopt;
  const auto [x, y, w, h] = *roi;
  return cv::Rect(x, y, w, h);
}

// The Segmenter with a pool of workspaces, so that calls from several Python threads (the GIL
// released) each get their own buffers and one thread's calls reuse them frame after frame.
// A HandTracker holds one stream's state: calls from several Python threads (the GIL released
// while it segments) take turns instead of racing on it.
struct PyHandTracker {
  PyHandTracker(std::shared_ptr<const Segmenter> segmenter, HandTrackerOptions options)
      : tracker(std::move(segmenter), options) {}
  HandTracker tracker;
  std::mutex mutex;
};

class PySegmenter {
 public:
  PySegmenter(Model model, int threads)
      : segmenter_(std::make_shared<const Segmenter>(std::move(model), threads)) {}

  const Segmenter& segmenter() const { return *segmenter_; }
  std::shared_ptr<const Segmenter> shared() const { return segmenter_; }

  template <class F>
  cv::Mat with_workspace(F&& f) {
    std::unique_ptr<Segmenter::Workspace> w;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        w = std::move(free_.back());
        free_.pop_back();
      }
    }
    if (!w) w = std::make_unique<Segmenter::Workspace>();
    cv::Mat out;
    {
      py::gil_scoped_release release;
      out = f(*w);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(w));
    return out;
  }

 private:
  std::shared_ptr<const Segmenter> segmenter_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Segmenter::Workspace>> free_;
};

using Roi = std::optional<std::tuple<int, int, int, int>>;

// The frame a call segments. Its depth is read more than once (the depth probes' table is sized
// from its largest value, then indexed by its values), so depth viewed in the caller's numpy
// array, which another Python thread may rewrite meanwhile, is copied first (0.6 MB at 640x480);
// color is read once per pixel and needs no copy.
Frame frame_to_segment(const PyFrame& f, const Segmenter& segmenter) {
  if (segmenter.model().uses_depth() && !f.frame.intrinsics.has_focal_length())
    throw Error(
        "frame: the camera's focal length is unknown, and the model's depth features need it: give "
        "handseg.Frame(color, depth, fx=...) the color camera's focal length in pixels");
  Frame frame = f.frame;
  if (!f.depth_owner.is_none()) frame.depth = f.frame.depth.clone();
  return frame;
}

// One call of the Segmenter on a workspace of the pool, as a numpy array.
py::array segment_to_numpy(PySegmenter& s, const PyFrame& f, const SegmentRequest& request) {
  const Frame frame = frame_to_segment(f, s.segmenter());
  return to_numpy(s.with_workspace(
      [&](Segmenter::Workspace& w) { return s.segmenter().segment(frame, w, request); }));
}

// A model file's path or an installed model's name; nothing: the default model.
Model load_named_model(const std::optional<std::string>& path) {
  if (!path) return load_default_model();
  return load_model(is_installed_model_name(*path) ? installed_model_path(*path)
                                                   : std::filesystem::path(*path));
}

// What Python code passes where a model is meant: a Model, a path (str or os.PathLike) or an
// installed model's name, or None for the default model.
Model model_argument(const py::object& model) {
  if (model.is_none()) return load_default_model();
  if (py::isinstance<Model>(model)) return model.cast<Model>();
  const py::object path_like = py::module_::import("os").attr("PathLike");
  if (py::isinstance<py::str>(model) || py::isinstance(model, path_like)) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(model));
    py::gil_scoped_release release;
    return load_named_model(path);
  }
  throw Error("model must be a handseg.Model, a model file's path or an installed model's name (" +
              [] {
                std::string names;
                for (const auto& n : installed_model_names())
                  names += (names.empty() ? "'" : ", '") + n + "'";
                return names;
              }() +
              "); got " + std::string(py::str(py::type::of(model).attr("__name__"))));
}

py::array_t<float> feature_values(
    const Model& model, const PyFrame& f,
    py::array_t<long long, py::array::c_style | py::array::forcecast> pixels) {
  if (pixels.ndim() != 2 || pixels.shape(1) != 2)
    throw Error("pixels must be an N x 2 array of (x, y) pixel coordinates");
  const HandFeatures set = model.features.hand_features();
  std::vector<Pixel> points;
  for (py::ssize_t i = 0; i < pixels.shape(0); ++i) {
    const long long x = pixels.at(i, 0), y = pixels.at(i, 1);  // checked before they narrow to int
    if (x < 0 || y < 0 || x >= f.frame.cols() || y >= f.frame.rows())
      throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                  std::to_string(f.frame.cols()) + "x" + std::to_string(f.frame.rows()) + " frame");
    points.emplace_back(static_cast<int>(x), static_cast<int>(y));
  }
  std::vector<float> values(model.selected.size() * points.size());
  {
    py::gil_scoped_release release;
    PreparedFrame prepared;
    set.prepare(f.frame, set.planes_needed(model.selected), prepared, 0, "frame");
    auto descriptors = set.descriptors(model.selected);
    if (model.uses_depth())
      descriptors = depth_probes_for_camera(descriptors, f.frame.intrinsics,
                                            model.features.reference_focal_px, "frame");
    HandFeatures::extract(prepared, descriptors, points, values.data(), points.size());
  }
  // Column-major from the library to the N x F rows numpy users expect.
  py::array_t<float> out(
      {static_cast<py::ssize_t>(points.size()), static_cast<py::ssize_t>(model.selected.size())});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t j = 0; j < model.selected.size(); ++j)
    for (std::size_t p = 0; p < points.size(); ++p)
      o(static_cast<py::ssize_t>(p), static_cast<py::ssize_t>(j)) = values[j * points.size() + p];
  return out;
}

}  // namespace

void bind_models(py::module_& m) {
  py::class_<Model> model_class(
      m, "Model", "A trained model: its features, forest, chosen thresholds and importance.");
  model_class
      .def_property_readonly(
          "kind", [](const Model&) { return "hand"; },
          "'hand': a model of RGB-D frames (a handseg.TabularModel says 'tabular')")
      .def_property_readonly(
          "threshold",
          [](const Model& model) -> py::object {
            return model.skin_threshold ? py::object(py::int_(*model.skin_threshold))
                                        : py::object(py::none());
          },
          "the chosen threshold: votes > threshold is skin (None when not chosen)")
      .def_property_readonly(
          "filtered_threshold",
          [](const Model& model) -> py::object {
            return model.filtered_skin_threshold
                       ? py::object(py::int_(*model.filtered_skin_threshold))
                       : py::object(py::none());
          },
          "the chosen threshold after the post-filter (None when not chosen)")
      .def_property_readonly("uses_depth", &Model::uses_depth)
      .def_property_readonly(
          "has_no_depth_forest", [](const Model& model) { return model.no_depth.has_value(); },
          "whether a color-and-texture forest votes on the pixels without valid depth")
      .def_property_readonly(
          "color_constancy",
          [](const Model& model) -> py::object {
            return model.features.color_constancy
                       ? py::object(py::float_(model.features.color_constancy->p))
                       : py::object(py::none());
          },
          "the norm p of the shades-of-gray balance applied to each frame's colors before its "
          "features (None when the colors are used as they are)")
      .def_property_readonly(
          "color_smoothing", [](const Model& model) { return model.features.color_smoothing_px; },
          "the sigma (pixels) of the Gaussian that smooths each frame's colors before its "
          "features (0 when they are not smoothed)")
      .def_property_readonly(
          "depth_registration",
          [](const Model& model) -> py::object {
            const auto& r = model.features.depth_registration;
            if (!r) return py::none();
            return py::make_tuple(r->min_dx, r->max_dx, r->min_dy, r->max_dy);
          },
          "(min_dx, max_dx, min_dy, max_dy): how far the training frames' depth lay right of and "
          "below their color, in pixels at the reference focal length; a frame's depth further "
          "off is moved back before it is segmented (None: each frame's depth as it comes)")
      .def_property_readonly(
          "feature_names",
          [](const Model& model) {
            std::vector<std::string> names;
            for (auto i : model.selected) names.push_back(model.features.name(i));
            return names;
          },
          "the name of each forest column, in order")
      .def("feature_values", &feature_values, py::arg("frame"), py::arg("pixels"),
           "the values of the forest's columns at pixels (N x 2 of x, y): N x F float32");
  bind_model_file(model_class, [](const std::string& bytes, const char* what) {
    return deserialize_model(bytes, what);
  });

  m.def(
      "load_model",
      [](std::optional<std::string> path) -> py::object {
        // A file's kind is in its first bytes; the loading itself runs without the GIL.
        if (path && !is_installed_model_name(*path) &&
            model_file_kind(*path) == ModelKind::Tabular) {
          TabularModel tabular = [&] {
            py::gil_scoped_release release;
            return load_tabular_model(*path);
          }();
          return py::cast(std::move(tabular));
        }
        Model model = [&] {
          py::gil_scoped_release release;
          return load_named_model(path);
        }();
        return py::cast(std::move(model));
      },
      py::arg("path") = py::none(),
      "loads a model file (a handseg.Model, or a handseg.TabularModel for a forest trained on a "
      "table), or an installed model by name ('default', 'realtime'); without one, the default "
      "model");
  m.def("installed_model_names", &installed_model_names,
        "the names load_model() takes besides files");
  m.def(
      "default_model_path", []() { return default_model_path().string(); },
      "where the default model is (HANDSEG_DEFAULT_MODEL, the installed one, the source tree's)");

  py::class_<PySegmenter>(m, "Segmenter", R"doc(
Segments frames with a model. Segmenter(model=None, threads=0): model is a handseg.Model, a model
file's path or an installed model's name ('default', 'realtime'); without one, the default model;
threads=0 uses every core. Calls release the GIL and may come from several threads.)doc")
      .def(py::init([](const py::object& model, int threads) {
             return std::make_unique<PySegmenter>(model_argument(model), threads);
           }),
           py::arg("model") = py::none(), py::arg("threads") = 0)
      .def(
          "warm_up",
          [](PySegmenter& s, int width, int height) {
            s.with_workspace([&](Segmenter::Workspace& w) {
              s.segmenter().warm_up(w, cv::Size(width, height));
              return cv::Mat();
            });
          },
          py::arg("width"), py::arg("height"),
          "does the one-off work of a first frame of that size now (about three frames' time), so "
          "the first real one is fast")
      .def_property_readonly("trees", [](const PySegmenter& s) { return s.segmenter().trees(); })
      .def_property_readonly("model", [](const PySegmenter& s) { return s.segmenter().model(); })
      .def(
          "registration_shift",
          [](PySegmenter& s, const PyFrame& f) {
            const cv::Point shift =
                s.segmenter().registration_shift(frame_to_segment(f, s.segmenter()));
            return py::make_tuple(shift.x, shift.y);
          },
          py::arg("frame"),
          "(dx, dy): the pixels segmenting the frame moves its depth by, right and down, to bring "
          "it back into the model's depth registration ((0, 0) when it lies within it, when its "
          "offset cannot be told, or for a model without one)")
      .def(
          "votes",
          [](PySegmenter& s, const PyFrame& f, const Roi& roi, double anchor, double min_hand) {
            SegmentRequest request(SegmentOutput::votes, roi_of(roi));
            request.no_depth_anchor_cm2 = anchor;
            request.min_hand_cm2 = min_hand;
            return segment_to_numpy(s, f, request);
          },
          py::arg("frame"), py::arg("roi") = py::none(),
          py::arg("no_depth_anchor_cm2") = kNoDepthAnchorCm2, py::arg("min_hand_cm2") = kMinHandCm2,
          "votes per pixel (H x W uint8, 0..trees); roi=(x, y, w, h) segments only that "
          "rectangle; a no-depth forest's votes count where they join no_depth_anchor_cm2 of "
          "hand with depth (0: every vote); a model that reads depth keeps, at every threshold, "
          "only the regions whose pixels with depth cover min_hand_cm2 (0: every region)")
      .def(
          "mask",
          [](PySegmenter& s, const PyFrame& f, std::optional<int> threshold, const Roi& roi,
             bool exact, double anchor, double exit_risk, double min_hand) {
            SegmentRequest request(SegmentOutput::mask, roi_of(roi));
            request.threshold = threshold;
            request.exact = exact;
            request.no_depth_anchor_cm2 = anchor;
            request.coarse.exit_risk = exit_risk;
            request.min_hand_cm2 = min_hand;
            return segment_to_numpy(s, f, request);
          },
          py::arg("frame"), py::arg("threshold") = py::none(), py::arg("roi") = py::none(),
          py::arg("exact") = false, py::arg("no_depth_anchor_cm2") = kNoDepthAnchorCm2,
          py::arg("exit_risk") = CoarseToFine().exit_risk, py::arg("min_hand_cm2") = kMinHandCm2,
          "255 where the hand is, else 0 (H x W uint8), at threshold (default: the model's chosen "
          "one); by the coarse-to-fine path, each pixel's trees stopping once the chance that "
          "the rest change its side is below exit_risk (0: exactly settled), or with exact=True "
          "the mask of votes > threshold exactly")
      .def(
          "probabilities",
          [](PySegmenter& s, const PyFrame& f, const Roi& roi, double anchor, double min_hand) {
            SegmentRequest request(SegmentOutput::probability, roi_of(roi));
            request.no_depth_anchor_cm2 = anchor;
            request.min_hand_cm2 = min_hand;
            return segment_to_numpy(s, f, request);
          },
          py::arg("frame"), py::arg("roi") = py::none(),
          py::arg("no_depth_anchor_cm2") = kNoDepthAnchorCm2, py::arg("min_hand_cm2") = kMinHandCm2,
          "votes / trees (H x W float32)")
      .def(
          "filtered",
          [](PySegmenter& s, const PyFrame& f,
             py::array_t<std::uint8_t, py::array::c_style> votes) {
            if (votes.ndim() != 2 || votes.shape(0) != f.frame.rows() ||
                votes.shape(1) != f.frame.cols())
              throw Error("votes must be the frame's H x W uint8 votes");
            const cv::Mat v(f.frame.rows(), f.frame.cols(), CV_8U,
                            const_cast<std::uint8_t*>(votes.data()));
            double most = 0;
            cv::minMaxLoc(v, nullptr, &most);
            if (most > s.segmenter().trees())
              throw Error("votes reach " + std::to_string(static_cast<int>(most)) +
                          ", more than the model's " + std::to_string(s.segmenter().trees()) +
                          " trees: they are not this segmenter's votes");
            return to_numpy(s.with_workspace([&](Segmenter::Workspace& w) {
              return s.segmenter().post_filtered(f.frame, w, v);
            }));
          },
          py::arg("frame"), py::arg("votes"),
          "the post-filtered votes (§4.4; compare with model.filtered_threshold)");

  py::class_<PyHandTracker>(m, "HandTracker", R"doc(
Segments a stream of frames as `handseg live` and the ROS node do: each frame inside the RoI of
the previous frame's confident hand (§3.4); the whole frame every full_every frames, when no
confident hand was found, and after lost_after frames whose RoI held none. One per stream.

HandTracker(segmenter, threshold=None, post_filter=False, track_roi=True, full_every=15, votes=True,
            lost_after=1, min_hand_cm2=15.0, exact=False, no_depth_anchor_cm2=15.0)
track(frame) -> dict(votes, mask, area, hand, hand_cm2, confident, valid_depth, depth_missing):
area is (x, y, w, h) of what was segmented or None (the whole frame); hand is the (x, y, w, h)
RoI of the hand found, or None; hand_cm2 its region's area at its depth, confident whether that
is at least min_hand_cm2 (a region whose pixels with depth cover less is not marked at all,
Segmenter.votes); valid_depth the share of the area with depth, depth_missing whether
that is under a half (too close to the camera, sunlight: a depth model sees no hand there).
With votes=False, votes is None and the mask is found coarse to fine (faster; Segmenter.mask), or
with exact=True by every pixel's early exit (the mask of the votes).)doc")
      .def(py::init([](const PySegmenter& s, std::optional<int> threshold, bool post_filter,
                       bool track_roi, int full_every, bool votes, int lost_after,
                       double min_hand_cm2, bool exact, double anchor, double exit_risk) {
             HandTrackerOptions o;
             o.threshold = threshold;
             o.post_filter = post_filter;
             o.track_roi = track_roi;
             o.full_every = full_every;
             o.votes = votes;
             o.lost_after = lost_after;
             o.min_hand_cm2 = min_hand_cm2;
             o.exact = exact;
             o.no_depth_anchor_cm2 = anchor;
             o.exit_risk = exit_risk;
             return std::make_unique<PyHandTracker>(s.shared(), o);
           }),
           py::arg("segmenter"), py::arg("threshold") = py::none(), py::arg("post_filter") = false,
           py::arg("track_roi") = true, py::arg("full_every") = 15, py::arg("votes") = true,
           py::arg("lost_after") = 1, py::arg("min_hand_cm2") = 15.0, py::arg("exact") = false,
           py::arg("no_depth_anchor_cm2") = kNoDepthAnchorCm2,
           py::arg("exit_risk") = CoarseToFine().exit_risk)
      .def_property_readonly("threshold", [](PyHandTracker& t) { return t.tracker.threshold(); })
      .def(
          "warm_up",
          [](PyHandTracker& t, int width, int height) {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> lock(t.mutex);
            t.tracker.warm_up(cv::Size(width, height));
          },
          py::arg("width"), py::arg("height"),
          "does the one-off work of the stream's first frame of that size now, so that it is as "
          "fast as the next")
      .def(
          "reset",
          [](PyHandTracker& t) {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> lock(t.mutex);
            t.tracker.reset();
          },
          "forget the previous frame: the next is segmented whole")
      .def(
          "track",
          [](PyHandTracker& t, const PyFrame& f) {
            TrackedFrame r;
            const Frame frame = frame_to_segment(f, t.tracker.segmenter());
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(
                  t.mutex);  // one stream: calls from two threads take turns
              r = t.tracker.track(frame);
            }
            auto rect = [](const cv::Rect& x) {
              return py::make_tuple(x.x, x.y, x.width, x.height);
            };
            py::dict out;
            out["votes"] = r.votes.empty() ? py::object(py::none()) : py::object(to_numpy(r.votes));
            out["mask"] = to_numpy(r.mask);
            out["area"] = r.area ? py::object(rect(*r.area)) : py::object(py::none());
            out["hand"] = r.hand ? py::object(rect(r.hand->rect)) : py::object(py::none());
            out["hand_cm2"] = r.hand_cm2;
            out["confident"] = r.confident;
            out["valid_depth"] = r.valid_depth;
            out["depth_missing"] = r.depth_missing;
            return out;
          },
          py::arg("frame"));
}

}  // namespace handseg::python

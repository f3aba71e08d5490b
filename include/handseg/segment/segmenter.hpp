#pragma once
// Segmenter: frame (optionally with a RoI) -> votes map (CV_8U, 0..T) -> mask, with the optional
// post-filter (§3.3, §4, §4.4). const and thread-safe; pass a Workspace to reuse buffers. The
// engine is compiled in the library (src/segment/segmenter_engine.hpp, segmenter.cpp).

#include <opencv2/core.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "handseg/core/error.hpp"
#include "handseg/core/frame.hpp"
#include "handseg/segment/post_filter_parameters.hpp"

namespace handseg {

struct Model;  // handseg/io/model.hpp: what a program that makes or reads models includes

/// What Segmenter::segment returns for the pixels of the request's area (0 outside it).
enum class SegmentOutput {
  mask,            // CV_8U: 255 where the hand is ([votes > threshold]), 0 elsewhere
  votes,           // CV_8U: the trees voting hand, 0..trees
  probability,     // CV_32F: votes / trees, in [0, 1]
  filtered_votes,  // CV_8U: the post-filtered votes (§4.4), the ceil of the filtered value
  filtered_mask,   // CV_8U: [post-filtered votes > threshold], 255 or 0
};

/// The mask's coarse-to-fine path (docs/performance.md): the forest votes on a grid of every
/// `step`-th pixel first; a block between four grid pixels that all lie at least `margin` of
/// the trees' votes on one side of the threshold takes that side, and only the pixels of the
/// other blocks are walked, each with early exit. A hand is a large smooth region, so most
/// blocks are decided by their corners. A block at the area's right or bottom edge is decided
/// by the corners it has; a depth model's pixel without depth that gets no votes (the model
/// has no no-depth forest) is, as a corner, sure of no hand.
struct CoarseToFine {
  int step = 8;         // grid spacing in pixels, 2..16
  double margin = 0.1;  // of the trees, in [0, 1]
  /// Every walk of the path leaves a pixel's trees once the chance that the trees left change
  /// its side is below this (EarlyExit, handseg/forest/early_exit.hpp), in [0, 0.5); 0: the
  /// exact early exit.
  double exit_risk = 0.01;
};

/// The hand with depth, in cm², a no-depth forest's votes must join by default
/// (SegmentRequest::no_depth_anchor_cm2), and what a given one must be: 0 or more, finite.
constexpr double kNoDepthAnchorCm2 = 15.0;
inline bool is_valid_no_depth_anchor(double cm2) {
  return cm2 >= 0 && std::isfinite(cm2);
}

/// The surface with depth, in cm², a region of hand needs by default (SegmentRequest::min_hand_cm2;
/// a given one is valid as is_valid_no_depth_anchor says). A hand seen from any side shows more:
/// the side of a typing hand, 0.5 m from a Kinect with a quarter of its pixels without depth,
/// about 20.
constexpr double kMinHandCm2 = 15.0;

/// One segmentation: which pixels, what to return, at which threshold, how exactly.
/// `{}` asks for the whole frame's mask; `{SegmentOutput::votes, roi}` for a RoI's votes; the
/// other fields are set by name.
struct SegmentRequest {
  SegmentRequest(SegmentOutput output_ = SegmentOutput::mask,
                 std::optional<cv::Rect> roi_ = std::nullopt)
      : output(output_), roi(roi_) {}

  /// Chained setters of the fields below, for one-line requests.
  SegmentRequest& with_threshold(int t) {
    threshold = t;
    return *this;
  }
  SegmentRequest& exactly(bool yes = true) {
    exact = yes;
    return *this;
  }
  SegmentRequest& with_min_hand(double cm2) {
    min_hand_cm2 = cm2;
    return *this;
  }
  SegmentRequest& named(std::string what) {
    name = std::move(what);
    return *this;
  }

  SegmentOutput output;
  std::optional<cv::Rect>
      roi;  // only these pixels (clipped to the frame); the whole frame when empty
  /// The masks' threshold: skin where votes > threshold. Empty: the model's chosen one, the
  /// post-filter's for filtered_mask (an error when the model has none).
  std::optional<int> threshold;
  /// For SegmentOutput::mask: true walks every pixel (with exact early exit, the same mask as
  /// [votes > threshold]); false takes the coarse-to-fine path, which may differ on a few
  /// boundary pixels. Votes, probabilities and the post-filter's outputs are always exact.
  bool exact = false;
  CoarseToFine coarse;
  PostFilterParameters post_filter;  // for the filtered outputs
  /// For a model with a no-depth forest: its votes on pixels without valid depth count only in
  /// a region of hand that is connected to at least this many cm² of hand pixels with valid
  /// depth, so that the color-only forest extends a hand into the pixels its camera lost
  /// (fingers nearer than the minimum range) without marking skin-colored things elsewhere.
  /// Every output honours it (docs/model-format.md); 0 keeps every no-depth vote.
  double no_depth_anchor_cm2 = kNoDepthAnchorCm2;
  /// For a model that reads depth: a region of hand (8-connected, in the mask at the threshold;
  /// for votes, at every threshold) counts only when its pixels with valid depth cover at least
  /// this many cm², (z / fx)(z / fy) each, so that specks of skin color and noise far smaller
  /// than a hand are not marked. Every output honours it; 0 keeps every region (the votes of
  /// §3.3 as the forest gives them).
  double min_hand_cm2 = kMinHandCm2;
  /// For a model with a depth registration (docs/features.md): a frame whose depth lies further
  /// off its color than the model's training frames' did is segmented with its depth moved back
  /// into their range. false: the depth as it comes.
  bool correct_registration = true;
  std::string name = "frame";  // what errors call the frame
};

class Segmenter {
 public:
  /// Buffers one caller reuses from frame to frame, one per thread: the planes, the Gabor
  /// kernels' spectra, the depth features' probe table and the traversal's scratch. Opaque:
  /// only a Segmenter reads it. Movable, not copyable.
  class Workspace {
   public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;

   private:
    friend class Segmenter;
    struct State;
    std::unique_ptr<State> state_;
  };

  /// Checks the model (an error names what is wrong) and prepares its walks; `threads` for one
  /// frame (0: every core).
  /// Copies share the engine, which never changes after construction.
  explicit Segmenter(Model model, int threads = 0);

  /// A segmenter of the model file at `model_file` (load_model; models with extractors written
  /// outside the library are loaded with their catalog, handseg/io/model_file.hpp), or of an
  /// installed model by name: "default" or "realtime" (installed_model_path,
  /// docs/default-model.md). Errors name the file or the places looked at.
  static Segmenter from_file(const std::filesystem::path& model_file, int threads = 0);
  static Segmenter installed(const std::string& name = "default", int threads = 0);

  /// Segments the frame as the request asks (see SegmentRequest), reusing the workspace's
  /// buffers. Pixels with invalid depth get 0 votes when the model uses depth features
  /// (§3.3.1), or its no-depth forest's votes put on the main forest's scale when it has one
  /// (Model::no_depth); color-only models vote on every pixel. Depth probes are scaled to the
  /// frame's focal length (an error when the frame's intrinsics give none and the model reads
  /// depth).
  cv::Mat segment(const Frame& frame, Workspace& w, const SegmentRequest& request = {}) const;
  cv::Mat segment(const Frame& frame, const SegmentRequest& request = {}) const {
    Workspace w;
    return segment(frame, w, request);
  }

  /// The post-filtered votes (§4.4; the ceil of the filtered value, CV_8U) of `votes`, this
  /// frame's, over the RoI (0 outside), guided by the frame's CIELAB: the workspace's when it
  /// holds them (segment() with a filtered output prepares them), else computed into it.
  cv::Mat post_filtered(const Frame& frame, Workspace& w, const cv::Mat& votes,
                        const std::optional<cv::Rect>& roi = std::nullopt,
                        const PostFilterParameters& p = {}) const;

  /// The threshold a mask of this model applies: `given`, else the model's chosen one (the
  /// post-filter's when `filtered`); an error when there is none or `given` is outside 0..trees.
  int chosen_threshold(std::optional<int> given = std::nullopt, bool filtered = false) const;

  const Model& model() const;
  int trees() const;
  /// The shift, in pixels, that segmenting the frame applies to its depth: its depth moved back
  /// into the model's depth registration (docs/features.md); (0, 0) without one, when the depth
  /// lies within it or when its offset cannot be told. For telling a user that the camera's
  /// registration is off; segment() finds it by itself.
  cv::Point registration_shift(const Frame& frame) const;

  /// Votes of every pixel of the frame, or of the RoI only (0 outside). Pixels with invalid
  /// depth get 0 votes when the model uses depth features (§3.3.1), or its no-depth forest's
  /// votes put on the main forest's scale when it has one (Model::no_depth); color-only models
  /// vote on every pixel. Depth probes are scaled to the frame's focal length (an error when the
  /// frame's intrinsics do not give one and the model reads depth).
  [[deprecated("use segment(frame, {SegmentOutput::votes, roi})")]] cv::Mat votes(
      const Frame& frame, const std::optional<cv::Rect>& roi = std::nullopt) const {
    return segment(frame, {SegmentOutput::votes, roi});
  }

  [[deprecated(
      "use segment(frame, w, SegmentRequest(SegmentOutput::votes, roi).named(what))")]] cv::Mat
  votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt,
        const std::string& what = "frame") const;

  /// The votes of a default request (SegmentRequest's anchor and least hand) in two steps, for
  /// callers that time them or segment several areas of one frame:
  /// prepare() computes the planes the forest reads into `w` (over the whole frame, or only
  /// where the pixels of `roi` read them); prepared_votes() walks the forest on them (`frame`
  /// must be the one prepared, `roi` inside the prepared one).
  void prepare(const Frame& frame, Workspace& w, const std::string& what = "frame",
               const std::optional<cv::Rect>& roi = std::nullopt) const;
  cv::Mat prepared_votes(const Frame& frame, Workspace& w,
                         const std::optional<cv::Rect>& roi = std::nullopt) const;

  /// The mask [votes > threshold] (255 skin, 0 elsewhere) straight from the frame, with exact
  /// early exit: a pixel stops voting once no remaining tree can change its side. Identical to
  /// mask(votes(frame), threshold), faster. A negative threshold takes the model's chosen one.
  /// Pixels without depth of a model with a no-depth forest are walked in full.
  [[deprecated(
      "use segment(frame, w, SegmentRequest(SegmentOutput::mask, "
      "roi).with_threshold(t).exactly())")]] cv::Mat
  mask(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt,
       int threshold = -1, const std::string& what = "frame") const;

  /// Does the one-off work of a workspace's first frame of `size` (the Gabor kernels' spectra
  /// and transform plans, the traversal's buffers; about three times a frame's time) now, by
  /// segmenting a blank frame of that size, so that the first real frame is as fast as the next.
  void warm_up(Workspace& w, cv::Size size) const;

  /// The post-filtered votes (ceil of the filtered value, CV_8U), guided by the frame's CIELAB.
  [[deprecated(
      "use post_filtered(frame, w, votes, roi, p), or segment() with "
      "SegmentOutput::filtered_votes")]] cv::Mat
  filtered(const Frame& frame, const cv::Mat& votes,
           const std::optional<cv::Rect>& roi = std::nullopt,
           const PostFilterParameters& p = {}) const;

  /// The mask of [votes > threshold]: 255 skin, 0 elsewhere. A negative threshold takes the
  /// model's chosen one (an error when it has none).
  [[deprecated("use votes > chosen_threshold(), or segment() with SegmentOutput::mask")]] cv::Mat
  mask(const cv::Mat& votes, int threshold = -1, bool filtered = false) const;

 private:
  class Engine;  // src/segment/segmenter_engine.hpp
  static Workspace::State& state_of(Workspace& w);
  std::shared_ptr<const Engine> engine_;
};

}  // namespace handseg

#pragma once
// Segmenter: frame (optionally with a RoI) -> votes map (CV_8U, 0..T) -> mask, with the optional
// post-filter (§3.3, §4, §4.4). const and thread-safe; pass a Workspace to reuse buffers. The
// engine is compiled in the library (src/segment/segmenter.cpp).

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "handseg/core/error.hpp"
#include "handseg/features/depth_probe_table.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/model.hpp"
#include "handseg/segment/joint_bilateral_filter.hpp"

namespace handseg {

class Segmenter {
 public:
  /// Buffers one caller reuses from frame to frame (one per thread): the planes, the Gabor
  /// kernels' spectra, the depth features' probe table and the per-band scratch of the traversal.
  struct Workspace {
    PreparedFrame prepared;
    DepthProbeTable depth_probes;
    // A tile in more runs of neighbouring pixels than this reads its plane samples one by one.
    static constexpr std::size_t kMaxRuns = 8;
    struct Band {  // scratch of one band of rows
      std::vector<std::int32_t> columns;
      std::vector<std::uint32_t> active;
      std::vector<std::uint8_t> votes, skin;
      std::vector<float> tile;
      std::array<std::size_t, kMaxRuns + 2> runs;  // where each run of a tile starts, then its end
    };
    std::vector<Band> bands;
  };

  explicit Segmenter(Model model, int threads = 0);

  const Model& model() const { return model_; }
  int trees() const { return static_cast<int>(model_.forest.tree_count()); }

  /// Votes of every pixel of the frame, or of the RoI only (0 outside). Pixels with invalid
  /// depth get 0 votes when the model uses depth features (§3.3.1), or its no-depth forest's
  /// votes put on the main forest's scale when it has one (Model::no_depth); color-only models
  /// vote on every pixel. Depth probes are scaled to the frame's focal length (an error when the frame's
  /// intrinsics do not give one and the model reads depth).
  cv::Mat votes(const Frame& frame, const std::optional<cv::Rect>& roi = std::nullopt) const {
    Workspace w;
    return votes(frame, w, roi);
  }

  cv::Mat votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt,
                const std::string& what = "frame") const;

  /// votes() in two steps, for callers that time them or segment several areas of one frame:
  /// prepare() computes the planes the forest reads into `w` (over the whole frame, or only
  /// where the pixels of `roi` read them); prepared_votes() walks the forest on them (`frame`
  /// must be the one prepared, `roi` inside the prepared one).
  void prepare(const Frame& frame, Workspace& w, const std::string& what = "frame",
               const std::optional<cv::Rect>& roi = std::nullopt) const;
  cv::Mat prepared_votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt) const;

  /// The mask [votes > threshold] (255 skin, 0 elsewhere) straight from the frame, with exact
  /// early exit: a pixel stops voting once no remaining tree can change its side. Identical to
  /// mask(votes(frame), threshold), faster. A negative threshold takes the model's chosen one.
  /// Pixels without depth of a model with a no-depth forest are walked in full.
  cv::Mat mask(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi = std::nullopt,
               int threshold = -1, const std::string& what = "frame") const;

  /// Does the one-off work of a workspace's first frame of `size` (the Gabor kernels' spectra
  /// and transform plans, the traversal's buffers; about three times a frame's time) now, by
  /// segmenting a blank frame of that size, so that the first real frame is as fast as the next.
  void warm_up(Workspace& w, cv::Size size) const;

  /// The post-filtered votes (ceil of the filtered value, CV_8U), guided by the frame's CIELAB.
  cv::Mat filtered(const Frame& frame, const cv::Mat& votes, const std::optional<cv::Rect>& roi = std::nullopt,
                   const PostFilterParameters& p = {}) const;

  /// The mask of [votes > threshold]: 255 skin, 0 elsewhere. A negative threshold takes the
  /// model's chosen one (an error when it has none).
  cv::Mat mask(const cv::Mat& votes, int threshold = -1, bool filtered = false) const;

 private:
  int chosen_threshold(int threshold, bool filtered) const;

  // Votes (threshold < 0: out = votes) or the early-exit mask (out = 255 where skin) of the
  // area's pixels. Bands of rows run in parallel; within a row each tree walks every pixel
  // before the next tree, so its hot nodes stay in cache.
  void run(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi, const std::string& what,
           int threshold, cv::Mat& out) const;

  // One forest's walk over the pixels it votes on: the model's forest on the pixels with valid
  // depth (all pixels for a color-only model), or the no-depth forest on those without.
  struct Walk {
    bool no_depth = false;  // which forest: the model's or its no-depth forest
    std::vector<FeatureDescriptor> descriptors;
    // The forest columns some split reads (and column 0, which leaves read), by kind.
    std::vector<std::uint16_t> used_planes, used_depths;
    std::vector<FeatureDescriptor> depth_descriptors;  // of used_depths
    int margin = 0;  // the largest plane-sample offset
  };
  Walk make_walk(const std::vector<std::uint16_t>& selected, const Forest& forest, bool no_depth) const;
  const Forest& forest_of(const Walk& walk) const { return walk.no_depth ? model_.no_depth->forest : model_.forest; }

  // The depth features the forest reads, at the frame's camera.
  std::vector<FeatureDescriptor> depth_probes_at(const Frame& frame, const std::string& what) const;

  // Where the pixels of a RoI read planes: the RoI and its plane-sample neighbours.
  std::optional<cv::Rect> planes_area(const Frame& frame, const std::optional<cv::Rect>& roi) const;

  void traverse(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi, int threshold, cv::Mat& out,
                const std::string& what) const;
  void traverse_walk(const Walk& walk, const Frame& frame, Workspace& w, const cv::Rect& area, int threshold,
                     cv::Mat& out) const;

  Model model_;
  int threads_;
  HandFeatures features_;
  PlaneMask planes_;  // of both walks
  bool uses_depth_ = false;
  int margin_ = 0;    // of both walks
  Walk main_;
  std::optional<Walk> no_depth_;
  std::array<std::uint8_t, 256> no_depth_scale_{};  // the no-depth forest's votes on the main scale
};

}  // namespace handseg

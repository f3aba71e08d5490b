#pragma once
// The Segmenter's engine, private to the library: the model's walks (which planes and depth
// features each forest reads), the traversal over bands of rows, early exit, the coarse-to-fine
// mask and the post-filter; and the workspace's buffers (src/segment/segmenter.cpp).

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "features/depth_probe_table.hpp"
#include "segment/no_depth_anchor.hpp"
#include "handseg/features/feature_set.hpp"
#include "handseg/io/model.hpp"
#include "handseg/segment/segmenter.hpp"

namespace handseg {

/// What a workspace holds: the planes, the Gabor kernels' spectra, the depth features' probe
/// table and the per-band scratch of the traversal.
struct Segmenter::Workspace::State {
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
  // The coarse-to-fine path's grid sides and the pixels it walks.
  cv::Mat above_low, above_high, refine;
  // The pixels without depth the no-depth forest walks on an anchored exact path.
  cv::Mat no_depth_candidates;
  // The votes' regions kept by their surface with depth (no_depth_anchor.hpp).
  detail::RegionScratch regions;
  // The frame with its depth moved back into the model's registration (registered()), and the
  // depth it was made from.
  Frame registered;
  const void* registered_from = nullptr;
  cv::Point applied_shift;  // what registered() moved that depth by
  DepthOffsetScratch registration;
};

class Segmenter::Engine {
 public:
  using State = Segmenter::Workspace::State;

  Engine(Model model, int threads);

  const Model& model() const { return model_; }
  int trees() const { return static_cast<int>(model_.forest.tree_count()); }

  cv::Mat segment(const Frame& frame, State& w, const SegmentRequest& request) const;
  cv::Mat post_filtered(const Frame& frame, State& w, const cv::Mat& votes,
                        const std::optional<cv::Rect>& roi, const PostFilterParameters& p) const;
  int chosen_threshold(std::optional<int> given, bool filtered) const;
  void prepare(const Frame& frame, State& w, const std::string& what,
               const std::optional<cv::Rect>& roi) const;
  cv::Mat prepared_votes(const Frame& frame, State& w, const std::optional<cv::Rect>& roi) const;
  /// The frame as the model reads it: `frame` itself, or, when the model has a depth
  /// registration and the frame's depth lies further off its color, a copy in `w` with the depth
  /// moved back into it (features/depth_registration.hpp). `reuse`: the copy last made from the
  /// same depth, as prepare() left it for prepared_votes().
  const Frame& registered(const Frame& frame, State& w, bool reuse = false) const;
  void warm_up(State& w, cv::Size size) const;

 private:
  // Which pixels of the area a walk visits: every `step`-th row and column from the area's
  // corner, and of those only where `only` (a frame-sized CV_8U) is non-zero when given.
  struct Selection {
    Selection(int step_ = 1, const cv::Mat* only_ = nullptr) : step(step_), only(only_) {}
    int step;
    const cv::Mat* only;
  };

  // The coarse-to-fine mask (CoarseToFine) of the area into `out` (planes prepared).
  void coarse_to_fine(const Frame& frame, State& w, const cv::Rect& area, int threshold,
                      double anchor_cm2, const CoarseToFine& c, cv::Mat& out) const;
  // The early-exit rules of a request (by threshold): exact, or the coarse-to-fine path's.
  const std::vector<EarlyExit>& exits_of(const CoarseToFine* coarse,
                                         std::vector<EarlyExit>& made) const;

  // One forest's walk over the pixels it votes on: the model's forest on the pixels with valid
  // depth (all pixels for a color-only model), or the no-depth forest on those without.
  struct Walk {
    bool no_depth = false;  // which forest: the model's or its no-depth forest
    std::vector<FeatureDescriptor> descriptors;
    // The forest columns some split reads (and column 0, which leaves read), by kind.
    std::vector<std::uint16_t> used_planes, used_depths;
    std::vector<FeatureDescriptor> depth_descriptors;  // of used_depths
    int margin = 0;                                    // the largest plane-sample offset
  };
  Walk make_walk(const std::vector<std::uint16_t>& selected, const Forest& forest,
                 bool no_depth) const;
  const Forest& forest_of(const Walk& walk) const {
    return walk.no_depth ? model_.no_depth->forest : model_.forest;
  }

  // The depth features the forest reads, at the frame's camera.
  std::vector<FeatureDescriptor> depth_probes_at(const Frame& frame, const std::string& what) const;

  // Where the pixels of a RoI read planes: the RoI and its neighbours up to `reach` pixels away
  // (the plane samples' margin when -1).
  std::optional<cv::Rect> planes_area(const Frame& frame, const std::optional<cv::Rect>& roi,
                                      int reach = -1) const;

  // The rule the mask's and the votes' regions are kept by within an area (no_depth_anchor.hpp):
  // a no-depth forest's pixels need `anchor_cm2` (SegmentRequest::no_depth_anchor_cm2), every
  // region of a model that reads depth `min_hand_cm2` (SegmentRequest::min_hand_cm2); none when
  // neither applies.
  std::optional<detail::AnchorCamera> region_rule(const Frame& frame, double anchor_cm2,
                                                  double min_hand_cm2) const;
  void keep_regions(const std::optional<detail::AnchorCamera>& rule, const Frame& frame,
                    const cv::Rect& area, bool votes, State& w, cv::Mat& out) const;

  // `anchor_cm2` > 0: the no-depth forest walks only the pixels anchoring can keep (on the
  // coarse-to-fine path: of those its grid left undecided); the surface with depth a region's
  // pixels without depth need (region_rule).
  void traverse(const Frame& frame, State& w, const std::optional<cv::Rect>& roi, int threshold,
                double anchor_cm2, cv::Mat& out, const std::string& what,
                const CoarseToFine* coarse = nullptr) const;
  void traverse_walk(const Walk& walk, const Frame& frame, State& w, const cv::Rect& area,
                     int threshold, cv::Mat& out, const Selection& select = {},
                     const std::vector<EarlyExit>* exits = nullptr) const;

  Model model_;
  int threads_;
  HandFeatures features_;
  PlaneMask planes_;  // of both walks
  // The Gabor planes of planes_ that the coarse-to-fine mask computes only where its walks read
  // them; none where a walk reads one away from its pixel or the model has its own extractors.
  PlaneMask sparse_gabor_;
  bool uses_depth_ = false;
  int margin_ = 0;  // of both walks
  Walk main_;
  std::optional<Walk> no_depth_;
  std::array<std::uint8_t, 256> no_depth_scale_{};  // the no-depth forest's votes on the main scale
  std::array<std::uint8_t, 256> no_depth_threshold_{};  // its threshold for each main one
  // By threshold: the exact early exit, and the coarse-to-fine path's at its default risk.
  std::vector<EarlyExit> exact_exits_, default_exits_;
};

}  // namespace handseg

// The Segmenter's engine: plane preparation, the traversal of the forest over bands of rows,
// early exit and the post-filter (§3.3, §4, §4.4). Compiled with the library's own flags, so a
// program built without optimisation segments as fast as an optimised one.

#include "handseg/segment/segmenter.hpp"

#include "segment/segmenter_engine.hpp"
#include "segment/no_depth_anchor.hpp"
#include "handseg/segment/joint_bilateral_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "handseg/core/parallel.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/io/model_file.hpp"

namespace handseg {

Segmenter::Engine::Engine(Model model, int threads)
    : model_(std::move(model)), threads_(threads), features_(model_.features.hand_features()) {
  check_model(model_, "segmenter");
  uses_depth_ = model_.uses_depth();
  main_ = make_walk(model_.selected, model_.forest, false);
  planes_ = features_.planes_needed(model_.selected);
  margin_ = main_.margin;
  if (model_.no_depth) {
    const NoDepthForest& n = *model_.no_depth;
    const int trees = static_cast<int>(model_.forest.tree_count());
    no_depth_ = make_walk(n.selected, n.forest, true);
    planes_ |= features_.planes_needed(n.selected);
    margin_ = std::max(margin_, no_depth_->margin);
    for (int v = 0; v <= trees; ++v)
      no_depth_scale_[static_cast<std::size_t>(v)] =
          no_depth_votes_on_main_scale(v, n.skin_threshold, *model_.skin_threshold, trees);
    // The scale is monotone, so [scaled votes > t] is [votes > c] for one c: the no-depth
    // forest's own threshold, at which its mask walk exits early.
    for (int t = 0; t <= trees; ++t) {
      int c = 0;
      while (c < trees && no_depth_scale_[static_cast<std::size_t>(c + 1)] <= t) ++c;
      no_depth_threshold_[static_cast<std::size_t>(t)] = static_cast<std::uint8_t>(c);
    }
  }
  // The coarse-to-fine mask computes the Gabor planes only where its walks read them (the grid,
  // then the undecided pixels), which needs every Gabor feature read at its pixel and no
  // extractor of the model's own (which could read the planes anywhere).
  bool in_place = (planes_ >> plane::count).none();
  for (const Walk* walk : {&main_, no_depth_ ? &*no_depth_ : nullptr})
    if (walk)
      for (const FeatureDescriptor& d : walk->descriptors)
        if (d.kind == FeatureDescriptor::Kind::PlaneSample && d.plane >= plane::gabor &&
            d.plane < plane::count && (d.dx != 0 || d.dy != 0))
          in_place = false;
  if (in_place)
    for (std::uint16_t p = plane::gabor; p < plane::count; ++p)
      if (planes_[p]) sparse_gabor_.set(p);
  exact_exits_ = EarlyExit::for_every_threshold(trees(), 0.0);
  default_exits_ = EarlyExit::for_every_threshold(trees(), CoarseToFine().exit_risk);
  // The traversal reads a plane sample's neighbours outside the frame from the planes' border.
  if (margin_ > kPlaneBorder)
    detail::fail("segmenter: a plane sample ", margin_, " pixels away; the planes' border holds ",
                 kPlaneBorder);
}

Segmenter::Engine::Walk Segmenter::Engine::make_walk(const std::vector<std::uint16_t>& selected,
                                                     const Forest& forest, bool no_depth) const {
  Walk walk;
  walk.no_depth = no_depth;
  walk.descriptors = features_.descriptors(selected);
  for (const FeatureDescriptor& d : walk.descriptors)
    if (d.kind == FeatureDescriptor::Kind::PlaneSample)
      walk.margin = std::max({walk.margin, std::abs(int{d.dx}), std::abs(int{d.dy})});
  std::vector<bool> used(walk.descriptors.size(), false);
  if (!used.empty()) used[0] = true;  // leaves test column 0 against -inf
  for (const Tree& tree : forest.trees())
    for (const TreeNode& node : tree.nodes)
      if (!node.is_leaf() && node.feature < used.size()) used[node.feature] = true;
  for (std::size_t f = 0; f < used.size(); ++f) {
    if (!used[f]) continue;
    if (walk.descriptors[f].kind == FeatureDescriptor::Kind::PlaneSample) {
      walk.used_planes.push_back(static_cast<std::uint16_t>(f));
    } else {
      walk.used_depths.push_back(static_cast<std::uint16_t>(f));
      walk.depth_descriptors.push_back(walk.descriptors[f]);
    }
  }
  return walk;
}

cv::Mat Segmenter::Engine::segment(const Frame& frame, State& w,
                                   const SegmentRequest& request) const {
  const SegmentOutput output = request.output;
  const bool filtering =
      output == SegmentOutput::filtered_votes || output == SegmentOutput::filtered_mask;
  const bool masking = output == SegmentOutput::mask || output == SegmentOutput::filtered_mask;
  const int threshold = masking ? chosen_threshold(request.threshold, filtering) : -1;
  const bool coarse = output == SegmentOutput::mask && !request.exact;
  if (coarse) {
    const CoarseToFine& c = request.coarse;
    if (c.step < 2 || c.step > 16)
      detail::fail("segmenter: the coarse-to-fine grid step is ", c.step,
                   "; give 2..16, or an exact request");
    if (!(c.margin >= 0 && c.margin <= 1))
      detail::fail("segmenter: the coarse-to-fine margin is ", c.margin,
                   "; give a fraction of the trees in [0, 1]");
    if (!(c.exit_risk >= 0 && c.exit_risk < 0.5))
      detail::fail("segmenter: the coarse-to-fine early exit's risk is ", c.exit_risk,
                   "; give 0 (exact) or more, below 0.5");
  }
  if (!is_valid_no_depth_anchor(request.no_depth_anchor_cm2))
    detail::fail("segmenter: the no-depth anchor is ", request.no_depth_anchor_cm2,
                 " cm2; give 0 or more");
  if (!is_valid_no_depth_anchor(request.min_hand_cm2))
    detail::fail("segmenter: the least hand is ", request.min_hand_cm2,
                 " cm2; give 0 (every region) or more");
  if (request.roi && area_to_prepare(frame, request.roi).empty())
    return cv::Mat(frame.color.size(), output == SegmentOutput::probability ? CV_32F : CV_8U,
                   cv::Scalar(0));
  PlaneMask planes = planes_;
  if (coarse) planes &= ~sparse_gabor_;  // computed where the walks read them (coarse_to_fine)
  // The planes of a votes request whatever the output, so that a filtered request filters the
  // very votes a votes request gives (a plane computed over a larger area, as the Gabor DFT is,
  // can round differently); post_filtered() prepares the guide it lacks.
  features_.prepare(frame, planes, w.prepared, threads_, request.name,
                    planes_area(frame, request.roi));
  cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
  const int walk_threshold = output == SegmentOutput::mask ? threshold : -1;
  const auto rule = region_rule(frame, request.no_depth_anchor_cm2, request.min_hand_cm2);
  traverse(frame, w, request.roi, walk_threshold, rule ? rule->min_cm2 : 0.0, out, request.name,
           coarse ? &request.coarse : nullptr);
  keep_regions(rule, frame, area_to_prepare(frame, request.roi), output != SegmentOutput::mask, w,
               out);
  switch (output) {
    case SegmentOutput::mask:
    case SegmentOutput::votes:
      return out;
    case SegmentOutput::probability: {
      cv::Mat p;
      out.convertTo(p, CV_32F, 1.0 / trees());
      return p;
    }
    case SegmentOutput::filtered_votes:
    case SegmentOutput::filtered_mask: {
      // The filter smooths the anchored votes, so what it returns is post_filtered() of the
      // request's votes, and the filtered mask is [those > threshold].
      cv::Mat f = post_filtered(frame, w, out, request.roi, request.post_filter);
      if (output == SegmentOutput::filtered_votes) return f;
      return f > threshold;
    }
  }
  detail::fail("segmenter: unknown output ", static_cast<int>(output));
}

void Segmenter::Engine::prepare(const Frame& frame, State& w, const std::string& what,
                                const std::optional<cv::Rect>& roi) const {
  features_.prepare(frame, planes_, w.prepared, threads_, what, planes_area(frame, roi));
}

cv::Mat Segmenter::Engine::prepared_votes(const Frame& frame, State& w,
                                          const std::optional<cv::Rect>& roi) const {
  if (w.prepared.rows != frame.rows() || w.prepared.cols != frame.cols() ||
      w.prepared.depth.data != frame.depth.data)
    detail::fail(
        "segmenter: the workspace does not hold this frame's planes; call prepare() first");
  const cv::Rect needed =
      planes_area(frame, roi).value_or(cv::Rect(0, 0, frame.cols(), frame.rows()));
  if ((needed & w.prepared.area) != needed)
    detail::fail(
        "segmenter: the workspace holds the planes of a smaller area than the RoI; prepare() it");
  // Only prepare() makes planes (the workspace is opaque), but a workspace last prepared for
  // another request (the post-filter's guide alone) lacks some.
  for (const Walk* walk : {&main_, no_depth_ ? &*no_depth_ : nullptr}) {
    if (!walk) continue;
    for (const std::uint16_t f : walk->used_planes)
      if (!w.prepared.ready[walk->descriptors[f].plane])
        detail::fail("segmenter: plane ", walk->descriptors[f].plane,
                     " of the workspace was not prepared for this frame; prepare() it");
  }
  cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
  const auto rule = region_rule(frame, kNoDepthAnchorCm2, kMinHandCm2);
  traverse(frame, w, roi, -1, rule ? rule->min_cm2 : 0.0, out, "frame");
  keep_regions(rule, frame, area_to_prepare(frame, roi), true, w, out);
  return out;
}

std::optional<detail::AnchorCamera> Segmenter::Engine::region_rule(const Frame& frame,
                                                                   double anchor_cm2,
                                                                   double min_hand_cm2) const {
  if (!uses_depth_) return std::nullopt;  // a color-only model's frames may have no depth
  // A pixel without depth needs what every region needs, and a no-depth forest's the anchor too.
  const double without_depth = std::max(no_depth_ ? anchor_cm2 : 0.0, min_hand_cm2);
  if (without_depth <= 0) return std::nullopt;
  const Intrinsics& k = frame.intrinsics;  // known: the depth features read it
  return detail::AnchorCamera{k.fx, k.fy > 0 ? k.fy : k.fx, without_depth, min_hand_cm2};
}

void Segmenter::Engine::keep_regions(const std::optional<detail::AnchorCamera>& rule,
                                     const Frame& frame, const cv::Rect& area, bool votes, State& w,
                                     cv::Mat& out) const {
  if (!rule) return;
  if (votes)
    detail::anchor_no_depth_votes(out, frame.depth, *rule, area, &w.regions);
  else
    detail::anchor_no_depth_mask(out, frame.depth, *rule, area);
}

const Frame& Segmenter::Engine::registered(const Frame& frame, State& w, bool reuse) const {
  const std::optional<DepthRegistration>& r = model_.features.depth_registration;
  // A frame the engine refuses is left for it to name what is wrong.
  const bool readable = frame.color.type() == CV_8UC3 && frame.depth.type() == CV_16UC1 &&
                        !frame.color.empty() && frame.color.size() == frame.depth.size() &&
                        frame.intrinsics.has_focal_length();
  if (!r || !readable) return frame;
  if (reuse) return w.registered_from == frame.depth.data ? w.registered : frame;
  w.registered_from = nullptr;
  const cv::Point shift =
      handseg::registration_shift(frame, *r, model_.features.reference_focal_px, &w.registration);
  if (shift == cv::Point(0, 0)) return frame;
  w.registered = frame;
  w.registered.depth = shifted_depth(frame.depth, shift);
  w.registered_from = frame.depth.data;
  w.applied_shift = shift;
  return w.registered;
}

void Segmenter::Engine::warm_up(State& w, cv::Size size) const {
  if (size.width <= 0 || size.height <= 0)
    detail::fail("segmenter: warm-up for a ", size.width, "x", size.height,
                 " frame; give its positive size");
  Frame blank;
  blank.color = cv::Mat(size, CV_8UC3, cv::Scalar(128, 128, 128));
  blank.depth = cv::Mat(size, CV_16UC1, cv::Scalar(1000));
  blank.intrinsics = Intrinsics::with_focal_length(kReferenceFocalPx * size.width / 640.0);
  SegmentRequest request(SegmentOutput::votes);
  request.name = "warm-up frame";
  segment(blank, w, request);
}

cv::Mat Segmenter::Engine::post_filtered(const Frame& frame, State& w, const cv::Mat& votes,
                                         const std::optional<cv::Rect>& roi,
                                         const PostFilterParameters& p) const {
  if (votes.type() != CV_8UC1 || votes.size() != frame.color.size())
    detail::fail("segmenter: the votes to post-filter must be CV_8U of the frame's size");
  const cv::Rect area = area_to_prepare(frame, roi);
  if (area.empty()) return cv::Mat(frame.color.size(), CV_8U, cv::Scalar(0));
  const std::optional<cv::Rect> guide_area = planes_area(frame, roi, p.window / 2);
  const cv::Rect needed = guide_area.value_or(cv::Rect(0, 0, frame.cols(), frame.rows()));
  PreparedFrame& prepared = w.prepared;
  bool ready = prepared.rows == frame.rows() && prepared.cols == frame.cols() &&
               prepared.depth.data == frame.depth.data && (needed & prepared.area) == needed;
  for (std::uint16_t c = 0; c < 3; ++c) ready = ready && prepared.ready[plane::lab + c];
  if (!ready) {
    PlaneMask lab;
    for (std::uint16_t c = 0; c < 3; ++c) lab.set(plane::lab + c);
    features_.prepare(frame, lab, prepared, threads_, "frame", guide_area);
  }
  return joint_bilateral_filter(votes,
                                {prepared.planes[plane::lab], prepared.planes[plane::lab + 1],
                                 prepared.planes[plane::lab + 2]},
                                p, area, threads_);
}

int Segmenter::Engine::chosen_threshold(std::optional<int> given, bool filtered) const {
  if (given && (*given < 0 || *given > trees()))
    detail::fail("segmenter: threshold ", *given, " is outside 0..", trees(),
                 ", the votes of the model's trees");
  const std::optional<int> threshold = resolve_threshold(model_, given, filtered);
  if (!threshold)
    detail::fail("segmenter: the model has no chosen ", filtered ? "post-filter " : "",
                 "threshold; give one");
  return *threshold;
}

std::vector<FeatureDescriptor> Segmenter::Engine::depth_probes_at(const Frame& frame,
                                                                  const std::string& what) const {
  return depth_probes_for_camera(main_.depth_descriptors, frame.intrinsics,
                                 model_.features.reference_focal_px, what);
}

std::optional<cv::Rect> Segmenter::Engine::planes_area(const Frame& frame,
                                                       const std::optional<cv::Rect>& roi,
                                                       int reach) const {
  if (!roi) return std::nullopt;
  const cv::Rect r = area_to_prepare(frame, roi);  // within the frame first: no int overflow below
  if (r.empty()) return r;
  if (reach < 0) reach = margin_;
  return area_to_prepare(
      frame, cv::Rect(r.x - reach, r.y - reach, r.width + 2 * reach, r.height + 2 * reach));
}

void Segmenter::Engine::traverse(const Frame& frame, State& w, const std::optional<cv::Rect>& roi,
                                 int threshold, double anchor_cm2, cv::Mat& out,
                                 const std::string& what, const CoarseToFine* coarse) const {
  const cv::Rect area = area_to_prepare(frame, roi);
  if (area.empty()) return;
  DepthProbeTable& depth_probes = w.depth_probes;
  if (!main_.used_depths.empty())
    depth_probes.prepare(w.prepared, depth_probes_at(frame, what), area, threads_);
  if (coarse) {
    coarse_to_fine(frame, w, area, threshold, anchor_cm2, *coarse, out);
    return;
  }
  traverse_walk(main_, frame, w, area, threshold, out);
  if (!no_depth_) return;
  if (anchor_cm2 > 0) {  // the main forest's hand first: what cannot join it is not walked
    detail::anchorable_no_depth(frame.depth, out, area, w.no_depth_candidates);
    traverse_walk(*no_depth_, frame, w, area, threshold, out, {1, &w.no_depth_candidates});
  } else {
    traverse_walk(*no_depth_, frame, w, area, threshold, out);
  }
}

void Segmenter::Engine::coarse_to_fine(const Frame& frame, State& w, const cv::Rect& area,
                                       int threshold, double anchor_cm2, const CoarseToFine& c,
                                       cv::Mat& out) const {
  const int step = c.step;
  // Whether each grid pixel is sure of its side, in two early-exit walks: [votes > low] on the
  // grid, then [votes > high] on the grid pixels above `low`. A grid pixel is sure of no hand
  // at votes <= low, of the hand at votes > high, `margin` of the trees from the threshold.
  const int margin = static_cast<int>(std::lround(c.margin * trees()));
  const int low = std::max(0, threshold - margin), high = std::min(trees(), threshold + margin);
  cv::Mat& above_low = w.above_low;
  cv::Mat& above_high = w.above_high;
  cv::Mat& refine = w.refine;
  for (cv::Mat* m : {&above_low, &above_high, &refine}) {
    m->create(frame.color.size(), CV_8U);
    (*m)(area).setTo(0);
  }
  std::vector<EarlyExit> made;
  const std::vector<EarlyExit>* exits = &exits_of(&c, made);
  // The Gabor planes at the grid's pixels, and below at the undecided ones; or, where the
  // grid does not fold onto a fast transform, over the whole area.
  const GaborBank& gabor = features_.get<GaborBank>();
  const Frame colors{w.prepared.color, frame.depth, frame.intrinsics};
  bool gabor_undecided = false;
  if (sparse_gabor_.any()) {
    gabor_undecided = gabor.prepare_grid(colors, sparse_gabor_, w.prepared, threads_, area, step);
    if (!gabor_undecided) gabor.prepare(colors, sparse_gabor_, w.prepared, threads_, area);
  }
  const Selection grid(step);
  traverse_walk(main_, frame, w, area, low, above_low, grid, exits);
  if (no_depth_) traverse_walk(*no_depth_, frame, w, area, low, above_low, grid, exits);
  const Selection grid_above_low(step, &above_low);
  traverse_walk(main_, frame, w, area, high, above_high, grid_above_low, exits);
  if (no_depth_) traverse_walk(*no_depth_, frame, w, area, high, above_high, grid_above_low, exits);
  // -1 sure of no hand, 1 sure of the hand, 0 not sure. A pixel of a depth model without a
  // no-depth forest that has no depth is not voted on: it stays 0, as on the exact path, so as
  // a corner it is sure of no hand (the Kinect's invalid border and depth shadows then leave
  // no blocks undecided along them).
  const bool every_pixel_votes = !uses_depth_ || no_depth_;
  auto votes_here = [&](int x, int y) {
    return every_pixel_votes || is_valid_depth(frame.depth.at<std::uint16_t>(y, x));
  };
  auto side = [&](int x, int y) {
    if (!votes_here(x, y)) return -1;
    return above_high.at<std::uint8_t>(y, x) ? 1 : above_low.at<std::uint8_t>(y, x) ? 0 : -1;
  };
  // A block between four grid pixels sure of one side takes it; the other blocks' pixels are
  // marked in `refine` and walked. A block at the area's right or bottom edge, which has no far
  // corners there, is decided by the corners it has (as a block is, the pixels up to the edge
  // follow their nearest grid pixels). Block rows are filled in parallel, each writing its own.
  const int right = area.x + area.width, bottom = area.y + area.height;
  const int block_rows = (area.height + step - 1) / step;
  parallel_for(static_cast<std::size_t>(block_rows), threads_, [&](std::size_t b) {
    const int y0 = area.y + static_cast<int>(b) * step, y1 = y0 + step;
    for (int x0 = area.x; x0 < right; x0 += step) {
      const int x1 = x0 + step;
      const int corner = side(x0, y0);
      const bool has_right = x1 < right, has_bottom = y1 < bottom;
      int s = corner;
      if (s != 0 && ((has_right && side(x1, y0) != s) || (has_bottom && side(x0, y1) != s) ||
                     (has_right && has_bottom && side(x1, y1) != s)))
        s = 0;
      for (int y = y0; y < std::min(y1, bottom); ++y) {
        std::uint8_t* o = out.ptr<std::uint8_t>(y);
        std::uint8_t* r = refine.ptr<std::uint8_t>(y);
        for (int x = x0; x < std::min(x1, right); ++x) {
          if (!votes_here(x, y)) continue;
          const int known = (x == x0 && y == y0) ? corner : s;  // a grid pixel knows its own side
          if (known == 0) {
            r[x] = 1;
          } else {
            o[x] = known > 0 ? 255 : 0;
          }
        }
      }
    }
  });
  if (gabor_undecided)
    gabor.prepare_where(colors, sparse_gabor_, w.prepared, threads_, refine, area);
  traverse_walk(main_, frame, w, area, threshold, out, {1, &refine}, exits);
  if (!no_depth_) return;
  if (anchor_cm2 > 0) {
    // As on the exact path: a pixel without depth whose region without depth touches no hand
    // pixel with depth is anchored away whatever it votes, so only the others are walked.
    detail::anchorable_no_depth(frame.depth, out, area, w.no_depth_candidates);
    cv::Mat walked = w.no_depth_candidates(area);
    walked &= refine(area);
    traverse_walk(*no_depth_, frame, w, area, threshold, out, {1, &w.no_depth_candidates}, exits);
  } else {
    traverse_walk(*no_depth_, frame, w, area, threshold, out, {1, &refine}, exits);
  }
}

const std::vector<EarlyExit>& Segmenter::Engine::exits_of(const CoarseToFine* coarse,
                                                          std::vector<EarlyExit>& made) const {
  if (!coarse || coarse->exit_risk == 0.0) return exact_exits_;
  if (coarse->exit_risk == CoarseToFine().exit_risk) return default_exits_;
  made = EarlyExit::for_every_threshold(trees(), coarse->exit_risk);
  return made;
}

void Segmenter::Engine::traverse_walk(const Walk& walk, const Frame& frame, State& w,
                                      const cv::Rect& area, int threshold, cv::Mat& out,
                                      const Selection& select,
                                      const std::vector<EarlyExit>* exits) const {
  const PreparedFrame& prepared = w.prepared;
  const std::vector<EarlyExit>& rules = exits ? *exits : exact_exits_;
  const Forest& forest = forest_of(walk);
  // A mask walk of the no-depth forest exits early at the threshold its votes pass exactly where
  // their main-scale votes pass the main one.
  const int walk_threshold = walk.no_depth && threshold >= 0
                                 ? no_depth_threshold_[static_cast<std::size_t>(threshold)]
                                 : threshold;
  // Pre-decoded features: a plane sample is one load at a fixed offset from the pixel; the
  // planes' border (kPlaneBorder) holds the neighbours outside the frame.
  struct Decoded {
    std::uint16_t column;
    const float* plane;
    std::ptrdiff_t stride, offset;
  };
  std::vector<Decoded> planes;
  for (const std::uint16_t f : walk.used_planes) {
    const cv::Mat& plane = prepared.planes[walk.descriptors[f].plane];
    const auto stride = static_cast<std::ptrdiff_t>(plane.step1());
    planes.push_back(
        {f, plane.ptr<float>(0), stride, walk.descriptors[f].dy * stride + walk.descriptors[f].dx});
  }
  const DepthProbeTable& depth_probes = w.depth_probes;
  const std::size_t band_rows = 8;
  const std::size_t bands = (static_cast<std::size_t>(area.height) + band_rows - 1) / band_rows;
  if (w.bands.size() < bands) w.bands.resize(bands);
  parallel_for(bands, threads_, [&](std::size_t b) {
    State::Band& scratch = w.bands[b];
    for (std::size_t r = b * band_rows; r < std::min<std::size_t>((b + 1) * band_rows, area.height);
         ++r) {
      if (r % static_cast<std::size_t>(select.step) != 0) continue;
      const int y = area.y + static_cast<int>(r);
      std::vector<std::int32_t>& columns = scratch.columns;
      columns.clear();
      const std::uint16_t* depth = frame.depth.ptr<std::uint16_t>(y);
      const std::uint8_t* only = select.only ? select.only->ptr<std::uint8_t>(y) : nullptr;
      // The model's forest votes where depth is valid (everywhere for a color-only model), the
      // no-depth forest where it is not.
      for (int x = area.x; x < area.x + area.width; x += select.step)
        if ((!only || only[x]) && (walk.no_depth ? !is_valid_depth(depth[x])
                                                 : (!uses_depth_ || is_valid_depth(depth[x]))))
          columns.push_back(x);
      const std::size_t n = columns.size();
      if (n == 0) continue;
      scratch.votes.assign(n, 0);
      scratch.active.resize(n);
      scratch.skin.resize(n);
      const std::size_t F = walk.descriptors.size();
      std::uint8_t* o = out.ptr<std::uint8_t>(y);
      // Tiles of pixels: first every feature the forest uses into a small column-major table
      // (feature f of pixel i at tile[f * 64 + i]; 64 x 229 floats stay in the L2 cache beside
      // the trees' hot nodes), then the trees on it. Feature by feature, a plane sample of
      // neighbouring pixels is one contiguous copy, and depth features take SIMD gathers. The
      // features are computed up front, not lazily inside the walk: a pixel visits ~600 nodes
      // but has 229 features.
      constexpr unsigned tile_shift = 6;
      constexpr std::size_t tile = std::size_t{1} << tile_shift;
      scratch.tile.resize(tile * F);
      float* values = scratch.tile.data();
      for (std::size_t first = 0; first < n; first += tile) {
        const std::size_t k = std::min(tile, n - first);
        const std::int32_t* xs = columns.data() + first;
        // The tile's pixels as runs of neighbouring columns (invalid depths split them): a
        // run of a plane is one contiguous copy, unless the runs are too short to pay.
        std::size_t run_count = 0;
        for (std::size_t i = 0; i < k && run_count <= State::kMaxRuns; ++i)
          if (i == 0 || xs[i] != xs[i - 1] + 1) scratch.runs[run_count++] = i;
        const bool in_runs = run_count <= State::kMaxRuns;
        if (in_runs) scratch.runs[run_count] = k;
        for (const Decoded& p : planes) {
          float* column = values + std::size_t{p.column} * tile;
          const float* at = p.plane + y * p.stride + p.offset;
          if (in_runs) {
            for (std::size_t r = 0; r < run_count; ++r) {
              const std::size_t i = scratch.runs[r];
              std::copy_n(at + xs[i], scratch.runs[r + 1] - i, column + i);
            }
          } else {
            for (std::size_t i = 0; i < k; ++i) column[i] = at[xs[i]];
          }
        }
        if (!walk.used_depths.empty())
          depth_probes.values_of_row(xs, k, y, depth, walk.used_depths.data(), values, tile);
        if (walk_threshold < 0)
          forest.walk_all(values, 1, k, scratch.votes.data() + first, tile_shift);
        else
          forest.decide(k, rules[static_cast<std::size_t>(walk_threshold)],
                        scratch.skin.data() + first, scratch.votes.data() + first,
                        scratch.active.data() + first, values, 1, tile_shift);
      }
      if (walk.no_depth && threshold < 0) {
        for (std::size_t i = 0; i < n; ++i) o[columns[i]] = no_depth_scale_[scratch.votes[i]];
      } else if (threshold < 0) {
        for (std::size_t i = 0; i < n; ++i) o[columns[i]] = scratch.votes[i];
      } else {
        for (std::size_t i = 0; i < n; ++i) o[columns[i]] = scratch.skin[i] ? 255 : 0;
      }
    }
  });
}
// The Segmenter: the API in front of its engine.

Segmenter::Workspace::Workspace() : state_(std::make_unique<State>()) {}
Segmenter::Workspace::~Workspace() = default;
Segmenter::Workspace::Workspace(Workspace&&) noexcept = default;
Segmenter::Workspace& Segmenter::Workspace::operator=(Workspace&&) noexcept = default;

Segmenter::Segmenter(Model model, int threads)
    : engine_(std::make_shared<const Engine>(std::move(model), threads)) {}

Segmenter Segmenter::from_file(const std::filesystem::path& model_file, int threads) {
  return Segmenter(load_model(model_file), threads);
}
Segmenter Segmenter::installed(const std::string& name, int threads) {
  return Segmenter(load_model(installed_model_path(name)), threads);
}

const Model& Segmenter::model() const {
  return engine_->model();
}
int Segmenter::trees() const {
  return engine_->trees();
}

cv::Point Segmenter::registration_shift(const Frame& frame) const {
  Workspace::State scratch;
  const Frame& registered = engine_->registered(frame, scratch);
  return &registered == &frame ? cv::Point(0, 0) : scratch.applied_shift;
}

Segmenter::Workspace::State& Segmenter::state_of(Workspace& w) {
  if (!w.state_) w.state_ = std::make_unique<Workspace::State>();  // a moved-from workspace
  return *w.state_;
}

cv::Mat Segmenter::segment(const Frame& frame, Workspace& w, const SegmentRequest& request) const {
  auto& state = state_of(w);
  if (!request.correct_registration) return engine_->segment(frame, state, request);
  return engine_->segment(engine_->registered(frame, state), state, request);
}

cv::Mat Segmenter::post_filtered(const Frame& frame, Workspace& w, const cv::Mat& votes,
                                 const std::optional<cv::Rect>& roi,
                                 const PostFilterParameters& p) const {
  return engine_->post_filtered(frame, state_of(w), votes, roi, p);
}

int Segmenter::chosen_threshold(std::optional<int> given, bool filtered) const {
  return engine_->chosen_threshold(given, filtered);
}

void Segmenter::prepare(const Frame& frame, Workspace& w, const std::string& what,
                        const std::optional<cv::Rect>& roi) const {
  auto& state = state_of(w);
  engine_->prepare(engine_->registered(frame, state), state, what, roi);
}

cv::Mat Segmenter::prepared_votes(const Frame& frame, Workspace& w,
                                  const std::optional<cv::Rect>& roi) const {
  auto& state = state_of(w);
  return engine_->prepared_votes(engine_->registered(frame, state, true), state, roi);
}

void Segmenter::warm_up(Workspace& w, cv::Size size) const {
  engine_->warm_up(state_of(w), size);
}

cv::Mat Segmenter::votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi,
                         const std::string& what) const {
  return segment(frame, w, SegmentRequest(SegmentOutput::votes, roi).named(what));
}

cv::Mat Segmenter::mask(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi,
                        int threshold, const std::string& what) const {
  SegmentRequest request(SegmentOutput::mask, roi);
  if (threshold >= 0) request.threshold = threshold;
  return segment(frame, w, request.exactly().named(what));
}

cv::Mat Segmenter::filtered(const Frame& frame, const cv::Mat& votes,
                            const std::optional<cv::Rect>& roi,
                            const PostFilterParameters& p) const {
  Workspace w;
  return post_filtered(frame, w, votes, roi, p);
}

cv::Mat Segmenter::mask(const cv::Mat& votes, int threshold, bool filtered) const {
  return votes >
         chosen_threshold(threshold < 0 ? std::nullopt : std::optional<int>(threshold), filtered);
}

}  // namespace handseg

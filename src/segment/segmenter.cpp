// The Segmenter's engine: plane preparation, the traversal of the forest over bands of rows,
// early exit and the post-filter (§3.3, §4, §4.4). Compiled with the library's own flags, so a
// program built without optimisation segments as fast as an optimised one.

#include "handseg/segment/segmenter.hpp"

#include <algorithm>
#include <cstdlib>

#include "handseg/core/parallel.hpp"

namespace handseg {

Segmenter::Segmenter(Model model, int threads)
    : model_(std::move(model)), threads_(threads), features_(model_.features.hand_features()) {
  if (model_.forest.tree_count() == 0) detail::fail("segmenter: the model has no trees");
  if (model_.forest.feature_count() != model_.selected.size())
    detail::fail("segmenter: the model's forest and feature selection disagree");
  uses_depth_ = model_.uses_depth();
  main_ = make_walk(model_.selected, model_.forest, false);
  planes_ = features_.planes_needed(model_.selected);
  margin_ = main_.margin;
  if (model_.no_depth) {
    const NoDepthForest& n = *model_.no_depth;
    if (!uses_depth_) detail::fail("segmenter: a no-depth forest beside a forest that reads no depth");
    if (n.forest.tree_count() != model_.forest.tree_count() || n.forest.feature_count() != n.selected.size())
      detail::fail("segmenter: the no-depth forest has ", n.forest.tree_count(), " trees on ", n.forest.feature_count(),
                   " columns for ", n.selected.size(), " features; it must have the model's ", model_.forest.tree_count());
    for (const auto i : n.selected)
      if (i >= model_.features.size() || model_.features.uses_depth(i))
        detail::fail("segmenter: the no-depth forest reads feature ", i, ", which is not a color or texture feature");
    const int trees = static_cast<int>(model_.forest.tree_count());
    if (model_.skin_threshold < 0 || model_.skin_threshold >= trees || n.skin_threshold < 0 || n.skin_threshold >= trees)
      detail::fail("segmenter: a model with a no-depth forest needs both forests' thresholds chosen within 0..",
                   trees - 1, " (", model_.skin_threshold, ", ", n.skin_threshold, ")");
    no_depth_ = make_walk(n.selected, n.forest, true);
    planes_ |= features_.planes_needed(n.selected);
    margin_ = std::max(margin_, no_depth_->margin);
    for (int v = 0; v <= trees; ++v)
      no_depth_scale_[static_cast<std::size_t>(v)] =
          no_depth_votes_on_main_scale(v, n.skin_threshold, model_.skin_threshold, trees);
  }
  // The traversal reads a plane sample's neighbours outside the frame from the planes' border.
  if (margin_ > kPlaneBorder)
    detail::fail("segmenter: a plane sample ", margin_, " pixels away; the planes' border holds ", kPlaneBorder);
}

Segmenter::Walk Segmenter::make_walk(const std::vector<std::uint16_t>& selected, const Forest& forest,
                                     bool no_depth) const {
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

cv::Mat Segmenter::votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi,
                const std::string& what) const {
  cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
  run(frame, w, roi, what, -1, out);
  return out;
}

void Segmenter::prepare(const Frame& frame, Workspace& w, const std::string& what,
               const std::optional<cv::Rect>& roi) const {
  features_.prepare(frame, planes_, w.prepared, threads_, what, planes_area(frame, roi));
}

cv::Mat Segmenter::prepared_votes(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi) const {
  if (w.prepared.rows != frame.rows() || w.prepared.cols != frame.cols() || w.prepared.depth.data != frame.depth.data)
    detail::fail("segmenter: the workspace does not hold this frame's planes; call prepare() first");
  const cv::Rect needed = planes_area(frame, roi).value_or(cv::Rect(0, 0, frame.cols(), frame.rows()));
  if ((needed & w.prepared.area) != needed)
    detail::fail("segmenter: the workspace holds the planes of a smaller area than the RoI; prepare() it");
  // The traversal reads a plane sample's neighbours outside the frame from the planes' border.
  for (const Walk* walk : {&main_, no_depth_ ? &*no_depth_ : nullptr}) {
    if (!walk) continue;
    for (const std::uint16_t f : walk->used_planes) {
      const std::uint16_t id = walk->descriptors[f].plane;
      const cv::Mat& plane = w.prepared.planes[id];
      const cv::Mat& bordered = w.prepared.bordered[id];
      if (!w.prepared.ready[id] || plane.size() != frame.color.size() || bordered.empty() ||
          plane.step1() != bordered.step1() ||
          plane.data != bordered.ptr<std::uint8_t>(kPlaneBorder) + kPlaneBorder * sizeof(float))
        detail::fail("segmenter: plane ", id, " of the workspace is missing or was not made by prepare(); prepare() it");
    }
  }
  cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
  traverse(frame, w, roi, -1, out, "frame");
  return out;
}

cv::Mat Segmenter::mask(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi,
               int threshold, const std::string& what) const {
  threshold = chosen_threshold(threshold, false);
  cv::Mat out(frame.color.size(), CV_8U, cv::Scalar(0));
  run(frame, w, roi, what, threshold, out);
  return out;
}

void Segmenter::warm_up(Workspace& w, cv::Size size) const {
  if (size.width <= 0 || size.height <= 0)
    detail::fail("segmenter: warm-up for a ", size.width, "x", size.height, " frame; give its positive size");
  Frame blank;
  blank.color = cv::Mat(size, CV_8UC3, cv::Scalar(128, 128, 128));
  blank.depth = cv::Mat(size, CV_16UC1, cv::Scalar(1000));
  blank.intrinsics = Intrinsics::with_focal_length(kReferenceFocalPx * size.width / 640.0);
  votes(blank, w, std::nullopt, "warm-up frame");
}

cv::Mat Segmenter::filtered(const Frame& frame, const cv::Mat& votes, const std::optional<cv::Rect>& roi,
                   const PostFilterParameters& p) const {
  PreparedFrame lab;
  PlaneMask planes;
  planes.set(plane::lab);
  features_.prepare(frame, planes, lab, threads_);
  return joint_bilateral_filter(votes, {lab.planes[plane::lab], lab.planes[plane::lab + 1], lab.planes[plane::lab + 2]},
                                p, roi ? *roi : cv::Rect(), threads_);
}

cv::Mat Segmenter::mask(const cv::Mat& votes, int threshold, bool filtered) const {
  return votes > chosen_threshold(threshold, filtered);
}

int Segmenter::chosen_threshold(int threshold, bool filtered) const {
  threshold = resolve_threshold(model_, threshold, filtered);
  if (threshold < 0)
    detail::fail("segmenter: the model has no chosen ", filtered ? "post-filter " : "", "threshold; give one");
  return threshold;
}

void Segmenter::run(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi, const std::string& what,
           int threshold, cv::Mat& out) const {
  prepare(frame, w, what, roi);
  traverse(frame, w, roi, threshold, out, what);
}

std::vector<FeatureDescriptor> Segmenter::depth_probes_at(const Frame& frame, const std::string& what) const {
  return depth_probes_for_camera(main_.depth_descriptors, frame.intrinsics, model_.features.reference_focal_px, what);
}

std::optional<cv::Rect> Segmenter::planes_area(const Frame& frame, const std::optional<cv::Rect>& roi) const {
  if (!roi) return std::nullopt;
  const cv::Rect r = area_to_prepare(frame, roi);  // within the frame first: no int overflow below
  if (r.empty()) return r;
  return area_to_prepare(frame, cv::Rect(r.x - margin_, r.y - margin_, r.width + 2 * margin_, r.height + 2 * margin_));
}

void Segmenter::traverse(const Frame& frame, Workspace& w, const std::optional<cv::Rect>& roi, int threshold, cv::Mat& out,
                const std::string& what) const {
  const cv::Rect area = area_to_prepare(frame, roi);
  if (area.empty()) return;
  DepthProbeTable& depth_probes = w.depth_probes;
  if (!main_.used_depths.empty()) depth_probes.prepare(w.prepared, depth_probes_at(frame, what), area, threads_);
  traverse_walk(main_, frame, w, area, threshold, out);
  if (no_depth_) traverse_walk(*no_depth_, frame, w, area, threshold, out);
}

void Segmenter::traverse_walk(const Walk& walk, const Frame& frame, Workspace& w, const cv::Rect& area, int threshold,
                              cv::Mat& out) const {
  const PreparedFrame& prepared = w.prepared;
  const Forest& forest = forest_of(walk);
  // The no-depth forest votes in full (no early exit): its votes go onto the main scale first.
  const int walk_threshold = walk.no_depth ? -1 : threshold;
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
    planes.push_back({f, plane.ptr<float>(0), stride, walk.descriptors[f].dy * stride + walk.descriptors[f].dx});
  }
  const DepthProbeTable& depth_probes = w.depth_probes;
  const std::size_t band_rows = 8;
  const std::size_t bands = (static_cast<std::size_t>(area.height) + band_rows - 1) / band_rows;
  if (w.bands.size() < bands) w.bands.resize(bands);
  parallel_for(bands, threads_, [&](std::size_t b) {
    Workspace::Band& scratch = w.bands[b];
    for (std::size_t r = b * band_rows; r < std::min<std::size_t>((b + 1) * band_rows, area.height); ++r) {
      const int y = area.y + static_cast<int>(r);
      std::vector<std::int32_t>& columns = scratch.columns;
      columns.clear();
      const std::uint16_t* depth = frame.depth.ptr<std::uint16_t>(y);
      // The model's forest votes where depth is valid (everywhere for a color-only model), the
      // no-depth forest where it is not.
      for (int x = area.x; x < area.x + area.width; ++x)
        if (walk.no_depth ? !is_valid_depth(depth[x]) : (!uses_depth_ || is_valid_depth(depth[x]))) columns.push_back(x);
      const std::size_t n = columns.size();
      if (n == 0) continue;
      scratch.votes.assign(n, 0);
      scratch.active.resize(n);
      scratch.skin.resize(n);
      const std::size_t F = walk.descriptors.size();
      std::uint8_t* o = out.ptr<std::uint8_t>(y);
      // Tiles of pixels: first every feature the forest uses into a small column-major table
      // (feature f of pixel i at tile[f * 64 + i]; 64 x 229 floats stay in the L2 cache; 64 measured
      // faster than 32 and as fast as 128), then the trees on it.
      // Feature by feature, a plane sample of neighbouring pixels is one contiguous copy, and
      // depth features take SIMD gathers. Evaluating features lazily inside the walk was 5x
      // slower: a pixel visits ~600 nodes but has 229 features.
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
        for (std::size_t i = 0; i < k && run_count <= Workspace::kMaxRuns; ++i)
          if (i == 0 || xs[i] != xs[i - 1] + 1) scratch.runs[run_count++] = i;
        const bool in_runs = run_count <= Workspace::kMaxRuns;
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
        if (!walk.used_depths.empty()) depth_probes.values_of_row(xs, k, y, depth, walk.used_depths.data(), values, tile);
        if (walk_threshold < 0)
          forest.walk_all(values, 1, k, scratch.votes.data() + first, tile_shift);
        else
          forest.decide(k, walk_threshold, scratch.skin.data() + first, scratch.votes.data() + first,
                        scratch.active.data() + first, values, 1, tile_shift);
      }
      if (walk.no_depth) {
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint8_t v = no_depth_scale_[scratch.votes[i]];
          o[columns[i]] = threshold < 0 ? v : (v > threshold ? 255 : 0);
        }
      } else if (threshold < 0) {
        for (std::size_t i = 0; i < n; ++i) o[columns[i]] = scratch.votes[i];
      } else {
        for (std::size_t i = 0; i < n; ++i) o[columns[i]] = scratch.skin[i] ? 255 : 0;
      }
    }
  });
}
}  // namespace handseg

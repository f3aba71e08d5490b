// Training a segmentation model on data-set sessions.

#include "handseg/pipeline/train_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include "handseg/core/parallel.hpp"
#include "handseg/core/random.hpp"
#include "handseg/pipeline/measure_depth_registration.hpp"
#include "forest/binned_matrix.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/segment/roi.hpp"

namespace handseg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct ImagePoints {
  const Session* session;
  std::string id;
  std::vector<Pixel> pixels;
  std::size_t first_row = 0;
  std::size_t copy = 0;  // 0: the image as recorded; k > 0: its k-th augmented copy
  std::uint64_t augment_seed = 0;
};

// The frame and ground truth of a training image, changed as its copy says.
void read_training_image(const ImagePoints& image, const ModelTrainingOptions& o, Frame* frame,
                         cv::Mat* truth) {
  Frame f = image.session->read_frame(image.id);
  // A copy reads its truth even when only the frame is wanted: some changes depend on it (the
  // range filter cuts behind the hand), and the frame must be the one its points were drawn on.
  cv::Mat t = truth || image.copy > 0 ? read_ground_truth(*image.session, image.id, o.ground_truth)
                                      : cv::Mat();
  if (image.copy > 0) augment(f, t, o.augment, image.augment_seed);
  if (frame) *frame = std::move(f);
  if (truth) *truth = std::move(t);
}

}  // namespace

Model train_model(const std::vector<Session>& sessions, const ModelTrainingOptions& o,
                  const LogCallback& log, const ProgressCallback& progress,
                  ModelTrainingReport* report_out) {
  ModelTrainingReport report;
  const HandFeatures set =
      make_hand_features(o.gabor, DepthDifference(o.depth), o.extractors, o.color_constancy);
  const std::vector<std::uint16_t> chosen = o.features.resolve(set);
  if (chosen.empty()) detail::fail("training: no features chosen");
  if (o.subset > chosen.size())
    detail::fail("training: a subset of ", o.subset, " of ", chosen.size(), " features");
  if (o.no_depth_subset > 0 && !o.no_depth_forest)
    detail::fail("training: a no-depth subset of ", o.no_depth_subset,
                 " features, but no no-depth forest is asked for");
  const auto descriptors = set.descriptors(chosen);
  const PlaneMask planes = set.planes_needed(chosen);
  bool uses_depth = false;
  for (auto i : chosen) uses_depth |= set.uses_depth(i);
  if (!(o.reference_focal_px >= 1.0 && o.reference_focal_px <= 1e5))
    detail::fail("training: the reference focal length ", o.reference_focal_px,
                 " px is not in [1, 100000]");
  if (!is_valid_color_smoothing(o.color_smoothing_px))
    detail::fail("training: a color smoothing of sigma ", o.color_smoothing_px,
                 " px is not within 0..", kMaxColorSmoothingPx);
  const int threads = resolve_threads(o.forest.threads);

  // 1. Training points of every image (masks only: cheap), so that the row count is known.
  auto start = std::chrono::steady_clock::now();
  std::vector<ImagePoints> images;
  Labels labels;
  for (const auto& s : sessions)
    for (const auto& id : s.frames) {
      const std::uint64_t image_seed = derive_seed(o.augment.seed, images.size());
      for (std::size_t copy = 0; copy <= o.augment.copies; ++copy)
        images.push_back({&s, id, {}, 0, copy, derive_seed(image_seed, copy)});
    }
  if (images.empty()) detail::fail("training: the data set has no frames");
  std::vector<std::vector<std::uint8_t>> image_labels(images.size());
  std::mutex log_mutex;
  parallel_for(images.size(), threads, [&](std::size_t i) {
    ImagePoints& image = images[i];
    cv::Mat truth, depth;
    if (image.copy == 0) {  // masks and depth only: cheap
      truth = read_ground_truth(*image.session, image.id, o.ground_truth);
      depth = image.session->read_depth(image.id);
    } else {
      Frame changed;
      read_training_image(image, o, &changed, &truth);
      depth = changed.depth;
    }
    if (truth.size() != depth.size())
      detail::fail(image.session->mask(image.id).string(), ": size differs from the frame's");
    std::optional<cv::Rect> area;
    if (o.roi) {
      const auto roi = roi_from_mask(truth, depth, image.session->intrinsics.fx);
      area = roi ? roi->rect : cv::Rect(0, 0, 0, 0);
    }
    // Color-only models also learn from pixels whose depth is invalid, as they segment them.
    TrainingPoints points = draw_training_points(truth, uses_depth ? depth : cv::Mat(), o.points,
                                                 derive_seed(o.seed, i), area);
    image.pixels = std::move(points.pixels);
    image_labels[i] = std::move(points.labels);
    if (points.skin_available < o.points.skin || points.non_skin_available < o.points.non_skin) {
      std::lock_guard<std::mutex> lock(log_mutex);
      ++report.short_images;
      std::ostringstream m;
      m << image.session->name << "/" << image.id
        << (image.copy ? " (copy " + std::to_string(image.copy) + ")" : "") << ": "
        << points.skin_available << " skin and " << points.non_skin_available
        << " non-skin pixels available; took all of the smaller";
      detail::log(log, LogLevel::Debug, m.str());
    }
  });
  std::size_t rows = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    images[i].first_row = rows;
    rows += images[i].pixels.size();
    labels.insert(labels.end(), image_labels[i].begin(), image_labels[i].end());
  }
  for (auto l : labels) report.skin_points += l;
  report.images = images.size();
  report.points = rows;
  const std::string data_set = sessions.size() == 1 ? sessions[0].folder.string()
                                                    : sessions[0].folder.parent_path().string();
  if (rows == 0)
    detail::fail("training: ", data_set, ": no labelled pixel",
                 uses_depth ? " with valid depth" : "", " in any image");
  if (report.skin_points == 0 || report.skin_points == rows)
    detail::fail("training: ", data_set, ": every one of the ", rows, " training points is ",
                 report.skin_points == 0 ? "non-skin" : "skin",
                 "; a model needs both classes (check the masks or labels, --ground-truth)");
  if (report.short_images > 0) {
    std::ostringstream m;
    m << report.short_images << " of " << images.size() << " images had fewer labelled pixels than "
      << o.points.skin << " skin + " << o.points.non_skin << " non-skin: all of them were taken";
    detail::log(log, LogLevel::Info, m.str());
  }

  // 2. Bin edges from the features of up to 64 images spread over the set, then every image's
  //    features straight into bins: the float matrix is never held whole.
  auto extract = [&](const ImagePoints& image, PreparedFrame& prepared,
                     std::vector<float>& values) {
    Frame frame;
    read_training_image(image, o, &frame, nullptr);
    const std::string what = image.session->color(image.id).string();
    set.prepare(frame, planes, prepared, 1, what);
    values.resize(descriptors.size() * image.pixels.size());
    HandFeatures::extract(
        prepared,
        depth_probes_for_camera(descriptors, frame.intrinsics, o.reference_focal_px, what),
        image.pixels, values.data(), image.pixels.size());
  };
  // Images are dealt to the workers in turn, each with one PreparedFrame kept from image to
  // image: its Gabor kernel spectra are made once per transform size, not once per image.
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(threads), images.size());
  std::vector<PreparedFrame> prepared(workers);
  auto for_each_image = [&](const std::vector<std::size_t>& which, const auto& body) {
    parallel_for(workers, threads, [&](std::size_t w) {
      for (std::size_t k = w; k < which.size(); k += workers) body(which[k], prepared[w]);
    });
  };
  const std::size_t edge_images = std::min<std::size_t>(64, images.size());
  std::vector<std::size_t> sampled, rest;
  std::vector<std::vector<float>> values_of(images.size());  // kept for the sampled images only
  for (std::size_t k = 0; k < edge_images; ++k) sampled.push_back(k * images.size() / edge_images);
  for (std::size_t i = 0, k = 0; i < images.size(); ++i) {
    if (k < sampled.size() && sampled[k] == i)
      ++k;
    else
      rest.push_back(i);
  }
  for_each_image(sampled,
                 [&](std::size_t i, PreparedFrame& p) { extract(images[i], p, values_of[i]); });
  std::size_t sample_rows = 0;
  for (std::size_t i : sampled) sample_rows += images[i].pixels.size();
  FeatureMatrix sample(sample_rows, descriptors.size());
  std::size_t at = 0;
  for (std::size_t i : sampled) {
    const std::size_t n = images[i].pixels.size();
    for (std::size_t j = 0; j < descriptors.size(); ++j)
      std::copy(values_of[i].begin() + static_cast<std::ptrdiff_t>(j * n),
                values_of[i].begin() + static_cast<std::ptrdiff_t>((j + 1) * n),
                sample.column(j) + at);
    at += n;
  }
  BinnedMatrix x(rows, quantile_edges(sample, o.forest.binning.max_bins, threads));
  sample = FeatureMatrix();
  std::size_t done = 0;
  std::mutex progress_mutex;
  // Every image's features into bins; the sampled images' were extracted for the edges already.
  auto bin_image = [&](std::size_t i, const std::vector<float>& values) {
    const std::size_t n = images[i].pixels.size();
    for (float v : values)
      if (std::isnan(v))
        detail::fail(images[i].session->color(images[i].id).string(), ": a NaN feature value");
    x.set_rows(images[i].first_row, n,
               [&](std::size_t r, std::size_t j) { return values[j * n + r]; });
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress(++done, images.size(), "images extracted");
  };
  for_each_image(sampled, [&](std::size_t i, PreparedFrame&) {
    bin_image(i, values_of[i]);
    std::vector<float>().swap(values_of[i]);
  });
  for_each_image(rest, [&](std::size_t i, PreparedFrame& p) {
    std::vector<float> values;
    extract(images[i], p, values);
    bin_image(i, values);
  });
  report.extract_seconds = seconds_since(start);

  // 3. The forest, with importance; the subset retrains on the most important features.
  start = std::chrono::steady_clock::now();
  const ForestTrainer trainer(o.forest, log, progress);
  Model model;
  model.features = FeatureSpace::hand(set);
  model.features.reference_focal_px = o.reference_focal_px;
  // The training frames' features are those of the frames as recorded; the model smooths the
  // frames it segments (its threshold is chosen on them so, below).
  model.features.color_smoothing_px = o.color_smoothing_px;
  TrainingResult result;
  if (o.subset > 0) {
    TopFeaturesResult top = trainer.train_on_top_features(x, labels, o.subset);
    result = std::move(top.retrained);
    report.full_importance = std::move(top.full_importance);
    report.full_selection = chosen;
    for (auto j : top.selected) model.selected.push_back(chosen[j]);
  } else {
    result = trainer.train(x, labels, ImportanceMeasure::OutOfBagPermutation);
    model.selected = chosen;
  }
  report.train_seconds = seconds_since(start);
  report.oob_accuracy = result.oob_accuracy;
  model.forest = std::move(result.forest);
  model.importance = result.importance;
  model.training.parameters = o.forest;
  model.training.parameters.threads = 0;
  model.training.points = rows;
  model.training.skin_points = report.skin_points;
  model.training.images = images.size();
  model.training.oob_accuracy = result.oob_accuracy;
  {
    std::ostringstream d;
    d << "features " << o.features.text()
      << (o.subset ? " subset " + std::to_string(o.subset) : std::string()) << ", points "
      << (o.roi ? "from the RoI" : "from the entire image") << ", " << sessions.size()
      << " sessions";
    if (o.augment.copies > 0)
      d << ", " << o.augment.copies << " augmented copies per image (seed " << o.augment.seed
        << ": " << augmentation_changes(o.augment) << ")";
    model.training.description = d.str();
  }

  // 4. The skin threshold: given, or the best mean F1 on the training set (§4).
  if (o.skin_threshold) {
    if (*o.skin_threshold < 0 || *o.skin_threshold >= o.forest.trees)
      detail::fail("training: a skin threshold of ", *o.skin_threshold, " votes of ",
                   o.forest.trees, " trees is outside 0..", o.forest.trees - 1);
    model.skin_threshold = o.skin_threshold;
  } else if (o.choose_threshold) {
    start = std::chrono::steady_clock::now();
    Segmenter segmenter(model, o.forest.threads);
    EvaluationOptions e;
    e.roi = o.roi;
    e.post_filter = o.post_filter;
    e.ground_truth = o.ground_truth;
    e.max_images = o.threshold_images;
    report.training_evaluation = evaluate_model(segmenter, sessions, e, progress);
    const int best = report.training_evaluation.plain.best_threshold();
    model.skin_threshold = best;
    report.training_f1 = report.training_evaluation.plain.mean_f1()[static_cast<std::size_t>(best)];
    if (o.post_filter)
      model.filtered_skin_threshold = report.training_evaluation.filtered.best_threshold();
    report.threshold_seconds = seconds_since(start);
  }

  // 5. The no-depth forest: the same recipe on the color and texture features alone.
  if (o.no_depth_forest && uses_depth) {
    start = std::chrono::steady_clock::now();
    if (!model.skin_threshold)
      detail::fail(
          "training: a no-depth forest needs the model's threshold (chosen or given) to put its "
          "votes on");
    ModelTrainingOptions c = o;
    c.no_depth_forest = false;
    std::vector<std::uint16_t> color_chosen;
    for (const auto i : chosen)
      if (!set.uses_depth(i)) color_chosen.push_back(i);
    const std::size_t color_features = color_chosen.size();
    c.features = FeatureChoice::indices(color_chosen);
    if (color_features == 0)
      detail::fail(
          "training: a no-depth forest needs color or texture features among the chosen ones");
    c.subset = std::min(o.no_depth_subset > 0 ? o.no_depth_subset : o.subset, color_features);
    c.no_depth_subset = 0;
    c.depth_registration = false;
    c.skin_threshold.reset();
    c.choose_threshold = true;
    c.post_filter = false;
    c.forest.seed =
        derive_seed(o.forest.seed, 0x4e6f4465707468ull);  // its own trees, not the main forest's
    detail::log(log, LogLevel::Info,
                "the no-depth forest, on " + std::to_string(color_features) +
                    " color and texture features");
    Model color = train_model(sessions, c, log, progress);
    if (!color.skin_threshold) detail::fail("training: the no-depth forest chose no threshold");
    model.no_depth =
        NoDepthForest{std::move(color.selected), std::move(color.forest), *color.skin_threshold};
    model.training.description += ", no-depth forest on " +
                                  std::to_string(model.no_depth->selected.size()) +
                                  " color and texture features";
    report.no_depth_seconds = seconds_since(start);
  }

  // 6. The depth registration of the frames as recorded, at the reference focal length.
  if (o.depth_registration && uses_depth) {
    const MeasuredRegistration m =
        measure_depth_registration(sessions, o.reference_focal_px, threads);
    report.registered_images = m.told;
    model.features.depth_registration = m.registration;
    detail::log(log, LogLevel::Info, describe_registration(m));
  }
  if (report_out) *report_out = std::move(report);
  return model;
}

}  // namespace handseg

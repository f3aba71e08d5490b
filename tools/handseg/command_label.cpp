// handseg label SESSION: ground truth from the reference frame (§3.1) or from the nearest object,
// with review images (docs/labeling.md).

#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/core/atomic_file.hpp"
#include "handseg/eval/threshold_sweep.hpp"
#include "handseg/io/dataset.hpp"
#include "handseg/labeling/nearest_labeling.hpp"
#include "handseg/labeling/reference_labeling.hpp"
#include "handseg/report/images.hpp"

namespace handseg::cli {

int run_label(const std::vector<std::string>& args) {
  const Arguments a(args, usage::label);
  if (a.positional().size() != 1) throw UsageError("give a session or data set folder");
  const bool nearest = a.has("nearest");
  for (const char* o : {"difference", "min-area", "max-distance"})
    if (nearest && a.has(o))
      throw UsageError(std::string("--") + o +
                       " is reference labeling's; --nearest takes --band and --radius");
  for (const char* o : {"band", "radius"})
    if (!nearest && a.has(o)) throw UsageError(std::string("--") + o + " needs --nearest");
  LabelingParameters p;
  p.difference_mm = a.number("difference", p.difference_mm);
  p.min_blob_area_px = a.number("min-area", p.min_blob_area_px);
  p.max_blob_distance_px = a.number("max-distance", p.max_blob_distance_px);
  NearestLabelingParameters np;
  np.band_mm = a.number("band", np.band_mm);
  np.radius_m = a.number("radius", np.radius_m);
  np.seed_band_mm = std::min(np.seed_band_mm, np.band_mm);
  const bool average = a.has("average"), write_masks = a.has("write-masks");
  Terminal terminal(a.has("quiet"));
  auto progress = terminal.progress();
  double agreement_sum = 0;
  std::size_t compared = 0, flagged = 0, labelled = 0;
  for (const Session& s : open_dataset(a.positional()[0])) {
    const Frame reference = nearest ? Frame{} : s.read_reference(average);
    const std::filesystem::path review = s.folder / "review";
    if (!a.has("no-review")) std::filesystem::create_directories(review);
    double previous_area = -1;
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      const std::string& id = s.frames[i];
      const Frame frame = s.read_frame(id, average);
      if (!nearest && frame.depth.size() != reference.depth.size())
        throw Error(s.depth(id).string() + ": the frame's size differs from the reference's");
      const LabelingResult r = nearest ? label_nearest(frame.depth, frame.intrinsics, np)
                                       : label_from_reference(reference.depth, frame.depth, p);
      std::string flags;
      if (!r.nearest_is_largest)
        flags += nearest ? " a larger blob is as near as the hand;"
                         : " the nearest blob is not the largest;";
      if (previous_area > 0 &&
          (r.hand_area_px > 1.6 * previous_area || r.hand_area_px < previous_area / 1.6))
        flags += " the hand area jumped from " + std::to_string(static_cast<int>(previous_area)) +
                 " to " + std::to_string(static_cast<int>(r.hand_area_px)) + " px;";
      if (r.blobs == 0)
        flags += nearest ? " no valid depth;" : " nothing in front of the reference;";
      previous_area = r.hand_area_px;
      if (!flags.empty()) {
        ++flagged;
        terminal.log()(LogLevel::Warning, s.name + "/" + id + ":" + flags + " check " +
                                              (review / (id + "_review.png")).string());
      }
      if (!write_masks && s.has_mask(id)) {  // measure against the existing (e.g. exact) mask
        const cv::Mat truth = s.read_mask(id);
        if (truth.size() != frame.depth.size())
          throw Error(s.mask(id).string() + ": the mask's size differs from the frame's");
        cv::Mat as_votes = r.mask == mask_value::skin;
        as_votes.setTo(1, as_votes);
        agreement_sum += count_votes(as_votes, truth, 1).f1(0);
        ++compared;
      }
      write_image_atomically(write_masks ? s.mask(id) : s.label(id), r.mask);
      if (!a.has("no-review"))
        write_image_atomically(
            review / (id + "_review.png"),
            grid({captioned(mask_overlay(frame.color, r.mask),
                            s.name + "/" + id + (flags.empty() ? "" : " FLAGGED")),
                  captioned(depth_image(frame.depth), "depth")},
                 2));
      ++labelled;
      progress(i + 1, s.frames.size(), s.name);
    }
  }
  std::printf("labelled %zu frames (%s), %zu flagged for review\n", labelled,
              write_masks ? "written as NNNNNN_mask.png" : "written as NNNNNN_label.png", flagged);
  if (compared > 0)
    std::printf("agreement with the existing masks: mean F1 %.2f %% over %zu frames%s\n",
                100 * agreement_sum / compared, compared,
                average ? " (depth averaged over captures)" : "");
  return 0;
}

}  // namespace handseg::cli

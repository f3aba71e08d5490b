#pragma once
// Changes of an RGB-D frame the way other rooms and cameras change it: the light, a dim room's
// amplified noise, the white balance, sensor noise, blur, JPEG, depth noise and holes, depth that
// lies off the color, missing depth near the camera or behind a range filter, a mirrored view,
// another focal length and a turned camera. Fixed ones measure how a model degrades (`handseg
// evaluate --perturb`); random ones, drawn from a seed, augment the training images (`handseg
// train --augment`). docs/augmentation.md says what each does.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

/// A fixed change of a frame, for robustness reports.
enum class Perturbation : std::uint8_t {
  Dark,        // 30 % of the light: every color value times 0.3
  Dim,         // a dim room: 8 % of the light, amplified by the camera's gain back to 60 % of the
               // brightness, with the sensor's shot and read noise (about 24 levels at mid gray),
               // correlated over about a pixel as demosaicing leaves it
  Bright,      // every color value times 1.6 (saturating)
  Warm,        // white balance: red times 1.15, blue times 0.8
  Cool,        // white balance: red times 0.8, blue times 1.15
  Blur,        // Gaussian blur of the color, sigma 1.5 px
  Jpeg,        // the color through JPEG at quality 30
  DepthNoise,  // Gaussian depth noise of sigma 2.85e-6 z^2 mm (z in mm): 2.9 mm at 1 m
  Shift,       // depth moved 4 px right against the color (misregistration)
  Holes,       // no depth within 2 px of a depth edge (> 40 mm between neighbours)
  Range,       // a range filter: no depth farther than 0.3 m behind the nearest surface (the
               // valid depths' 5th percentile), as a camera's threshold filter cuts the background
};

/// Every perturbation, in the order reports list them.
const std::vector<Perturbation>& all_perturbations();
/// Its name on the command line ("dark", "depth-noise", ...).
std::string perturbation_name(Perturbation p);
/// The perturbation of a name; an error naming the allowed ones for another.
Perturbation perturbation_named(const std::string& name);
/// A comma-separated list of names ("all": every one); an error for an unknown or repeated one.
std::vector<Perturbation> perturbations_named(const std::string& list);

/// Changes the frame in place. The color stays where it is, so a ground truth drawn on the
/// color still applies. Deterministic: the noise is drawn from `seed`.
void perturb(Frame& frame, Perturbation p, std::uint64_t seed = 1);

struct AugmentationOptions {
  std::size_t copies = 0;   // changed copies of each training image beside the original (0: none)
  bool photometric = true;  // gain 0.25-2, gamma 0.7-1.4, white balance, sensor noise, blur, JPEG
  bool white_balance = false;  // the white balance alone (red and blue times 0.74-1.35); part
                               // of photometric
  // The depth sensor's changes (together the `sensor` group of `handseg train --augment-changes`;
  // the three that remove depth are its `depth-gaps`), each drawn for a share of the copies:
  bool misregistration = true;  // the depth moved up to 4 px in x and y against the color (1 in 2)
  bool depth_noise = true;      // Gaussian depth noise of sigma k z^2, k up to 4e-6 (1 in 2)
  bool edge_holes = true;       // no depth within 1-3 px of a depth edge (1 in 3)
  bool min_range = true;        // no depth nearer than 0.4-0.8 m: a camera's minimum range (1 in 4)
  bool range_filter = true;     // no depth 0.1-0.6 m behind the hand: a range filter (1 in 5)
  bool mirror = true;           // half of the copies mirrored (right hands become left hands)
  bool low_light = false;  // a dim room after the camera's gain (one copy in two): 5-40 % of the
                           // light, amplified to 40-100 % of the brightness, with its noise
  bool geometric = false;  // a focal length 0.6-1.6 times the camera's (the image scaled about its
                           // centre, depth kept) and an in-plane turn of up to 30 degrees
  std::uint64_t seed = 1;

  /// Every depth change on or off (the `sensor` group).
  void set_sensor(bool on) {
    misregistration = depth_noise = on;
    set_depth_gaps(on);
  }
  /// The three changes that remove depth on or off (the `depth-gaps` group).
  void set_depth_gaps(bool on) { edge_holes = min_range = range_filter = on; }
};

/// The changes `options` makes, as `handseg train --augment-changes` names them, separated by
/// spaces ("photometric sensor mirror"; a group where all of its changes are on, "none" for none).
std::string augmentation_changes(const AugmentationOptions& options);

/// A random changed copy of a training frame and its ground truth, drawn from `seed` (the same
/// seed gives the same copy on every machine). The mirror changes both; the rest the frame only.
void augment(Frame& frame, cv::Mat& truth, const AugmentationOptions& options, std::uint64_t seed);

}  // namespace handseg

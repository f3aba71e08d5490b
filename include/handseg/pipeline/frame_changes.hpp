#pragma once
// Changes of an RGB-D frame the way other rooms and cameras change it: the light, the white
// balance, sensor noise, blur, JPEG, depth noise and holes, depth that lies off the color,
// missing depth near the camera, a mirrored view, another focal length and a turned camera. Fixed
// ones measure how a model degrades
// (`handseg evaluate --perturb`); random ones, drawn from a seed, augment the training images
// (`handseg train --augment`). docs/augmentation.md says what each does.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

/// A fixed change of a frame, for robustness reports.
enum class Perturbation : std::uint8_t {
  Dark,        // 30 % of the light: every color value times 0.3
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
  bool sensor = true;  // depth noise, edge holes, misregistration up to 4 px, no depth near the
                       // camera, no depth far behind the hand (a range filter)
  bool depth_gaps = false;  // the missing depth alone: edge holes, none near the camera, the
                            // range filter; part of sensor
  bool mirror = true;       // half of the copies mirrored (right hands become left hands)
  bool geometric = false;   // a focal length 0.6-1.6 times the camera's (the image scaled about its
                            // centre, depth kept) and an in-plane turn of up to 30 degrees
  std::uint64_t seed = 1;
};

/// A random changed copy of a training frame and its ground truth, drawn from `seed` (the same
/// seed gives the same copy on every machine). The mirror changes both; the rest the frame only.
void augment(Frame& frame, cv::Mat& truth, const AugmentationOptions& options, std::uint64_t seed);

}  // namespace handseg

#pragma once
// Procedural scenes with exact ground truth (tests, the demo, experiments, training). A desk
// session is a static camera over a table with objects, lit one way; its frames add a right
// hand with forearm entering from the bottom right in different poses. A person session is a
// person facing the camera in a room; its frames raise one hand in front of the body. A desk
// session is a person at a desk; its frames show both hands typing, at the mouse, or lifted.
// Deterministic from a seed.

#include <cstdint>
#include <string>
#include <vector>

#include "handseg/core/frame.hpp"

namespace handseg {

/// Which cue the scenes favour, like the thesis's extreme cases (§4.3).
enum class SceneFamily : std::uint8_t {
  Mixed = 0,  // everything below, in turn
  ColorFavoured =
      1,  // EC1: fingers on surfaces, objects in front of the hand, no skin-colored objects
  DepthFavoured = 2,  // EC2: skin-colored objects and a printed hand photo, the hand in the air
  Person = 3,         // a person facing the camera, one hand raised, in a room; camera artifacts
  Desk = 4,  // a person typing at a desk, both hands, seen from the front or the side, near the
             // camera (depth missing below its minimum range); camera artifacts
};

enum class HandPose : std::uint8_t {
  Open = 0,
  Pointing = 1,
  Grasping = 2,
  Touching = 3,
  Occluded = 4
};

const char* to_string(SceneFamily family);
SceneFamily scene_family_from_string(const std::string& name);
const char* to_string(HandPose pose);

struct SceneParameters {
  int rows = 480;
  int cols = 640;
  double focal_length = 525.0;  // at 640x480; scaled with the image width
  SceneFamily family = SceneFamily::Mixed;
  int captures = 1;  // depth captures per frame and reference (independent noise)
};

/// One rendered frame: the RGB-D frame (first capture), extra depth captures, and its exact mask
/// (0 where the depth is invalid, 128 hand, 255 anything else; §3.1.1's encoding).
struct SyntheticFrame {
  Frame frame;
  std::vector<cv::Mat> extra_depth_captures;
  cv::Mat exact_mask;
  HandPose pose = HandPose::Open;
};

struct SyntheticSession {
  Frame reference;                                // the scene without the hand
  std::vector<cv::Mat> extra_reference_captures;  // more depth captures of the reference
  std::vector<SyntheticFrame> frames;
};

/// Renders `frames` frames of one session (seeded by `seed`).
SyntheticSession generate_session(const SceneParameters& parameters, int frames,
                                  std::uint64_t seed);

}  // namespace handseg

#include <filesystem>

namespace handseg {

/// Writes a generated session as a data-set session folder (docs/dataset.md), the exact masks
/// as the frames' `_mask.png`.
void write_session(const SyntheticSession& session, const std::filesystem::path& folder);

}  // namespace handseg

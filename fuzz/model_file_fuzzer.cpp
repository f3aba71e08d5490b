// libFuzzer target: any bytes as a model file. A file the loader accepts must be safe to run:
// it is described, and a hand model segments a small frame.

#include <cstddef>
#include <cstdint>
#include <string>

#include "handseg/core/error.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/segment/segmenter.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  handseg::Model model;
  try {
    model = handseg::deserialize_model(std::string(reinterpret_cast<const char*>(data), size), "fuzz.model");
  } catch (const handseg::Error&) {
    return 0;  // refused with a message: what should happen to most inputs
  }
  (void)handseg::describe_model(model);
  if (model.features.kind != handseg::FeatureSpace::Kind::Hand || model.forest.tree_count() == 0) return 0;
  handseg::Frame frame;
  frame.color = cv::Mat(24, 32, CV_8UC3, cv::Scalar(90, 120, 200));
  frame.depth = cv::Mat(24, 32, CV_16U, cv::Scalar(800));
  frame.depth(cv::Rect(0, 0, 8, 8)).setTo(0);
  frame.intrinsics = handseg::Intrinsics::with_focal_length(40);
  try {
    const handseg::Segmenter segmenter(model, 1);
    (void)segmenter.votes(frame);
  } catch (const handseg::Error&) {
  }
  return 0;
}

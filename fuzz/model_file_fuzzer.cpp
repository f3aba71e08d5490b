// libFuzzer target: any bytes as a model file. A file the loader accepts must be safe to run:
// it is described, and a hand model segments a small frame. The loader knows one extractor of
// its own ("brightness", version 1, no parameters) and keeps unknown ones unmade, so that
// version-4 extractor lists are parsed, made and segmented with.

#include <cstddef>
#include <cstdint>
#include <string>

#include <memory>

#include "handseg/core/error.hpp"
#include "handseg/features/extractor.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/segment/segmenter.hpp"

namespace {

class Brightness : public handseg::Extractor {
 public:
  std::string name() const override { return "brightness"; }
  std::uint32_t version() const override { return 1; }
  std::size_t plane_count() const override { return 1; }
  std::size_t size() const override { return 1; }
  void prepare(const handseg::ExtractorPlanes& planes) const override {
    const cv::Rect a = planes.area();
    for (int y = a.y; y < a.br().y; ++y)
      for (int x = a.x; x < a.br().x; ++x)
        planes.output(0).at<float>(y, x) = planes.frame().color.at<cv::Vec3b>(y, x)[1] / 255.f;
  }
};

const handseg::ExtractorCatalog& catalog() {
  static const handseg::ExtractorCatalog c = [] {
    handseg::ExtractorCatalog made;
    made.add("brightness", [](std::uint32_t version, const std::string& parameters) {
      if (version != 1 || !parameters.empty())
        throw handseg::Error("brightness: only version 1 without parameters");
      return std::make_shared<Brightness>();
    });
    made.keep_unknown();
    return made;
  }();
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {  // as a tabular model: it is one, or refused with a message
    const handseg::TabularModel tabular = handseg::deserialize_tabular_model(bytes, "fuzz.model");
    (void)handseg::describe_model(tabular);
    const float row[1] = {0.5f};
    std::uint8_t votes = 0;
    if (tabular.forest.feature_count() == 1) tabular.forest.votes_of_rows(row, 1, &votes, 1);
  } catch (const handseg::Error&) {
  }
  handseg::Model model;
  try {
    model = handseg::deserialize_model(bytes, "fuzz.model", catalog());
  } catch (const handseg::Error&) {
    return 0;  // refused with a message: what should happen to most inputs
  }
  (void)handseg::describe_model(model);
  handseg::Frame frame;
  frame.color = cv::Mat(24, 32, CV_8UC3, cv::Scalar(90, 120, 200));
  frame.depth = cv::Mat(24, 32, CV_16U, cv::Scalar(800));
  frame.depth(cv::Rect(0, 0, 8, 8)).setTo(0);
  frame.intrinsics = handseg::Intrinsics::with_focal_length(40);
  try {
    const handseg::Segmenter segmenter(model, 1);
    (void)segmenter.segment(frame, {handseg::SegmentOutput::votes});
    (void)segmenter.segment(frame);
  } catch (const handseg::Error&) {
  }
  return 0;
}

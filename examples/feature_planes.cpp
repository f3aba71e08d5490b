// Computes the feature planes of an RGB-D frame and writes images of some of them, so that a
// person can see what the forest sees. Usage: feature_planes COLOR DEPTH OUT_FOLDER

#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "handseg/handseg.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s COLOR DEPTH OUT_FOLDER\n", argv[0]);
    return 2;
  }
  try {
    const handseg::Frame frame = handseg::read_frame(argv[1], argv[2]);
    const handseg::HandFeatures features = handseg::make_hand_features();
    const std::vector<std::uint16_t> shown = {
        features.index_of("hsv[0,0].h"),     features.index_of("lab[0,0].a"),
        features.index_of("gabor.s1.o1.re"), features.index_of("gabor.s3.o3.im"),
        features.index_of("depth.0"),        features.index_of("depth.1")};
    handseg::PreparedFrame prepared;
    features.prepare(frame, features.planes_needed(shown), prepared);
    const std::filesystem::path out = argv[3];
    std::filesystem::create_directories(out);
    for (auto index : shown) {
      // Every pixel through the same evaluation the forest uses, then stretched to 0..255.
      cv::Mat plane(frame.rows(), frame.cols(), CV_32F);
      const handseg::FeatureDescriptor d = features.descriptor(index);
      for (int y = 0; y < frame.rows(); ++y)
        for (int x = 0; x < frame.cols(); ++x) {
          const float v = handseg::evaluate(prepared, d, x, y);
          plane.at<float>(y, x) = std::isnan(v) ? 0.f : v;
        }
      cv::Mat shown_image;
      cv::normalize(plane, shown_image, 0, 255, cv::NORM_MINMAX, CV_8U);
      cv::applyColorMap(shown_image, shown_image, cv::COLORMAP_VIRIDIS);
      std::string name = features.name(index);
      for (char& c : name)
        if (c == '[' || c == ']' || c == ',') c = '_';
      const auto path = out / (name + ".png");
      handseg::write_image_atomically(path, shown_image);
      std::printf("wrote %s\n", path.string().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

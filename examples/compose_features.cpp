// Composes a feature layout of one's own at compile time, extractors of one's own among the
// built-in families, and writes the features of an RGB-D frame's pixels as a table for a
// classifier of one's own, with an image of one of the new features. The extractors are the
// same classes a model file names (examples/custom_features.cpp trains with them).
// Usage: compose_features COLOR DEPTH OUT_FOLDER [STEP]   (every STEP-th pixel; default 8)

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "future_work_extractors.hpp"
#include "handseg/handseg.hpp"

// CIELAB patches, the Gabor bank, the depth pairs of (3.21) and the two future-work families:
// 27 + 48 + 100 + 6 + 6 features. GaborEnergy reads the Gabor bank's planes (its inputs()).
using Features = handseg::FeatureSet<handseg::ColorPatch<handseg::LabSpace>, handseg::GaborBank,
                                     handseg::DepthDifference, future_work::GaborEnergy,
                                     future_work::ColorStatistics>;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: %s COLOR DEPTH OUT_FOLDER [STEP]\n", argv[0]);
    return 2;
  }
  try {
    const int step = argc == 5 ? std::stoi(argv[4]) : 8;
    if (step < 1) throw handseg::Error("STEP " + std::to_string(step) + " is not 1 or more");
    const handseg::Frame frame = handseg::read_frame(argv[1], argv[2]);
    // The 3x3 patch statistics instead of the default 5x5: each family is a value.
    const Features features(handseg::ColorPatch<handseg::LabSpace>(), handseg::GaborBank(),
                            handseg::DepthDifference(), future_work::GaborEnergy(),
                            future_work::ColorStatistics(1));
    const std::vector<std::uint16_t> all = features.all();
    handseg::PreparedFrame prepared;
    features.prepare(frame, features.planes_needed(all), prepared);

    // The pixels with valid depth on a grid (a depth feature of any other is undefined).
    std::vector<handseg::Pixel> pixels;
    for (int y = 0; y < frame.rows(); y += step)
      for (int x = 0; x < frame.cols(); x += step)
        if (prepared.depth_valid(x, y)) pixels.emplace_back(x, y);
    std::vector<float> values(all.size() * pixels.size());
    Features::extract(prepared, features.descriptors(all), pixels, values.data(), pixels.size());

    const std::filesystem::path out = argv[3];
    std::filesystem::create_directories(out);
    std::ostringstream table;
    table << "x,y";
    for (auto i : all) table << ',' << features.name(i);
    table << '\n';
    for (std::size_t p = 0; p < pixels.size(); ++p) {
      table << pixels[p].x << ',' << pixels[p].y;
      for (std::size_t j = 0; j < all.size(); ++j) table << ',' << values[j * pixels.size() + p];
      table << '\n';
    }
    handseg::write_file_atomically(out / "features.csv", table.str());
    const std::size_t own = features.get<future_work::GaborEnergy>().size() +
                            features.get<future_work::ColorStatistics>().size();
    std::printf("%zu features (%zu of them the extractors'), %zu pixels: %s\n", all.size(), own,
                pixels.size(), (out / "features.csv").string().c_str());

    // What one new feature looks like over the whole frame.
    const std::uint16_t shown = features.index_of("color_statistics.3x3.std.r");
    cv::Mat plane(frame.rows(), frame.cols(), CV_32F);
    for (int y = 0; y < frame.rows(); ++y)
      for (int x = 0; x < frame.cols(); ++x)
        plane.at<float>(y, x) = handseg::evaluate(prepared, features.descriptor(shown), x, y);
    cv::Mat image;
    cv::normalize(plane, image, 0, 255, cv::NORM_MINMAX, CV_8U);
    cv::applyColorMap(image, image, cv::COLORMAP_VIRIDIS);
    handseg::write_image_atomically(out / "color_statistics_3x3_std_r.png", image);
    std::printf("wrote %s\n", (out / "color_statistics_3x3_std_r.png").string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

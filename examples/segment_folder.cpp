// Segments every frame of a data set (or session) folder with a trained model and writes one
// mask per frame: the loop a robot's code runs, with one reusable workspace.
// Usage: segment_folder MODEL DATASET OUT_FOLDER

#include <cstdio>
#include <filesystem>

#include "handseg/handseg.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s MODEL DATASET OUT_FOLDER\n", argv[0]);
    return 2;
  }
  try {
    const handseg::Segmenter segmenter(handseg::load_model(argv[1]));
    handseg::Segmenter::Workspace workspace;  // buffers kept from frame to frame
    const std::filesystem::path out = argv[3];
    std::filesystem::create_directories(out);
    std::size_t frames = 0;
    double skin_fraction = 0;
    for (const handseg::Session& session : handseg::open_dataset(argv[2]))
      for (const std::string& id : session.frames) {
        const handseg::Frame frame = session.read_frame(id);
        const cv::Mat mask =
            segmenter.segment(frame, workspace);  // the model's threshold, coarse to fine
        handseg::write_image_atomically(out / (session.name + "_" + id + "_mask.png"), mask);
        skin_fraction += cv::countNonZero(mask) / static_cast<double>(mask.total());
        ++frames;
      }
    std::printf("segmented %zu frames; on average %.1f %% of a frame is hand\n", frames,
                100 * skin_fraction / frames);
    return frames > 0 ? 0 : 1;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

// Times the default model's votes on one frame: what a robot's perception loop pays per frame.
// Built twice, optimised and at -O0 (time_segmenter_O0), to show that the user's flags do not
// set the segmenter's speed: the engine is compiled in the library.
//
//   time_segmenter COLOR DEPTH FOCAL_PX [RUNS]

#include <handseg/segment.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s COLOR DEPTH FOCAL_PX [RUNS]\n", argv[0]);
    return 2;
  }
  try {
    const handseg::Frame frame = handseg::read_frame(
        argv[1], argv[2], handseg::Intrinsics::with_focal_length(std::atof(argv[3])));
    const int runs = argc > 4 ? std::max(1, std::atoi(argv[4])) : 10;
    const handseg::Segmenter segmenter = handseg::Segmenter::installed();
    handseg::Segmenter::Workspace workspace;
    segmenter.segment(
        frame, workspace,
        {handseg::SegmentOutput::votes});  // the first frame also makes the Gabor kernels' spectra
    std::vector<double> ms;
    int skin = 0;
    for (int i = 0; i < runs; ++i) {
      const auto start = std::chrono::steady_clock::now();
      const cv::Mat votes = segmenter.segment(frame, workspace, {handseg::SegmentOutput::votes});
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      skin = cv::countNonZero(votes > segmenter.chosen_threshold());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("votes of a %dx%d frame: median %.1f ms over %d runs (%d hand pixels)\n",
                frame.cols(), frame.rows(), ms[ms.size() / 2], runs, skin);
    return 0;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

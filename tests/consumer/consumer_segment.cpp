// A robot's perception code: the small umbrella header alone, built with -Wall -Wextra
// -pedantic -Werror against the installed package, segmenting one frame with the installed
// default model through the request shape.
#include <handseg/segment.hpp>

#include <cstdio>

int main() {
  try {
    const handseg::Segmenter segmenter = handseg::Segmenter::installed();
    handseg::Frame frame;
    frame.color = cv::Mat(120, 160, CV_8UC3, cv::Scalar(120, 140, 190));
    frame.depth = cv::Mat(120, 160, CV_16UC1, cv::Scalar(800));
    frame.intrinsics = handseg::Intrinsics::with_focal_length(131);
    handseg::Segmenter::Workspace workspace;
    const cv::Mat votes = segmenter.segment(frame, workspace, {handseg::SegmentOutput::votes});
    const cv::Mat mask = segmenter.segment(frame, workspace, handseg::SegmentRequest().exactly());
    const cv::Mat fast = segmenter.segment(frame, workspace);
    if (votes.size() != frame.color.size() || mask.size() != frame.color.size() ||
        cv::countNonZero(mask != (votes > segmenter.chosen_threshold())) != 0 ||
        fast.size() != frame.color.size()) {
      std::fprintf(stderr, "segment.hpp consumer: the outputs disagree\n");
      return 1;
    }
    std::printf("segment.hpp consumer: %d trees, %d of %d pixels hand\n", segmenter.trees(),
                cv::countNonZero(mask), static_cast<int>(mask.total()));
    return 0;
  } catch (const handseg::Error& e) {
    std::fprintf(stderr, "segment.hpp consumer: %s\n", e.what());
    return 1;
  }
}

// A program that finds Kinects through handseg's libfreenect component.
#include <cstdio>

#include <handseg/camera/freenect_grabber.hpp>

int main() {
  std::printf("handseg freenect consumer: %d Kinects; raw 600 is %u mm\n",
              handseg::FreenectGrabber::device_count(),
              unsigned{handseg::kinect_raw_depth_to_mm(600)});
  return handseg::kinect_raw_depth_to_mm(600) > 0 ? 0 : 1;
}

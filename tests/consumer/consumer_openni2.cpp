// A program that takes frames from a camera or recording through handseg's OpenNI2 component.
#include <cstdio>

#include <handseg/camera/openni2_grabber.hpp>

int main(int argc, char** argv) {
  if (argc > 1) {  // a recording: count its frames
    handseg::OpenNI2Options options;
    options.uri = argv[1];
    handseg::OpenNI2Grabber grabber(options);
    int frames = 0;
    while (grabber.next()) ++frames;
    std::printf("handseg openni2 consumer: %d frames in %s\n", frames, argv[1]);
    return frames > 0 ? 0 : 1;
  }
  std::printf("handseg openni2 consumer: %zu cameras\n",
              handseg::OpenNI2Grabber::device_uris().size());
  return 0;
}

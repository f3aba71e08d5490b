#pragma once
// The post-filter's parameters (§4.4, (4.8)-(4.11)): a joint bilateral filter of the votes map
// guided by the color image in CIELAB (handseg/segment/joint_bilateral_filter.hpp).

namespace handseg {

struct PostFilterParameters {
  int window = 15;        // square window, pixels
  double sigma_r = 10.0;  // CIELAB units
  double sigma_s = 5.0;   // pixels
};

}  // namespace handseg

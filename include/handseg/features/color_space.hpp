#pragma once
// The three color spaces of the feature vector, per the thesis's formulas (§2.1; docs/features.md).
// Written out rather than taken from cv::cvtColor: OpenCV's 8-bit HSV quantises hue to 0..180
// and its BGR2Lab applies sRGB gamma, while the thesis applies M_RGB to the stored values.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace handseg {

/// One color: three channel values.
using ColorTriplet = std::array<double, 3>;

/// R, G, B scaled to [0, 1].
struct RgbSpace {
  static constexpr const char* name = "rgb";
  static constexpr std::array<const char*, 3> channels{"r", "g", "b"};
  static ColorTriplet convert(double r, double g, double b) { return {r, g, b}; }
  /// The planes' values of `n` 8-bit BGR pixels at `bgr`: convert's, as float.
  static void convert_row(const std::uint8_t* bgr, int n, float* r, float* g, float* b) {
    for (int x = 0; x < n; ++x) {
      r[x] = static_cast<float>(bgr[3 * x + 2] / 255.0);
      g[x] = static_cast<float>(bgr[3 * x + 1] / 255.0);
      b[x] = static_cast<float>(bgr[3 * x] / 255.0);
    }
  }
};

/// HSV (2.1)-(2.6), each channel in [0, 1]; H = 0 for greys (the thesis leaves it undefined).
struct HsvSpace {
  static constexpr const char* name = "hsv";
  static constexpr std::array<const char*, 3> channels{"h", "s", "v"};
  /// The planes' values of `n` 8-bit BGR pixels at `bgr`: convert's, as float, to the last bit
  /// (four pixels at a time with AVX2 where the CPU has it).
  static void convert_row(const std::uint8_t* bgr, int n, float* h, float* s, float* v);
  static ColorTriplet convert(double r, double g, double b) {
    const double high = std::max({r, g, b});
    const double low = std::min({r, g, b});
    const double range = high - low;
    const double saturation = high > 0.0 ? range / high : 0.0;  // (2.2)
    double hue = 0.0;
    if (range > 0.0) {
      const double rn = (high - r) / range, gn = (high - g) / range,
                   bn = (high - b) / range;  // (2.5)
      double h;                              // (2.4)
      if (r == high)
        h = bn - gn;
      else if (g == high)
        h = rn - bn + 2.0;
      else
        h = gn - rn + 4.0;
      hue = (h < 0.0 ? h + 6.0 : h) / 6.0;  // (2.6)
    }
    return {hue, saturation, high};  // (2.3): V = C_high with C_max = 1
  }
};

/// CIEXYZ of linear RGB in [0, 1], by M_RGB of (2.7): X, Y, Z in the triplet's three channels.
/// The sums keep the order in which every existing model's CIELAB features were computed (Z
/// adds its last two terms first), so the planes stay the same to the last bit for all 2^24
/// colors and trained models keep their votes.
inline ColorTriplet rgb_to_xyz(double r, double g, double b) {
  return {0.412453 * r + 0.357580 * g + 0.180423 * b,  //
          0.212671 * r + 0.715160 * g + 0.072169 * b,  //
          0.019334 * r + (0.119193 * g + 0.950227 * b)};
}

/// CIELAB (2.7)-(2.9) without gamma, D65 white; L* uses f(Y/Yn) (the thesis's (2.9) prints
/// f(X/Xn), a typo: docs/method.md).
struct LabSpace {
  static constexpr const char* name = "lab";
  static constexpr std::array<const char*, 3> channels{"l", "a", "b"};
  static constexpr double white_x = 0.950456, white_y = 1.0, white_z = 1.088754;
  static constexpr double epsilon = 0.008856;
  static constexpr double kappa = 903.3;

  static double f(double c) {
    return c > epsilon ? std::cbrt(c) : (kappa * c + 16.0) / 116.0;
  }  // (2.8)

  static ColorTriplet convert(double r, double g, double b) {
    const ColorTriplet xyz = rgb_to_xyz(r, g, b);
    const double fx = f(xyz[0] / white_x), fy = f(xyz[1] / white_y), fz = f(xyz[2] / white_z);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
  }

  /// The planes' values of `n` 8-bit BGR pixels at `bgr`: convert's, as float, with the cube
  /// root of a Newton iteration of our own instead of std::cbrt (no division, four pixels at a
  /// time with AVX2): of the 3 x 2^24 values of all colors, 161 differ from convert's (158 a* or
  /// b* of greys near 0 by less than 2.5e-13, 3 by one unit in the last place of the float), the
  /// others are equal (docs/features.md).
  static void convert_row(const std::uint8_t* bgr, int n, float* l, float* a, float* b);
};

}  // namespace handseg

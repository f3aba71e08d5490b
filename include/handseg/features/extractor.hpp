#pragma once
// Extractor: features written outside the library (docs/custom-features.md). An extractor
// prepares float planes of a frame, from its color, depth and the built-in planes it asks for;
// each of its features is one of its planes read at the pixel or a neighbour. Such features
// compose with the 229 of (3.21): they train, are saved in the model file under the
// extractor's name and version with its parameters, load through an ExtractorCatalog, and
// segment on the same traversal as the built-in plane samples. Extractor is the run-time form of
// the extractor concept (features/extractor_of.hpp): a plain class with these methods is an
// extractor too, composed at compile time in a FeatureSet and made an Extractor by
// make_extractor.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "handseg/core/frame.hpp"
#include "handseg/features/prepared_frame.hpp"

namespace handseg {

/// What an extractor's feature reads: plane `plane` of the extractor (0 .. plane_count() - 1)
/// at (x + dx, y + dy), the frame's edge replicated. Offsets reach at most kPlaneBorder pixels;
/// values from farther away are computed into a plane by prepare().
struct ExtractorFeature {
  std::size_t plane = 0;
  int dx = 0;
  int dy = 0;
};

/// What an extractor's prepare() reads and writes.
class ExtractorPlanes {
 public:
  /// Made by the library: `prepared` holds the inputs and, created, the extractor's planes
  /// from `first_plane` on.
  ExtractorPlanes(const Frame& frame, PreparedFrame& prepared, cv::Rect area,
                  std::uint16_t first_plane, std::size_t count, int threads)
      : frame_(frame),
        prepared_(prepared),
        area_(area),
        first_(first_plane),
        count_(count),
        threads_(threads) {}

  /// The frame being prepared.
  const Frame& frame() const { return frame_; }
  /// Where the planes must hold values; values outside it are never read. Inputs hold values
  /// here too: an extractor that reads a neighbourhood replicates this area's edge.
  cv::Rect area() const { return area_; }
  /// The thread count the caller asked for (0: the machine's), for parallel_for.
  int threads() const { return threads_; }
  /// A built-in plane (plane::rgb + c, plane::gabor + k, ...) the extractor lists in inputs().
  const cv::Mat& input(std::uint16_t id) const;
  /// The extractor's own plane `k`: CV_32F of the frame's size, to be filled over area().
  /// Planes are made before prepare() is called, so any thread may fill any of them.
  cv::Mat& output(std::size_t k) const;

 private:
  const Frame& frame_;
  PreparedFrame& prepared_;
  cv::Rect area_;
  std::uint16_t first_;
  std::size_t count_;
  int threads_;
};

/// The interface of an extractor. Its methods are const and must be safe to call from several
/// threads at once, as the Segmenter's are.
class Extractor {
 public:
  virtual ~Extractor() = default;

  /// Saved in the model file; a program loading the model finds the extractor by it. Letters,
  /// digits and '_' only.
  virtual std::string name() const = 0;
  /// Saved with the name: a change of what the features compute changes the version.
  virtual std::uint32_t version() const = 0;
  /// Saved with the name and version (any bytes), given back to the catalog's factory on load.
  virtual std::string parameters() const { return {}; }

  /// The number of planes prepare() writes, and of features.
  virtual std::size_t plane_count() const = 0;
  virtual std::size_t size() const = 0;
  /// Feature `k`'s name ("name.k" unless given; unique within the extractor).
  virtual std::string feature_name(std::size_t k) const { return name() + "." + std::to_string(k); }
  /// Feature `k`'s plane and offset (default: plane k at the pixel).
  virtual ExtractorFeature feature(std::size_t k) const { return {k, 0, 0}; }
  /// Whether the features read depth: a model using one gives 0 votes where depth is invalid.
  virtual bool uses_depth() const { return false; }
  /// How far from a pixel prepare() reads (pixels): planes over an area are computed over the
  /// area grown by this much, so a RoI's values equal the whole frame's.
  virtual int reach() const { return 0; }
  /// The built-in planes prepare() reads (prepared before it).
  virtual PlaneMask inputs() const { return {}; }

  /// Fills every output plane over `planes.area()`.
  virtual void prepare(const ExtractorPlanes& planes) const = 0;
};

}  // namespace handseg

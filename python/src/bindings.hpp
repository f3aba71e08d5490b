#pragma once
// The parts of the Python module `handseg._handseg`, one per file, and the numpy <-> cv::Mat
// conversions they share.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

#include "handseg/core/frame.hpp"

namespace handseg::python {

namespace py = pybind11;

/// A frame and the numpy arrays it views (kept alive as long as the frame).
struct PyFrame {
  Frame frame;
  py::object color_owner;
  py::object depth_owner;
};

/// A numpy array that shares the Mat's pixels, kept alive by `base` (an object that holds the
/// Mat) or, without one, by a reference to the Mat.
py::array to_numpy(const cv::Mat& mat, py::handle base = py::handle());

void bind_frames(py::module_& m);
void bind_models(py::module_& m);
void bind_forest(py::module_& m);

}  // namespace handseg::python

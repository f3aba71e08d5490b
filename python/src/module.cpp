// The Python module `handseg._handseg`; `handseg/__init__.py` re-exports it (docs/python.md).

#include "bindings.hpp"

#include "handseg/core/error.hpp"

namespace handseg::python {

py::array to_numpy(const cv::Mat& mat, py::handle base) {
  const auto depth = mat.depth();
  const py::dtype dtype =
      depth == CV_8U    ? py::dtype::of<std::uint8_t>()
      : depth == CV_16U ? py::dtype::of<std::uint16_t>()
      : depth == CV_32F
          ? py::dtype::of<float>()
          : throw Error("internal: no numpy type for " + cv::typeToString(mat.type()));
  std::vector<py::ssize_t> shape{mat.rows, mat.cols},
      strides{static_cast<py::ssize_t>(mat.step[0]), static_cast<py::ssize_t>(mat.elemSize())};
  if (mat.channels() > 1) {
    shape.push_back(mat.channels());
    strides.push_back(static_cast<py::ssize_t>(mat.elemSize1()));
  }
  if (base) return py::array(dtype, shape, strides, mat.data, base);
  auto* owner = new cv::Mat(mat);  // shares the pixels; freed with the array
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  return py::array(dtype, shape, strides, owner->data, free_when_done);
}

}  // namespace handseg::python

PYBIND11_MODULE(_handseg, m) {
  namespace py = pybind11;
  m.doc() =
      "Hand segmentation on RGB-D images with a random forest (compiled part of the handseg "
      "package)";
  // A ValueError, so that code catching bad input the Python way catches the library's too.
  py::register_exception<handseg::Error>(m, "Error", PyExc_ValueError);
  handseg::python::bind_frames(m);
  handseg::python::bind_models(m);
  handseg::python::bind_forest(m);
}

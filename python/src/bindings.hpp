#pragma once
// The parts of the Python module `handseg._handseg`, one per file, and the numpy <-> cv::Mat
// conversions they share.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

#include "handseg/core/frame.hpp"
#include "handseg/forest/importance.hpp"
#include "handseg/io/model_file.hpp"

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

/// A model's out-of-bag permutation importance (2.20) per forest column, or None.
py::object importance_array(const Importance& importance);

/// What both kinds of model offer: their forest's size, how they were trained, and their file's
/// bytes (`read` parses them: deserialize_model or deserialize_tabular_model).
template <class M, class Read>
void bind_model_file(py::class_<M>& model, Read read) {
  model.def_property_readonly("trees", [](const M& m) { return m.forest.tree_count(); })
      .def_property_readonly("nodes", [](const M& m) { return m.forest.node_count(); })
      .def_property_readonly(
          "oob_accuracy", [](const M& m) { return m.training.oob_accuracy; },
          "the out-of-bag accuracy of the majority vote, measured in training")
      .def_property_readonly(
          "importance", [](const M& m) { return importance_array(m.importance); },
          "the out-of-bag permutation importance (2.20) per forest column, or None")
      .def("to_bytes", [](const M& m) { return py::bytes(serialize_model(m)); })
      .def_static("from_bytes", [read](py::bytes b) { return read(std::string(b), "bytes"); })
      .def(
          "save", [](const M& m, const std::string& path) { save_model(m, path); }, py::arg("path"),
          "writes the model file (to a temporary name, then renamed)")
      .def("describe", [](const M& m) { return describe_model(m); })
      .def(py::pickle([](const M& m) { return py::bytes(serialize_model(m)); },
                      [read](py::bytes b) { return read(std::string(b), "pickle"); }));
}

void bind_frames(py::module_& m);
void bind_models(py::module_& m);
void bind_forest(py::module_& m);

}  // namespace handseg::python

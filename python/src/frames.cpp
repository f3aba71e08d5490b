// handseg.Frame: a frame from numpy arrays, viewed without copying where the layout allows.

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "handseg/core/frame_buffers.hpp"

namespace handseg::python {
namespace {

ColorFormat color_format(const std::string& order) {
  if (order == "bgr") return ColorFormat::Bgr8;
  if (order == "rgb") return ColorFormat::Rgb8;
  if (order == "bgra") return ColorFormat::Bgra8;
  if (order == "rgba") return ColorFormat::Rgba8;
  throw Error("color_order must be 'bgr', 'rgb', 'bgra' or 'rgba'; got '" + order + "'");
}

std::string shape_of(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) out += (i ? ", " : "") + std::to_string(a.shape(i));
  return out + ")";
}

// Pixels must be packed within a row (any row stride is fine); other layouts are copied once.
py::array row_strided(py::array a, std::size_t pixel_bytes) {
  const bool packed = a.ndim() >= 2 && a.strides(0) > 0 &&
                      a.strides(1) == static_cast<py::ssize_t>(pixel_bytes) &&
                      (a.ndim() == 2 || a.strides(2) == static_cast<py::ssize_t>(a.itemsize()));
  if (packed) return a;
  return py::module_::import("numpy").attr("ascontiguousarray")(a);
}

// An image argument as an array; None (what cv2.imread returns for a file it cannot read) and
// other objects are a TypeError that names them, instead of pybind11's list of overloads.
py::array image_argument(const py::object& image, const char* name) {
  if (image.is_none())
    throw py::type_error(
        std::string(name) +
        " is None (did cv2.imread fail to read the file? it returns None for a missing one)");
  if (!py::isinstance<py::array>(image))
    throw py::type_error(std::string(name) + " must be a numpy array; got " +
                         std::string(py::str(py::type::of(image).attr("__name__"))));
  return py::reinterpret_borrow<py::array>(image);
}

// Float depth is metres. Depth in millimetres given as float32 (a common slip) would put every
// pixel beyond any camera's range and segment nothing, silently: values past 20 m are refused.
void check_float_depth_is_metres(const py::array& depth) {
  const auto rows = depth.shape(0), cols = depth.shape(1);
  float largest = 0;
  for (py::ssize_t y = 0; y < rows; ++y) {
    const auto* row = reinterpret_cast<const float*>(static_cast<const char*>(depth.data()) +
                                                     y * depth.strides(0));
    for (py::ssize_t x = 0; x < cols; ++x)
      if (std::isfinite(row[x])) largest = std::max(largest, row[x]);
  }
  if (largest > 20.0f)
    throw Error("depth is float32, which is read as metres, but its values reach " +
                std::to_string(largest) +
                ": that looks like millimetres; divide by 1000, or give uint16 millimetres");
}

PyFrame make_frame(py::object color_object, py::object depth_object, std::optional<double> fx,
                   std::optional<double> fy, std::optional<double> cx, std::optional<double> cy,
                   const std::optional<std::string>& color_order_given, double depth_scale) {
  py::array color = image_argument(color_object, "color"),
            depth = image_argument(depth_object, "depth");
  if (!color_order_given)
    throw py::type_error(
        "color_order is required: 'bgr' (cv2.imread), 'rgb' (PIL, matplotlib, most camera SDKs), "
        "'bgra' or 'rgba'");
  const std::string& color_order = *color_order_given;
  const ColorFormat format = color_format(color_order);
  const int channels = format == ColorFormat::Bgr8 || format == ColorFormat::Rgb8 ? 3 : 4;
  if (color.ndim() != 3 || color.shape(2) != channels ||
      !color.dtype().is(py::dtype::of<std::uint8_t>()))
    throw Error("color must be an H x W x " + std::to_string(channels) +
                " uint8 array for color_order '" + color_order + "'; got shape " + shape_of(color) +
                " of " + std::string(py::str(color.dtype())));
  const bool metres = depth.dtype().is(py::dtype::of<float>());
  if (depth.ndim() != 2 || !(metres || depth.dtype().is(py::dtype::of<std::uint16_t>())))
    throw Error(
        "depth must be an H x W uint16 array (units of depth_scale metres) or float32 array "
        "(metres); got " +
        std::to_string(depth.ndim()) + " dimensions of " + std::string(py::str(depth.dtype())));
  for (const py::array* a : {&color, &depth})
    for (py::ssize_t k = 0; k < 2; ++k)
      if (a->shape(k) > kMaxBufferSide)
        throw Error(std::string(a == &color ? "color" : "depth") + ": the frame's size " +
                    shape_of(*a) + " exceeds " + std::to_string(kMaxBufferSide) + " pixels a side");
  color = row_strided(color, static_cast<std::size_t>(channels));
  depth = row_strided(depth, static_cast<std::size_t>(depth.itemsize()));
  if (metres) check_float_depth_is_metres(depth);
  ColorBuffer c;
  c.data = color.data();
  c.width = static_cast<int>(color.shape(1));
  c.height = static_cast<int>(color.shape(0));
  c.stride_bytes = static_cast<std::size_t>(color.strides(0));
  c.format = format;
  DepthBuffer d;
  d.data = depth.data();
  d.width = static_cast<int>(depth.shape(1));
  d.height = static_cast<int>(depth.shape(0));
  d.stride_bytes = static_cast<std::size_t>(depth.strides(0));
  d.format = metres ? DepthFormat::F32Metres : DepthFormat::U16;
  d.metres_per_unit = depth_scale;
  d.registered_to_color = true;  // documented: numpy frames must be registered
  Intrinsics k;
  if (fx) {
    k.fx = *fx;
    k.fy = fy.value_or(*fx);
  } else if (fy) {
    throw Error("give fx with fy");
  }
  k.cx = cx;
  k.cy = cy;
  PyFrame out{frame_from_buffers(c, d, k, "frame"), py::none(), py::none()};
  // Keep what the frame views alive; converted images own their pixels.
  if (out.frame.color.data == c.data) out.color_owner = color;
  if (out.frame.depth.data == d.data) out.depth_owner = depth;
  return out;
}

// The frame's color or depth as a read-only numpy view: the frame may view the caller's array
// (a bytes object, a read-only mmap), and a frame is not for writing into.
py::array view_of(const py::object& self, bool color) {
  const PyFrame& f = self.cast<const PyFrame&>();
  py::array view = to_numpy(color ? f.frame.color : f.frame.depth, self);
  view.attr("flags").attr("writeable") = false;
  return view;
}

}  // namespace

void bind_frames(py::module_& m) {
  py::class_<PyFrame>(m, "Frame", R"doc(
An RGB-D frame: color, depth registered to it, and the color camera's focal length.

Frame(color, depth, fx=None, fy=None, cx=None, cy=None, *, color_order, depth_scale=0.001)

color: H x W x 3 (or x 4 for 'bgra'/'rgba') uint8 array; color_order says which: 'bgr' (OpenCV),
       'rgb' (PIL, matplotlib, most SDKs), 'bgra', 'rgba'.
depth: H x W uint16 in units of depth_scale metres (0.001: millimetres; 0 invalid), or float32
       in metres (NaN, inf and <= 0 invalid). Must be registered to the color image.
       Float depth past 20 m is refused: it is millimetres given as float32.
fx, fy: focal length in pixels (fy defaults to fx); needed by models that read depth.
BGR color and millimetre depth are viewed without copying; other layouts are converted.)doc")
      .def(py::init(&make_frame), py::arg("color"), py::arg("depth"), py::arg("fx") = py::none(),
           py::arg("fy") = py::none(), py::arg("cx") = py::none(), py::arg("cy") = py::none(),
           py::kw_only(), py::arg("color_order") = py::none(), py::arg("depth_scale") = 0.001)
      .def_property_readonly(
          "color", [](py::object self) { return view_of(self, true); },
          "the color image as the library holds it: H x W x 3 uint8, BGR (read-only)")
      .def_property_readonly(
          "depth", [](py::object self) { return view_of(self, false); },
          "the depth as the library holds it: H x W uint16 millimetres, 0 invalid (read-only)")
      .def_property_readonly(
          "shape", [](const PyFrame& f) { return py::make_tuple(f.frame.rows(), f.frame.cols()); })
      .def_property_readonly("fx", [](const PyFrame& f) { return f.frame.intrinsics.fx; })
      .def_property_readonly("fy", [](const PyFrame& f) { return f.frame.intrinsics.fy; })
      .def("__repr__", [](const PyFrame& f) {
        return "<handseg.Frame " + std::to_string(f.frame.cols()) + "x" +
               std::to_string(f.frame.rows()) + " fx=" + std::to_string(f.frame.intrinsics.fx) +
               ">";
      });
}

}  // namespace handseg::python

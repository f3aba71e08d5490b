// The forest on numpy tables: train_forest and TabularModel.

#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/tabular_model.hpp"

namespace handseg::python {
namespace {

using Rows = py::array_t<float, py::array::c_style | py::array::forcecast>;

void check_rows(const Rows& x, std::size_t columns, const char* what) {
  if (x.ndim() != 2)
    throw Error(std::string(what) + " must be a 2-dimensional array (rows x columns)");
  if (columns != 0 && static_cast<std::size_t>(x.shape(1)) != columns)
    throw Error(std::string(what) + " has " + std::to_string(x.shape(1)) +
                " columns; the model was trained on " + std::to_string(columns));
}

TabularModel train_forest(Rows x, py::array_t<double, py::array::c_style | py::array::forcecast> y,
                          int trees, int max_depth, std::size_t min_samples_split,
                          int features_per_node, double sample_fraction, bool with_replacement,
                          std::uint64_t seed, int threads, bool importance,
                          std::optional<std::vector<std::string>> names) {
  check_rows(x, 0, "X");
  const std::size_t n = static_cast<std::size_t>(x.shape(0)),
                    d = static_cast<std::size_t>(x.shape(1));
  if (y.ndim() != 1)
    throw Error("y must be a vector of one label per row of X (" + std::to_string(n) +
                " rows); got " + std::to_string(y.ndim()) + " dimensions");
  if (static_cast<std::size_t>(y.shape(0)) != n)
    throw Error("y must hold one label per row of X (" + std::to_string(n) + "); got " +
                std::to_string(y.size()));
  if (names && names->size() != d)
    throw Error("names must name every column of X (" + std::to_string(d) + "); got " +
                std::to_string(names->size()));
  ForestParameters p;
  p.trees = trees;
  p.max_depth = max_depth;
  p.min_samples_split = min_samples_split;
  p.features_per_node = features_per_node;
  p.sample_fraction = sample_fraction;
  p.with_replacement = with_replacement;
  p.seed = seed;
  p.threads = threads;
  TabularModel model;
  {
    py::gil_scoped_release release;
    FeatureMatrix matrix(n, d);  // the trainer's column-major layout
    const float* rows = x.data();
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < d; ++c) matrix.column(c)[r] = rows[r * d + c];
    // Exactly 0 or 1, read as numbers: 256 or 0.3 are not labels of a binary forest, NaN is none.
    Labels labels(n);
    const double* given = y.data();
    for (std::size_t r = 0; r < n; ++r) {
      if (given[r] != 0.0 && given[r] != 1.0) {
        std::ostringstream v;
        v << given[r];
        throw Error("y must be 0 or 1 (the forest is binary); row " + std::to_string(r) + " is " +
                    v.str());
      }
      labels[r] = given[r] == 1.0 ? 1 : 0;
    }
    validate_training_data(matrix, labels, "X");
    std::vector<std::string> column_names;
    for (std::size_t c = 0; c < d; ++c)
      column_names.push_back(names ? (*names)[c] : "c" + std::to_string(c));
    model = tabular_model(ForestTrainer(p).train(matrix, labels,
                                                 importance ? ImportanceMeasure::OutOfBagPermutation
                                                            : ImportanceMeasure::None),
                          std::move(column_names), p, "handseg.train_forest");
  }
  return model;
}

}  // namespace

py::object importance_array(const Importance& importance) {
  if (importance.empty()) return py::none();
  return py::array_t<double>(static_cast<py::ssize_t>(importance.normalized.size()),
                             importance.normalized.data());
}

void bind_forest(py::module_& m) {
  m.def("train_forest", &train_forest, py::arg("X"), py::arg("y"), py::kw_only(),
        py::arg("trees") = 60, py::arg("max_depth") = 20, py::arg("min_samples_split") = 10,
        py::arg("features_per_node") = 0, py::arg("sample_fraction") = 0.6,
        py::arg("with_replacement") = false, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("importance") = false, py::arg("names") = py::none(),
        R"doc(Trains the forest on a table: X (N x F, converted to float32), y (N labels, 0 or 1).
The defaults are the thesis's (Tab. 3.6): 60 trees of depth <= 20, nodes of >= 10 points split,
sqrt(F) features tried per node (features_per_node=0), 60 % of the points per tree drawn without
replacement. importance=True also computes the out-of-bag permutation importance (2.20).
The same data, parameters and seed give the same model, whatever the thread count.)doc");

  py::class_<TabularModel> model(
      m, "TabularModel",
      "A forest trained on a table (train_forest, handseg forest train): every column a feature.");
  model
      .def_property_readonly(
          "kind", [](const TabularModel&) { return "tabular"; },
          "'tabular' (a handseg.Model, which segments RGB-D frames, says 'hand')")
      .def_property_readonly(
          "feature_names", [](const TabularModel& self) { return self.column_names; },
          "the name of each column, in order");
  bind_model_file(model, [](const std::string& bytes, const char* what) {
    return deserialize_tabular_model(bytes, what);
  });
  model.def(
      "votes_of_rows",
      [](const TabularModel& self, Rows x, int threads) {
        const Forest& forest = self.forest;
        check_rows(x, forest.feature_count(), "X");
        py::array_t<std::uint8_t> out(x.shape(0));
        {
          py::gil_scoped_release release;
          forest.votes_of_rows(x.data(), static_cast<std::size_t>(x.shape(0)), out.mutable_data(),
                               threads);
        }
        return out;
      },
      py::arg("X"), py::arg("threads") = 0, "trees voting 1 per row of X (N uint8)");
  model.def(
      "probabilities_of_rows",
      [](const TabularModel& self, Rows x, int threads) {
        const Forest& forest = self.forest;
        check_rows(x, forest.feature_count(), "X");
        py::array_t<float> out(x.shape(0));
        {
          py::gil_scoped_release release;
          forest.probabilities_of_rows(x.data(), static_cast<std::size_t>(x.shape(0)),
                                       out.mutable_data(), threads);
        }
        return out;
      },
      py::arg("X"), py::arg("threads") = 0,
      "the mean over trees of the leaves' share of class 1, per row (N float32)");
}

}  // namespace handseg::python

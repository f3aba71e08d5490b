// handseg forest train | predict | importance: the forest on tabular data.

#include <cstdio>

#include "cli.hpp"
#include "usage.hpp"
#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/model_file.hpp"
#include "handseg/pipeline/tabular_model.hpp"
#include "table_io.hpp"

namespace handseg::cli {
namespace {

bool is_npy(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".npy";
}

ForestParameters forest_parameters(const Arguments& a) {
  ForestParameters p;
  p.trees = static_cast<int>(a.integer("trees", p.trees));
  p.max_depth = static_cast<int>(a.integer("depth", p.max_depth));
  p.min_samples_split =
      static_cast<std::size_t>(a.integer("min-split", static_cast<long long>(p.min_samples_split)));
  p.features_per_node = static_cast<int>(a.integer("mtry", 0));
  p.sample_fraction = a.number("fraction", p.sample_fraction);
  p.with_replacement = a.has("replacement");
  p.seed = static_cast<std::uint64_t>(a.integer("seed", static_cast<long long>(p.seed)));
  p.threads = static_cast<int>(a.integer("threads", 0));
  return p;
}

int train(const Arguments& a) {
  if (a.positional().size() != 2)
    throw UsageError("give the training data: handseg forest train DATA");
  if (!a.has("labels")) throw UsageError("give --labels COLUMN (CSV) or --labels LABELS.npy");
  if (!a.has("model")) throw UsageError("give --model FILE to write the model to");
  const std::string data = a.positional()[1];
  Terminal terminal(a.has("quiet"));
  const ForestParameters p = forest_parameters(a);
  const ForestTrainer trainer(p, terminal.log(), terminal.progress());
  const ImportanceMeasure importance =
      a.has("importance") ? ImportanceMeasure::OutOfBagPermutation : ImportanceMeasure::None;
  TrainingResult result;
  std::vector<std::string> names;
  if (is_npy(data)) {
    const BinnedMatrix x = read_npy_binned(data, binning_for(p), p.threads);
    const Labels y = read_labels(a.get("labels"), x.rows());
    for (std::size_t c = 0; c < x.cols(); ++c) names.push_back("c" + std::to_string(c));
    result = trainer.train(x, y, importance);
  } else {
    Table table = read_csv(data, a.get("labels"));
    names = table.names;
    result = trainer.train(table.values, table.labels, importance);
  }
  const std::size_t points = result.points;
  const double seconds = result.seconds;
  const TabularModel model =
      tabular_model(std::move(result), std::move(names), p, "handseg forest train " + data);
  save_model(model, a.get("model"));
  std::fprintf(stderr,
               "trained %zu trees (%zu nodes) on %zu points in %.1f s; out-of-bag accuracy %.2f "
               "%%\nwrote %s\n",
               model.forest.tree_count(), model.forest.node_count(), points, seconds,
               100.0 * model.training.oob_accuracy, a.get("model").c_str());
  return 0;
}

int predict(const Arguments& a) {
  if (a.positional().size() != 3)
    throw UsageError("give a model and the data: handseg forest predict MODEL DATA");
  if (!a.has("out"))
    throw UsageError(
        "give --out VOTES.csv or --out VOTES.npy (or PROBABILITIES with --probabilities)");
  const TabularModel model = load_tabular_model(a.positional()[1]);
  const std::string data = a.positional()[2];
  const int threads = static_cast<int>(a.integer("threads", 0));
  const bool soft = a.has("probabilities");
  FeatureMatrix x;
  if (is_npy(data)) {  // streamed: rows straight from the file to the trees, never transposed
    const NpyInfo info = read_npy_header(data);
    if (info.cols != model.forest.feature_count())
      throw Error(data + ": " + std::to_string(info.cols) + " columns, the model was trained on " +
                  std::to_string(model.forest.feature_count()));
    if (soft) {
      std::vector<float> probabilities(info.rows, 0.f);
      for_npy_chunks(
          data, 1 << 16,
          [&](std::size_t first, std::size_t count, const float* rows) {
            model.forest.probabilities_of_rows(rows, count, probabilities.data() + first, threads);
          },
          threads);
      write_probabilities(a.get("out"), probabilities);
      return 0;
    }
    std::vector<std::uint8_t> votes(info.rows, 0);
    for_npy_chunks(
        data, 1 << 16,
        [&](std::size_t first, std::size_t count, const float* rows) {
          model.forest.votes_of_rows(rows, count, votes.data() + first, threads);
        },
        threads);
    write_votes(a.get("out"), votes);
    return 0;
  } else {
    // Columns by name, so a label column or a different order does no harm.
    Table table = read_csv(data, "");
    x = FeatureMatrix(table.values.rows, model.column_names.size());
    for (std::size_t j = 0; j < model.column_names.size(); ++j) {
      const std::string& wanted = model.column_names[j];
      std::size_t found = table.names.size();
      for (std::size_t c = 0; c < table.names.size(); ++c)
        if (table.names[c] == wanted) found = c;
      if (found == table.names.size())
        throw Error(data + ": the model needs a column named '" + wanted + "'");
      std::copy(table.values.column(found), table.values.column(found) + x.rows, x.column(j));
    }
  }
  if (x.cols != model.forest.feature_count())
    throw Error(data + ": " + std::to_string(x.cols) + " columns, the model was trained on " +
                std::to_string(model.forest.feature_count()));
  validate_training_data(x, Labels(x.rows, 0), data);
  if (soft)
    write_probabilities(a.get("out"), model.forest.probabilities(x, threads));
  else
    write_votes(a.get("out"), model.forest.votes(x, threads));
  return 0;
}

int importance(const Arguments& a) {
  if (a.positional().size() != 2) throw UsageError("give a model: handseg forest importance MODEL");
  // Either kind of model: a segmentation model's columns are features of its space.
  const std::string path = a.positional()[1];
  std::vector<std::uint16_t> index;
  std::vector<std::string> names;
  Importance importance;
  if (model_file_kind(path) == ModelKind::Tabular) {
    TabularModel model = load_tabular_model(path);
    for (std::size_t c = 0; c < model.column_names.size(); ++c)
      index.push_back(static_cast<std::uint16_t>(c));
    names = std::move(model.column_names);
    importance = std::move(model.importance);
  } else {
    const Model model = load_model(path);
    index = model.selected;
    for (const auto i : model.selected) names.push_back(model.features.name(i));
    importance = model.importance;
  }
  if (importance.empty())
    throw Error(path + ": the model has no importance (train with --importance)");
  std::printf("rank,index,name,importance,scaled_percent,spread\n");
  std::size_t rank = 0;
  for (auto j : importance.top(importance.normalized.size()))
    std::printf("%zu,%u,\"%s\",%.6g,%.3f,%.6g\n", ++rank, unsigned(index[j]), names[j].c_str(),
                importance.normalized[j], importance.scaled[j], importance.spread[j]);
  return 0;
}

}  // namespace

int run_forest(const std::vector<std::string>& args) {
  const Arguments a(args, usage::forest);  // every subcommand's options; each allows its own below
  if (a.positional().empty()) throw UsageError("give a subcommand: train, predict or importance");
  const std::string what = a.positional()[0];
  if (what == "train") {
    a.allow_only({"labels", "model", "trees", "depth", "min-split", "mtry", "fraction",
                  "replacement", "seed", "threads", "importance", "quiet"});
    return train(a);
  }
  if (what == "predict") {
    a.allow_only({"out", "threads", "probabilities"});
    return predict(a);
  }
  if (what == "importance") {
    a.allow_only({});
    return importance(a);
  }
  throw UsageError("unknown subcommand '" + what + "' (train, predict or importance)");
}

}  // namespace handseg::cli

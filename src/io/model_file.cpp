// Model file reading and writing (docs/model-format.md). All numbers little-endian.

#include "handseg/io/model_file.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "handseg/core/atomic_file.hpp"
#include "handseg/core/error.hpp"

namespace handseg {
namespace {

static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE 754 floats expected");

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(T value) {
    static_assert(std::is_arithmetic<T>::value, "numbers only");
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes_.append(raw, sizeof(T));  // x86-64 and AArch64 are little-endian
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes_ += s;
  }
  /// Raw bytes: arrays whose memory layout is their file layout.
  void put_bytes(const void* data, std::size_t n) {
    bytes_.append(static_cast<const char*>(data), n);
  }
  std::string& bytes() { return bytes_; }

  // The description's side of writing (payload_of() below): each field put as `Stored`, counts as
  // u64, checks skipped (a model is written as it is).
  static constexpr bool reading = false;
  template <class Stored, class T>
  void field(const T& value, const char*) {
    put<Stored>(static_cast<Stored>(value));
  }
  void flag(const bool& value, const char*, const std::string&) {
    put<std::uint8_t>(value ? 1 : 0);
  }
  void text(const std::string& s, const char*) { put_string(s); }
  void size(const std::size_t& n, const char*, std::size_t, std::size_t) { put<std::uint64_t>(n); }
  template <class List>
  void count(const List& list, const char*, std::size_t, std::size_t) {
    put<std::uint64_t>(list.size());
  }
  void check(bool, const std::string&) const {}

 private:
  std::string bytes_;
};

// A tree's nodes are stored as their memory holds them, field after field in little-endian
// order: threshold (float), right (u32), feature (u16), bin (u16). So they are read and written
// as one block.
static_assert(sizeof(TreeNode) == 12 && offsetof(TreeNode, threshold) == 0 &&
                  offsetof(TreeNode, right) == 4 && offsetof(TreeNode, feature) == 8 &&
                  offsetof(TreeNode, bin) == 10,
              "TreeNode's layout is the model file's node layout");

class Reader {
 public:
  Reader(const std::string& bytes, std::size_t begin, std::size_t end, const std::string& what)
      : bytes_(bytes), at_(begin), end_(end), what_(what) {}

  template <class T>
  T get(const char* field) {
    need(sizeof(T), field);
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string get_string(const char* field) {
    const auto size = get<std::uint32_t>(field);
    need(size, field);
    std::string s = bytes_.substr(at_, size);
    at_ += size;
    return s;
  }
  void get_bytes(void* out, std::size_t n, const char* field) {
    need(n, field);
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  /// A count that must fit the remaining bytes at `item_bytes` each (guards huge allocations).
  std::size_t get_count(const char* field, std::size_t item_bytes, std::size_t limit) {
    const auto count = get<std::uint64_t>(field);
    if (count > limit || count * item_bytes > end_ - at_)
      detail::fail(what_, ": corrupted: ", field, " count ", count, " at byte ", at_ - 8,
                   " is impossible");
    return static_cast<std::size_t>(count);
  }
  void fail_at(const std::string& message) const {
    detail::fail(what_, ": corrupted at byte ", at_, ": ", message);
  }
  bool done() const { return at_ == end_; }
  std::size_t at() const { return at_; }

  // The description's side of reading (payload_of() below): each field got as `Stored`, counts
  // bounded by the bytes left, every check made.
  static constexpr bool reading = true;
  template <class Stored, class T>
  void field(T& value, const char* name) {
    value = static_cast<T>(get<Stored>(name));
  }
  void flag(bool& value, const char* name, const std::string& not_a_flag) {
    const auto v = get<std::uint8_t>(name);
    if (v > 1) fail_at(not_a_flag);
    value = v == 1;
  }
  void text(std::string& s, const char* name) { s = get_string(name); }
  void size(std::size_t& n, const char* name, std::size_t item_bytes, std::size_t limit) {
    n = get_count(name, item_bytes, limit);
  }
  template <class List>
  void count(List& list, const char* name, std::size_t item_bytes, std::size_t limit) {
    list.resize(get_count(name, item_bytes, limit));
  }
  void check(bool ok, const std::string& message) const {
    if (!ok) fail_at(message);
  }

 private:
  void need(std::size_t n, const char* field) const {
    if (end_ - at_ < n)
      detail::fail(what_, ": corrupted: the payload ends at byte ", end_, " while reading ", field,
                   " (", n, " bytes at byte ", at_, ")");
  }
  const std::string& bytes_;
  std::size_t at_;
  std::size_t end_;
  const std::string& what_;
};

// Each section of the payload (docs/model-format.md) is described once, for writing and for
// reading: `Io` is Writer or Reader, and the described value is const when writing. So the
// writer and the reader cannot drift apart.

template <class Io, class P>
void parameters_section(Io& io, P& p) {
  io.template field<std::int32_t>(p.trees, "parameters.trees");
  io.template field<std::int32_t>(p.max_depth, "parameters.max_depth");
  io.template field<std::uint64_t>(p.min_samples_split, "parameters.min_samples_split");
  io.template field<std::int32_t>(p.features_per_node, "parameters.features_per_node");
  io.template field<double>(p.sample_fraction, "parameters.sample_fraction");
  io.template field<std::uint8_t>(p.with_replacement, "parameters.with_replacement");
  io.template field<std::uint64_t>(p.seed, "parameters.seed");
  io.template field<std::uint64_t>(p.binning.max_bins, "parameters.max_bins");
  io.template field<std::uint64_t>(p.binning.subsample, "parameters.binning_subsample");
  io.template field<std::uint64_t>(p.importance_max_oob, "parameters.importance_max_oob");
}

template <class Io, class List>
void doubles(Io& io, List& values, const char* name) {
  io.count(values, name, 8, 1u << 20);
  for (auto& v : values) io.template field<double>(v, name);
}

// A forest's selected features; `which` ("" or "no-depth ") names it in messages.
template <class Io, class List>
void selection(Io& io, List& selected, std::size_t space_size, const std::string& which) {
  const std::string field = which + "selected features";
  io.count(selected, field.c_str(), 2, 1u << 16);
  io.check(!selected.empty(), "the model's " + which + "forest selects no features");
  for (auto& i : selected) {
    io.template field<std::uint16_t>(i, "selected feature");
    io.check(i < space_size,
             which + "selected feature " + std::to_string(i) + " is outside the feature space");
  }
}

// A chosen threshold: -1 on disk when there is none.
template <class Io, class Threshold>
void threshold(Io& io, Threshold& t) {
  const std::int32_t written = t.value_or(-1);
  std::int32_t v = written;
  io.template field<std::int32_t>(v, "skin threshold");
  io.check(v >= -1 && v <= 255,  // votes are 8 bits
           "a skin threshold of " + std::to_string(v) + " votes is outside [-1, 255]");
  if constexpr (Io::reading) {
    if (v >= 0) t = v;
  }
}

void put_forest(Writer& w, const Forest& forest) {
  w.put<std::uint64_t>(forest.feature_count());
  w.put<std::uint64_t>(forest.tree_count());
  for (const auto& tree : forest.trees()) {
    w.put<std::uint64_t>(tree.nodes.size());
    w.put_bytes(tree.nodes.data(), tree.nodes.size() * sizeof(TreeNode));
  }
}

// A forest on `columns` columns; `which` ("" or "no-depth ") names it in messages.
Forest get_forest(Reader& r, std::size_t columns, const std::string& which) {
  const auto feature_count = r.get<std::uint64_t>("forest feature count");
  if (feature_count != columns)
    r.fail_at("the " + which + "forest's feature count differs from the selection");
  std::vector<Tree> trees(r.get_count("trees", 8, 255));
  for (std::size_t t = 0; t < trees.size(); ++t) {
    auto& nodes = trees[t].nodes;
    nodes.resize(r.get_count("tree nodes", 12, 1u << 30));
    if (nodes.empty()) r.fail_at(which + "tree " + std::to_string(t) + " has no nodes");
    r.get_bytes(nodes.data(), nodes.size() * sizeof(TreeNode), "tree nodes");
    // The nodes must be one tree in depth-first order (left child i + 1, the right child where
    // the left subtree ends): walked in that order, every node is reached once, in index order,
    // and no deeper than the format's limit. Linear, and it rules out shared subtrees and cycles.
    const std::string tree = which + "tree " + std::to_string(t);
    std::vector<std::pair<std::uint32_t, int>> stack{{0u, 0}};
    std::size_t expected = 0;
    while (!stack.empty()) {
      const auto [i, depth] = stack.back();
      stack.pop_back();
      const std::string node = tree + " node " + std::to_string(i);
      if (i != expected)
        r.fail_at(node + " is reached out of depth-first order: the nodes are not a tree");
      ++expected;
      if (depth > kMaxTreeDepth)
        r.fail_at(node + " lies deeper than " + std::to_string(kMaxTreeDepth));
      const TreeNode& n = nodes[i];
      if (n.is_leaf()) {
        if (n.right > 1) r.fail_at(node + ": leaf class is not 0 or 1");
        if (!(n.skin_share() >= 0.f && n.skin_share() <= 1.f))
          r.fail_at(node + ": leaf skin share is not in [0, 1]");
        continue;
      }
      if (n.feature >= feature_count || i + 1 >= nodes.size() || n.right <= i + 1 ||
          n.right >= nodes.size() || !std::isfinite(n.threshold))
        r.fail_at(node + " has an invalid feature, threshold or child");
      stack.push_back({n.right, depth + 1});
      stack.push_back({i + 1, depth + 1});
    }
    if (expected != nodes.size())
      r.fail_at(tree + ": " + std::to_string(nodes.size() - expected) +
                " of its nodes are not reached from the root");
  }
  return Forest(std::move(trees), static_cast<std::size_t>(feature_count));
}

template <class Io, class F>
void forest_section(Io& io, F& forest, std::size_t columns, const std::string& which) {
  if constexpr (Io::reading)
    forest = get_forest(io, columns, which);
  else
    put_forest(io, forest);
}

// The payload's first field: the kind of model (deserialize_* have checked it with model_kind).
template <class Io>
void kind_field(Io& io, ModelKind kind) {
  auto stored = static_cast<std::uint8_t>(kind);
  io.template field<std::uint8_t>(stored, "feature space kind");
  io.check(stored == static_cast<std::uint8_t>(kind), "the feature space kind changed");
}

// The feature space of a model file of `version` (what each version adds: model_file.hpp).
template <class Io, class Space>
void feature_space_section(Io& io, Space& s, std::uint32_t version) {
  io.template field<double>(s.gabor.sigma_start, "gabor.sigma_start");
  io.check(s.gabor.sigma_start > 0 && s.gabor.sigma_start <= kMaxGaborSigmaStart,
           "gabor.sigma_start is not in (0, " + std::to_string(kMaxGaborSigmaStart) + "]");
  io.template field<double>(s.gabor.gamma, "gabor.gamma");
  io.check(s.gabor.gamma > 0 && s.gabor.gamma <= kMaxGaborGamma,
           "gabor.gamma is not in (0, " + std::to_string(kMaxGaborGamma) + "]");
  io.template field<std::int32_t>(s.gabor.half_size, "gabor.half_size");
  io.check(s.gabor.half_size >= 1 && s.gabor.half_size <= kMaxGaborHalfSize,
           "gabor.half_size " + std::to_string(s.gabor.half_size) + " is not in [1, " +
               std::to_string(kMaxGaborHalfSize) + "]");
  io.template field<std::uint64_t>(s.depth.count, "depth.count");
  io.template field<std::uint8_t>(s.depth.distribution, "depth.distribution");
  const auto distribution = static_cast<std::uint8_t>(s.depth.distribution);
  io.check(distribution <= 2, "unknown offset distribution " + std::to_string(distribution));
  io.template field<std::uint64_t>(s.depth.seed, "depth.seed");
  io.count(s.probe_pairs, "probe pairs", 16, 1u << 16);
  for (auto& p : s.probe_pairs)
    for (auto* c : {&p.u[0], &p.u[1], &p.v[0], &p.v[1]}) {
      io.template field<float>(*c, "probe pair");
      io.check(std::abs(*c) <= kMaxProbeOffset,
               "a probe pair's offset is not a number within +-100000 px*m");
    }
  io.check(s.probe_pairs.size() == s.depth.count, "probe pair count differs from depth.count");
  if (version >= 3) {
    io.template field<double>(s.reference_focal_px, "depth.reference_focal_px");
    io.check(s.reference_focal_px >= 1.0 && s.reference_focal_px <= 1e5,
             "the probes' reference focal length is not in [1, 100000] px");
  }
  if (version >= 4) {  // versions 5 to 7 list them even when there is none
    // The smallest record: a 1-byte name, the version, empty parameters, the count, the flag.
    io.count(s.extractors, "extractors", 4 + 1 + 4 + 4 + 8 + 1, 64);
    io.check(version != 4 || !s.extractors.empty(), "a version 4 model lists no extractor");
    std::size_t features = s.built_in_size();
    for (auto& e : s.extractors) {
      io.text(e.name, "extractor name");
      io.check(is_valid_extractor_name(e.name),
               "an extractor's name is not 1 to 64 letters, digits and '_'");
      io.template field<std::uint32_t>(e.version, "extractor version");
      io.text(e.parameters, "extractor parameters");
      io.size(e.features, "extractor features", 0, 65536);
      io.check(e.features != 0, "extractor '" + e.name + "' has no features");
      features += e.features;
      io.check(features <= 65536, "the extractors' features exceed 65536 in all");
      io.flag(e.uses_depth, "extractor uses depth",
              "extractor '" + e.name + "': its depth flag is not 0 or 1");
    }
    for (std::size_t a = 0; a < s.extractors.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        io.check(s.extractors[a].name != s.extractors[b].name,
                 "extractor '" + s.extractors[a].name + "' is listed twice");
  }
  if (version >= 6)
    io.template field<std::uint16_t>(s.depth.missing_depth_floor_mm, "depth.missing_floor_mm");
  if (version >= 7) {  // 0: none, 1: shades of gray with its norm (0 with none)
    std::uint8_t method = s.color_constancy ? 1 : 0;
    double p = s.color_constancy ? s.color_constancy->p : 0.0;
    io.template field<std::uint8_t>(method, "color constancy");
    io.template field<double>(p, "color constancy norm");
    io.check(method <= 1, "the color constancy method " + std::to_string(method) +
                              " is unknown (0 none, 1 shades of gray)");
    if constexpr (Io::reading) {
      if (method == 1) s.color_constancy = ShadesOfGray{p};  // its range is check_model's
    }
  }
  if (version >= 8)  // 0: none; its range is check_model's
    io.template field<double>(s.color_smoothing_px, "color smoothing sigma");
  if (version >= 9) {  // a flag, then the ranges (check_model's)
    bool registered = s.depth_registration.has_value();
    io.flag(registered, "depth registration flag",
            "the depth registration flag is neither 0 nor 1");
    if constexpr (Io::reading) {
      if (registered) s.depth_registration.emplace();
    }
    if (registered) {
      auto& r = *s.depth_registration;
      io.template field<std::int8_t>(r.min_dx, "depth registration min dx");
      io.template field<std::int8_t>(r.max_dx, "depth registration max dx");
      io.template field<std::int8_t>(r.min_dy, "depth registration min dy");
      io.template field<std::int8_t>(r.max_dy, "depth registration max dy");
    }
  }
}

// The importance and how the model was trained, alike in both kinds of model.
template <class Io, class I, class T>
void importance_and_training(Io& io, I& importance, T& training) {
  doubles(io, importance.normalized, "importance");  // checked by check_model
  doubles(io, importance.scaled, "scaled importance");
  doubles(io, importance.spread, "importance spread");
  parameters_section(io, training.parameters);
  io.template field<std::uint64_t>(training.points, "training points");
  io.template field<std::uint64_t>(training.skin_points, "training skin points");
  io.template field<std::uint64_t>(training.images, "training images");
  io.template field<double>(training.oob_accuracy, "oob accuracy");
  io.text(training.description, "description");
}

// The payload of a segmentation model's file of `version`, after the header.
template <class Io, class M>
void payload_of(Io& io, M& m, std::uint32_t version) {
  kind_field(io, ModelKind::Segmentation);
  feature_space_section(io, m.features, version);
  const std::size_t space_size = m.features.size();
  selection(io, m.selected, space_size, "");
  forest_section(io, m.forest, m.selected.size(), "");
  threshold(io, m.skin_threshold);
  threshold(io, m.filtered_skin_threshold);
  importance_and_training(io, m.importance, m.training);
  // Version 5 has a no-depth forest; versions 6 and 7 say whether one follows.
  bool has_no_depth = Io::reading ? version == 5 : m.no_depth.has_value();
  if (version >= 6)
    io.flag(has_no_depth, "no-depth forest flag", "the no-depth forest flag is neither 0 nor 1");
  if (!has_no_depth) return;
  if constexpr (Io::reading) m.no_depth.emplace();  // its rules are check_model's
  auto& n = *m.no_depth;
  selection(io, n.selected, space_size, "no-depth ");
  forest_section(io, n.forest, n.selected.size(), "no-depth ");
  io.template field<std::int32_t>(n.skin_threshold, "no-depth skin threshold");
}

// The payload of a tabular model's file of `version`: the segmentation model's layout with the
// column names for a feature space, every column selected in order, no threshold and no
// no-depth forest.
template <class Io, class M>
void tabular_payload_of(Io& io, M& m, std::uint32_t version) {
  kind_field(io, ModelKind::Tabular);
  io.count(m.column_names, "column names", 4, 1u << 16);
  for (auto& name : m.column_names) io.text(name, "column name");
  std::vector<std::uint16_t> order;
  if constexpr (!Io::reading)
    for (std::size_t c = 0; c < m.column_names.size(); ++c)
      order.push_back(static_cast<std::uint16_t>(c));
  selection(io, order, m.column_names.size(), "");
  for (std::size_t c = 0; c < order.size(); ++c)
    io.check(order[c] == c, "a tabular model's forest reads its columns out of order");
  forest_section(io, m.forest, order.size(), "");
  for (int i = 0; i < 2; ++i) {
    std::optional<int> none;
    threshold(io, none);
    io.check(!none, "a tabular model has a skin threshold");
  }
  importance_and_training(io, m.importance, m.training);
  bool has_no_depth = false;
  if (version >= 6)
    io.flag(has_no_depth, "no-depth forest flag", "the no-depth forest flag is neither 0 nor 1");
  io.check(!has_no_depth, "a tabular model has a no-depth forest");
}

constexpr std::size_t kHeaderBytes = 8 + 4 + 8;
constexpr std::size_t kChecksumBytes = 8;

}  // namespace

namespace {

// A file of `version` around `payload`: magic, version, payload size, payload, checksum.
std::string file_of(const std::string& payload, std::uint32_t version) {
  std::string file(kModelMagic, 8);
  Writer header;
  header.put<std::uint32_t>(version);
  header.put<std::uint64_t>(payload.size());
  file += header.bytes();
  file += payload;
  Writer checksum;
  checksum.put<std::uint64_t>(fnv1a(file.data(), file.size()));
  file += checksum.bytes();
  return file;
}

// The file's version and where its payload ends, after checking the magic number, the version,
// the payload size and the checksum.
std::pair<std::uint32_t, std::size_t> checked_envelope(const std::string& bytes,
                                                       const std::string& what) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kModelMagic, 8) != 0)
    detail::fail(what, ": not a handseg model file (wrong magic number)");
  if (bytes.size() < kHeaderBytes + kChecksumBytes)
    detail::fail(what, ": truncated: ", bytes.size(), " bytes is shorter than the header");
  Reader header(bytes, 8, kHeaderBytes, what);
  const auto version = header.get<std::uint32_t>("version");
  // Version 2 differs only in lacking the reference focal length: its probes apply at 525 px.
  if (version < 2 || version > kModelVersion)
    detail::fail(what, ": model file version ", version,
                 " is not supported (this build reads versions 2 to ", kModelVersion, ")");
  const auto payload = header.get<std::uint64_t>("payload size");
  if (payload > bytes.size() - kHeaderBytes - kChecksumBytes)
    detail::fail(what, ": truncated: ", bytes.size(), " bytes, the header announces ",
                 payload + kHeaderBytes + kChecksumBytes);
  if (payload != bytes.size() - kHeaderBytes - kChecksumBytes)
    detail::fail(what, ": ", bytes.size() - kHeaderBytes - kChecksumBytes - payload,
                 " unexpected bytes after the model");
  const std::size_t end = kHeaderBytes + static_cast<std::size_t>(payload);
  Reader tail(bytes, end, bytes.size(), what);
  if (tail.get<std::uint64_t>("checksum") != fnv1a(bytes.data(), end))
    detail::fail(what, ": corrupted: the checksum does not match the contents");
  return {version, end};
}

// The kind of model in a checked file whose payload ends at `end`: its first byte.
ModelKind payload_kind(const std::string& bytes, std::size_t end, const std::string& what) {
  Reader r(bytes, kHeaderBytes, end, what);
  const auto kind = r.get<std::uint8_t>("feature space kind");
  if (kind > 1) r.fail_at("unknown feature space kind " + std::to_string(kind));
  return static_cast<ModelKind>(kind);
}

// Reads the payload of a checked file of the `wanted` kind into `m`; an error that says which
// call reads the other kind.
template <class M, class Payload>
M read_payload(const std::string& bytes, const std::string& what, ModelKind wanted,
               Payload payload) {
  const auto [version, end] = checked_envelope(bytes, what);
  const ModelKind kind = payload_kind(bytes, end, what);
  if (kind != wanted)
    detail::fail(what, kind == ModelKind::Tabular
                           ? ": holds a tabular model (a forest trained on a table by handseg "
                             "forest train or handseg.train_forest), which cannot segment RGB-D "
                             "frames: load it with load_tabular_model, or use 'handseg forest "
                             "predict'"
                           : ": holds a model that segments RGB-D frames, not a tabular model: "
                             "load it with load_model, or use 'handseg segment'");
  Reader r(bytes, kHeaderBytes, end, what);
  M m;
  payload(r, m, version);
  if (!r.done()) r.fail_at("unexpected bytes after the last field");
  check_model(m, what);
  return m;
}

std::ifstream open_model_file(const std::filesystem::path& path, std::ios::openmode mode) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    detail::fail(path.string(), ": is a directory, not a model file");
  std::ifstream in(path, std::ios::binary | mode);
  if (!in) detail::fail(path.string(), ": cannot open the model file");
  return in;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in = open_model_file(path, std::ios::ate);
  // One read into a string of the file's size (a stream buffer grows by copies).
  const std::streamoff size = in.tellg();
  if (size < 0) detail::fail(path.string(), ": cannot read the model file");
  std::string contents(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(contents.data(), static_cast<std::streamsize>(contents.size())))
    detail::fail(path.string(), ": cannot read the model file");
  return contents;
}

}  // namespace

ModelKind model_kind(const std::string& bytes, const std::string& what) {
  return payload_kind(bytes, checked_envelope(bytes, what).second, what);
}

ModelKind model_file_kind(const std::filesystem::path& path) {
  // The header and the payload's first byte only: a loader reads and checks the whole file.
  const std::string what = path.string();
  std::ifstream in = open_model_file(path, {});
  std::string start(kHeaderBytes + 1, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  if (start.size() < 8 || std::memcmp(start.data(), kModelMagic, 8) != 0)
    detail::fail(what, ": not a handseg model file (wrong magic number)");
  if (start.size() < kHeaderBytes + 1)
    detail::fail(what, ": truncated: ", start.size(), " bytes is shorter than the header");
  return payload_kind(start, start.size(), what);
}

std::string serialize_model(const Model& m) {
  Writer w;
  payload_of(w, m, model_file_version(m));
  return file_of(w.bytes(), model_file_version(m));
}

std::string serialize_model(const TabularModel& m) {
  Writer w;
  tabular_payload_of(w, m, kTabularModelVersion);
  return file_of(w.bytes(), kTabularModelVersion);
}

Model deserialize_model(const std::string& bytes, const std::string& what,
                        const ExtractorCatalog& catalog) {
  Model m = read_payload<Model>(bytes, what, ModelKind::Segmentation, &payload_of<Reader, Model>);
  for (SavedExtractor& e : m.features.extractors) catalog.make(e, what);
  return m;
}

TabularModel deserialize_tabular_model(const std::string& bytes, const std::string& what) {
  return read_payload<TabularModel>(bytes, what, ModelKind::Tabular,
                                    &tabular_payload_of<Reader, TabularModel>);
}

void save_model(const Model& model, const std::filesystem::path& path) {
  check_model(model, path.string());  // a file that no build would load is not written
  write_file_atomically(path, serialize_model(model));
}

Model load_model(const std::filesystem::path& path, const ExtractorCatalog& extractors) {
  return deserialize_model(read_file(path), path.string(), extractors);
}

void save_model(const TabularModel& model, const std::filesystem::path& path) {
  check_model(model, path.string());
  write_file_atomically(path, serialize_model(model));
}

TabularModel load_tabular_model(const std::filesystem::path& path) {
  return deserialize_tabular_model(read_file(path), path.string());
}

namespace {

// The forest's size and how it was trained, alike in both kinds of model.
void describe_forest_and_training(std::ostream& out, const Forest& forest,
                                  const TrainingInfo& training, std::size_t columns) {
  std::size_t leaves = 0;
  int depth = 0;
  for (const auto& t : forest.trees()) {
    for (const auto& n : t.nodes) leaves += n.is_leaf();
    depth = std::max(depth, t.depth());
  }
  out << "forest: " << forest.tree_count() << " trees, " << forest.node_count() << " nodes ("
      << leaves << " leaves, " << forest.node_count() * sizeof(TreeNode) / 1024
      << " KiB), deepest leaf at depth " << depth << "\n";
  const ForestParameters& p = training.parameters;
  out << "training: " << training.points << " points (" << training.skin_points << " skin)";
  if (training.images) out << " from " << training.images << " images";
  out << ", max depth " << p.max_depth << ", min split " << p.min_samples_split << ", mtry "
      << p.mtry(columns) << ", " << std::setprecision(0) << p.sample_fraction * 100 << " % "
      << (p.with_replacement ? "with" : "without") << " replacement, seed " << p.seed << "\n";
  out << std::setprecision(4) << "  out-of-bag accuracy " << training.oob_accuracy * 100 << " %\n";
  if (!training.description.empty()) out << "  " << training.description << "\n";
}

// The most important features, `name(c)` naming forest column c.
template <class Name>
void describe_importance(std::ostream& out, const Importance& importance, std::size_t top_features,
                         const std::vector<std::uint16_t>* selected, Name name) {
  if (importance.empty()) return;
  out << "most important features (scaled importance, Fig. 4.2):\n";
  for (auto j : importance.top(top_features))
    out << "  " << std::setw(4) << (selected ? (*selected)[j] : j) << "  " << std::setw(22)
        << std::left << name(j) << std::right << std::setprecision(1) << std::setw(7)
        << importance.scaled[j] << " %\n";
}

}  // namespace

std::string describe_model(const Model& m, std::size_t top_features) {
  std::ostringstream out;
  out << std::fixed;
  out << "handseg model, format version " << model_file_version(m) << "\n";
  out << "features: " << m.selected.size() << " of the " << m.features.size()
      << "-feature RGB-D layout";
  out << (!m.uses_depth() ? " (color only: every pixel is classified, whatever its depth)"
          : m.no_depth
              ? " (uses depth; pixels of invalid depth are voted on by the no-depth forest)"
              : " (uses depth: pixels of invalid depth get 0 votes)")
      << "\n";
  out << "  gabor: sigma_start " << std::setprecision(3) << m.features.gabor.sigma_start
      << ", gamma " << m.features.gabor.gamma << ", kernel " << 2 * m.features.gabor.half_size + 1
      << "x" << 2 * m.features.gabor.half_size + 1 << "\n";
  out << "  depth: " << m.features.depth.count << " probe pairs, "
      << to_string(m.features.depth.distribution) << ", seed " << m.features.depth.seed
      << ", offsets at a focal length of " << std::setprecision(1) << m.features.reference_focal_px
      << " px (scaled to each frame's)\n";
  if (m.features.depth.missing_depth_floor_mm)
    out << "  missing depth probes read the frame's maximum depth, at least "
        << m.features.depth.missing_depth_floor_mm << " mm\n";
  if (m.features.color_constancy)
    out << "  colors balanced per frame: shades of gray, p " << m.features.color_constancy->p
        << std::setprecision(2) << " (each channel's gain within " << 1.0 / kMaxColorGain << ".."
        << kMaxColorGain << ")\n";
  if (m.features.color_smoothing_px > 0.0)
    out << "  colors smoothed per frame: Gaussian, sigma " << std::setprecision(2)
        << m.features.color_smoothing_px << " px\n";
  if (const auto& r = m.features.depth_registration)
    out << "  depth registration: the training frames' depth lay " << r->min_dx << ".." << r->max_dx
        << " px right and " << r->min_dy << ".." << r->max_dy
        << " px below the color (at the reference focal length); depth further off is moved "
           "back\n";
  for (const SavedExtractor& e : m.features.extractors)
    out << "  extractor " << e.name << " version " << e.version << ": " << e.features
        << (e.features == 1 ? " feature" : " features") << (e.uses_depth ? " reading depth" : "")
        << (e.extractor ? "" : " (not provided by this program)") << "\n";
  describe_forest_and_training(out, m.forest, m.training, m.selected.size());
  if (m.no_depth)
    out << "no-depth forest: " << m.no_depth->forest.tree_count() << " trees, "
        << m.no_depth->forest.node_count() << " nodes on " << m.no_depth->selected.size()
        << " color and texture features; threshold " << m.no_depth->skin_threshold
        << " votes, its votes put on the forest's scale\n";
  out << "skin threshold: "
      << (m.skin_threshold ? std::to_string(*m.skin_threshold) + " votes" : "not chosen");
  out << "; after post-filter: "
      << (m.filtered_skin_threshold ? std::to_string(*m.filtered_skin_threshold) + " votes"
                                    : "not chosen")
      << "\n";
  describe_importance(out, m.importance, top_features, &m.selected,
                      [&](std::size_t j) { return m.features.name(m.selected[j]); });
  return out.str();
}

std::string describe_model(const TabularModel& m, std::size_t top_features) {
  std::ostringstream out;
  out << std::fixed;
  out << "handseg model, format version " << kTabularModelVersion << "\n";
  out << "features: " << m.column_names.size() << " tabular columns\n";
  describe_forest_and_training(out, m.forest, m.training, m.column_names.size());
  describe_importance(out, m.importance, top_features, nullptr,
                      [&](std::size_t j) { return m.column_names[j]; });
  return out.str();
}

}  // namespace handseg

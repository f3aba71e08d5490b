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

void put_parameters(Writer& w, const ForestParameters& p) {
  w.put<std::int32_t>(p.trees);
  w.put<std::int32_t>(p.max_depth);
  w.put<std::uint64_t>(p.min_samples_split);
  w.put<std::int32_t>(p.features_per_node);
  w.put<double>(p.sample_fraction);
  w.put<std::uint8_t>(p.with_replacement ? 1 : 0);
  w.put<std::uint64_t>(p.seed);
  w.put<std::uint64_t>(p.max_bins);
  w.put<std::uint64_t>(p.binning_subsample);
  w.put<std::uint64_t>(p.importance_max_oob);
}

ForestParameters get_parameters(Reader& r) {
  ForestParameters p;
  p.trees = r.get<std::int32_t>("parameters.trees");
  p.max_depth = r.get<std::int32_t>("parameters.max_depth");
  p.min_samples_split = r.get<std::uint64_t>("parameters.min_samples_split");
  p.features_per_node = r.get<std::int32_t>("parameters.features_per_node");
  p.sample_fraction = r.get<double>("parameters.sample_fraction");
  p.with_replacement = r.get<std::uint8_t>("parameters.with_replacement") != 0;
  p.seed = r.get<std::uint64_t>("parameters.seed");
  p.max_bins = r.get<std::uint64_t>("parameters.max_bins");
  p.binning_subsample = r.get<std::uint64_t>("parameters.binning_subsample");
  p.importance_max_oob = r.get<std::uint64_t>("parameters.importance_max_oob");
  return p;
}

void put_doubles(Writer& w, const std::vector<double>& v) {
  w.put<std::uint64_t>(v.size());
  for (double x : v) w.put<double>(x);
}
std::vector<double> get_doubles(Reader& r, const char* field) {
  std::vector<double> v(r.get_count(field, 8, 1u << 20));
  for (auto& x : v) x = r.get<double>(field);
  return v;
}

void put_selection(Writer& w, const std::vector<std::uint16_t>& selected) {
  w.put<std::uint64_t>(selected.size());
  for (auto i : selected) w.put<std::uint16_t>(i);
}

void put_forest(Writer& w, const Forest& forest) {
  w.put<std::uint64_t>(forest.feature_count());
  w.put<std::uint64_t>(forest.tree_count());
  for (const auto& tree : forest.trees()) {
    w.put<std::uint64_t>(tree.nodes.size());
    w.put_bytes(tree.nodes.data(), tree.nodes.size() * sizeof(TreeNode));
  }
}

// A forest's selected features; `which` ("" or "no-depth ") names it in messages.
std::vector<std::uint16_t> get_selection(Reader& r, std::size_t space_size,
                                         const std::string& which) {
  const std::string field = which + "selected features";
  std::vector<std::uint16_t> selected(r.get_count(field.c_str(), 2, 1u << 16));
  if (selected.empty()) r.fail_at("the model's " + which + "forest selects no features");
  for (auto& i : selected) {
    i = r.get<std::uint16_t>("selected feature");
    if (i >= space_size)
      r.fail_at(which + "selected feature " + std::to_string(i) + " is outside the feature space");
  }
  return selected;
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

constexpr std::size_t kHeaderBytes = 8 + 4 + 8;
constexpr std::size_t kChecksumBytes = 8;

}  // namespace

std::string serialize_model(const Model& m) {
  Writer w;
  // Feature space.
  w.put<std::uint8_t>(static_cast<std::uint8_t>(m.features.kind));
  if (m.features.kind == FeatureSpace::Kind::Hand) {
    w.put<double>(m.features.gabor.sigma_start);
    w.put<double>(m.features.gabor.gamma);
    w.put<std::int32_t>(m.features.gabor.half_size);
    w.put<std::uint64_t>(m.features.depth.count);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(m.features.depth.distribution));
    w.put<std::uint64_t>(m.features.depth.seed);
    w.put<std::uint64_t>(m.features.probe_pairs.size());
    for (const auto& p : m.features.probe_pairs)
      for (float c : {p.u[0], p.u[1], p.v[0], p.v[1]}) w.put<float>(c);
    w.put<double>(m.features.reference_focal_px);
    const std::uint32_t version = model_file_version(m);
    if (version >= 4) {  // versions 5 and 6 list them even when there is none
      w.put<std::uint64_t>(m.features.extractors.size());
      for (const SavedExtractor& e : m.features.extractors) {
        w.put_string(e.name);
        w.put<std::uint32_t>(e.version);
        w.put_string(e.parameters);
        w.put<std::uint64_t>(e.features);
        w.put<std::uint8_t>(e.uses_depth ? 1 : 0);
      }
    }
    if (version >= 6) w.put<std::uint16_t>(m.features.depth.missing_depth_floor_mm);
    if (version >= 7) {  // 0: none, 1: shades of gray with its norm
      w.put<std::uint8_t>(m.features.color_constancy ? 1 : 0);
      w.put<double>(m.features.color_constancy ? m.features.color_constancy->p : 0.0);
    }
  } else {
    w.put<std::uint64_t>(m.features.column_names.size());
    for (const auto& name : m.features.column_names) w.put_string(name);
  }
  put_selection(w, m.selected);
  put_forest(w, m.forest);
  // Thresholds.
  // -1: not chosen.
  w.put<std::int32_t>(m.skin_threshold.value_or(-1));
  w.put<std::int32_t>(m.filtered_skin_threshold.value_or(-1));
  // Importance.
  put_doubles(w, m.importance.normalized);
  put_doubles(w, m.importance.scaled);
  put_doubles(w, m.importance.spread);
  // Training metadata.
  put_parameters(w, m.training.parameters);
  w.put<std::uint64_t>(m.training.points);
  w.put<std::uint64_t>(m.training.skin_points);
  w.put<std::uint64_t>(m.training.images);
  w.put<double>(m.training.oob_accuracy);
  w.put_string(m.training.description);
  if (model_file_version(m) >= 6) w.put<std::uint8_t>(m.no_depth ? 1 : 0);
  if (m.no_depth) {  // version 5, or 6 with the flag above
    put_selection(w, m.no_depth->selected);
    put_forest(w, m.no_depth->forest);
    w.put<std::int32_t>(m.no_depth->skin_threshold);
  }

  std::string file(kModelMagic, 8);
  Writer header;
  header.put<std::uint32_t>(model_file_version(m));
  header.put<std::uint64_t>(w.bytes().size());
  file += header.bytes();
  file += w.bytes();
  Writer checksum;
  checksum.put<std::uint64_t>(fnv1a(file.data(), file.size()));
  file += checksum.bytes();
  return file;
}

Model deserialize_model(const std::string& bytes, const std::string& what,
                        const ExtractorCatalog& catalog) {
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
  if (bytes.size() < kHeaderBytes + kChecksumBytes ||
      payload > bytes.size() - kHeaderBytes - kChecksumBytes)
    detail::fail(what, ": truncated: ", bytes.size(), " bytes, the header announces ",
                 payload + kHeaderBytes + kChecksumBytes);
  if (payload != bytes.size() - kHeaderBytes - kChecksumBytes)
    detail::fail(what, ": ", bytes.size() - kHeaderBytes - kChecksumBytes - payload,
                 " unexpected bytes after the model");
  const std::size_t end = kHeaderBytes + static_cast<std::size_t>(payload);
  Reader tail(bytes, end, bytes.size(), what);
  if (tail.get<std::uint64_t>("checksum") != fnv1a(bytes.data(), end))
    detail::fail(what, ": corrupted: the checksum does not match the contents");

  Reader r(bytes, kHeaderBytes, end, what);
  Model m;
  const auto kind = r.get<std::uint8_t>("feature space kind");
  if (kind > 1) r.fail_at("unknown feature space kind " + std::to_string(kind));
  m.features.kind = static_cast<FeatureSpace::Kind>(kind);
  if (m.features.kind == FeatureSpace::Kind::Hand) {
    m.features.gabor.sigma_start = r.get<double>("gabor.sigma_start");
    if (!(m.features.gabor.sigma_start > 0 && m.features.gabor.sigma_start <= kMaxGaborSigmaStart))
      r.fail_at("gabor.sigma_start is not in (0, " + std::to_string(kMaxGaborSigmaStart) + "]");
    m.features.gabor.gamma = r.get<double>("gabor.gamma");
    if (!(m.features.gabor.gamma > 0 && m.features.gabor.gamma <= kMaxGaborGamma))
      r.fail_at("gabor.gamma is not in (0, " + std::to_string(kMaxGaborGamma) + "]");
    m.features.gabor.half_size = r.get<std::int32_t>("gabor.half_size");
    if (m.features.gabor.half_size < 1 || m.features.gabor.half_size > kMaxGaborHalfSize)
      r.fail_at("gabor.half_size " + std::to_string(m.features.gabor.half_size) +
                " is not in [1, " + std::to_string(kMaxGaborHalfSize) + "]");
    m.features.depth.count = r.get<std::uint64_t>("depth.count");
    const auto distribution = r.get<std::uint8_t>("depth.distribution");
    if (distribution > 2) r.fail_at("unknown offset distribution " + std::to_string(distribution));
    m.features.depth.distribution = static_cast<OffsetDistribution>(distribution);
    m.features.depth.seed = r.get<std::uint64_t>("depth.seed");
    m.features.probe_pairs.resize(r.get_count("probe pairs", 16, 1u << 16));
    for (auto& p : m.features.probe_pairs)
      for (float* c : {&p.u[0], &p.u[1], &p.v[0], &p.v[1]}) {
        *c = r.get<float>("probe pair");
        if (!(std::abs(*c) <= kMaxProbeOffset))
          r.fail_at("a probe pair's offset is not a number within +-100000 px*m");
      }
    if (m.features.probe_pairs.size() != m.features.depth.count)
      r.fail_at("probe pair count differs from depth.count");
    if (version >= 3) {
      m.features.reference_focal_px = r.get<double>("depth.reference_focal_px");
      if (!(m.features.reference_focal_px >= 1.0 && m.features.reference_focal_px <= 1e5))
        r.fail_at("the probes' reference focal length is not in [1, 100000] px");
    }
    if (version >= 4) {
      // The smallest record: a 1-byte name, the version, empty parameters, the count, the flag.
      m.features.extractors.resize(r.get_count("extractors", 4 + 1 + 4 + 4 + 8 + 1, 64));
      if (version == 4 && m.features.extractors.empty())
        r.fail_at("a version 4 model lists no extractor");
      std::size_t features = m.features.built_in_size();
      for (SavedExtractor& e : m.features.extractors) {
        e.name = r.get_string("extractor name");
        if (!is_valid_extractor_name(e.name))
          r.fail_at("an extractor's name is not 1 to 64 letters, digits and '_'");
        e.version = r.get<std::uint32_t>("extractor version");
        e.parameters = r.get_string("extractor parameters");
        e.features = r.get_count("extractor features", 0, 65536);
        if (e.features == 0) r.fail_at("extractor '" + e.name + "' has no features");
        features += e.features;
        if (features > 65536) r.fail_at("the extractors' features exceed 65536 in all");
        const auto depth = r.get<std::uint8_t>("extractor uses depth");
        if (depth > 1) r.fail_at("extractor '" + e.name + "': its depth flag is not 0 or 1");
        e.uses_depth = depth == 1;
      }
      for (std::size_t a = 0; a < m.features.extractors.size(); ++a)
        for (std::size_t b = 0; b < a; ++b)
          if (m.features.extractors[a].name == m.features.extractors[b].name)
            r.fail_at("extractor '" + m.features.extractors[a].name + "' is listed twice");
    }
    if (version >= 6)
      m.features.depth.missing_depth_floor_mm = r.get<std::uint16_t>("depth.missing_floor_mm");
    if (version >= 7) {
      const auto method = r.get<std::uint8_t>("color constancy");
      const double p = r.get<double>("color constancy norm");
      if (method > 1)
        r.fail_at("the color constancy method " + std::to_string(method) +
                  " is unknown (0 none, 1 shades of gray)");
      if (method == 1) m.features.color_constancy = ShadesOfGray{p};
    }
  } else {
    m.features.column_names.resize(r.get_count("column names", 4, 1u << 16));
    for (auto& name : m.features.column_names) name = r.get_string("column name");
  }
  const std::size_t space_size = m.features.size();
  m.selected = get_selection(r, space_size, "");
  m.forest = get_forest(r, m.selected.size(), "");
  for (std::optional<int>* threshold : {&m.skin_threshold, &m.filtered_skin_threshold}) {
    const std::int32_t t = r.get<std::int32_t>("skin threshold");
    if (t < -1 || t > 255)  // votes are 8 bits; -1 is "not chosen"
      r.fail_at("a skin threshold of " + std::to_string(t) + " votes is outside [-1, 255]");
    if (t >= 0) *threshold = t;
  }
  m.importance.normalized = get_doubles(r, "importance");  // checked by check_model
  m.importance.scaled = get_doubles(r, "scaled importance");
  m.importance.spread = get_doubles(r, "importance spread");
  m.training.parameters = get_parameters(r);
  m.training.points = r.get<std::uint64_t>("training points");
  m.training.skin_points = r.get<std::uint64_t>("training skin points");
  m.training.images = r.get<std::uint64_t>("training images");
  m.training.oob_accuracy = r.get<double>("oob accuracy");
  m.training.description = r.get_string("description");
  bool has_no_depth = version == 5;
  if (version >= 6) {
    const auto flag = r.get<std::uint8_t>("no-depth forest flag");
    if (flag > 1) r.fail_at("the no-depth forest flag is neither 0 nor 1");
    has_no_depth = flag == 1;
  }
  if (has_no_depth) {
    NoDepthForest n;  // its rules are check_model's
    n.selected = get_selection(r, space_size, "no-depth ");
    n.forest = get_forest(r, n.selected.size(), "no-depth ");
    n.skin_threshold = r.get<std::int32_t>("no-depth skin threshold");
    m.no_depth = std::move(n);
  }
  if (!r.done()) r.fail_at("unexpected bytes after the last field");
  check_model(m, what);
  for (SavedExtractor& e : m.features.extractors) catalog.make(e, what);
  return m;
}

void save_model(const Model& model, const std::filesystem::path& path) {
  check_model(model, path.string());  // a file that no build would load is not written
  write_file_atomically(path, serialize_model(model));
}

Model load_model(const std::filesystem::path& path, const ExtractorCatalog& extractors) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    detail::fail(path.string(), ": is a directory, not a model file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) detail::fail(path.string(), ": cannot open the model file");
  // One read into a string of the file's size (a stream buffer grows by copies).
  const std::streamoff size = in.tellg();
  if (size < 0) detail::fail(path.string(), ": cannot read the model file");
  std::string contents(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(contents.data(), static_cast<std::streamsize>(contents.size())))
    detail::fail(path.string(), ": cannot read the model file");
  return deserialize_model(contents, path.string(), extractors);
}

std::string describe_model(const Model& m, std::size_t top_features) {
  std::ostringstream out;
  out << std::fixed;
  out << "handseg model, format version " << model_file_version(m) << "\n";
  if (m.features.kind == FeatureSpace::Kind::Hand) {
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
        << ", offsets at a focal length of " << std::setprecision(1)
        << m.features.reference_focal_px << " px (scaled to each frame's)\n";
    if (m.features.depth.missing_depth_floor_mm)
      out << "  missing depth probes read the frame's maximum depth, at least "
          << m.features.depth.missing_depth_floor_mm << " mm\n";
    if (m.features.color_constancy)
      out << "  colors balanced per frame: shades of gray, p " << m.features.color_constancy->p
          << std::setprecision(2) << " (each channel's gain within " << 1.0 / kMaxColorGain << ".."
          << kMaxColorGain << ")\n";
    for (const SavedExtractor& e : m.features.extractors)
      out << "  extractor " << e.name << " version " << e.version << ": " << e.features
          << (e.features == 1 ? " feature" : " features") << (e.uses_depth ? " reading depth" : "")
          << (e.extractor ? "" : " (not provided by this program)") << "\n";
  } else {
    out << "features: " << m.selected.size() << " of " << m.features.size() << " tabular columns\n";
  }
  std::size_t leaves = 0;
  int depth = 0;
  for (const auto& t : m.forest.trees()) {
    for (const auto& n : t.nodes) leaves += n.is_leaf();
    depth = std::max(depth, t.depth());
  }
  out << "forest: " << m.forest.tree_count() << " trees, " << m.forest.node_count() << " nodes ("
      << leaves << " leaves, " << m.forest.node_count() * sizeof(TreeNode) / 1024
      << " KiB), deepest leaf at depth " << depth << "\n";
  const ForestParameters& p = m.training.parameters;
  out << "training: " << m.training.points << " points (" << m.training.skin_points << " skin)";
  if (m.training.images) out << " from " << m.training.images << " images";
  out << ", max depth " << p.max_depth << ", min split " << p.min_samples_split << ", mtry "
      << p.mtry(m.selected.size()) << ", " << std::setprecision(0) << p.sample_fraction * 100
      << " % " << (p.with_replacement ? "with" : "without") << " replacement, seed " << p.seed
      << "\n";
  out << std::setprecision(4) << "  out-of-bag accuracy " << m.training.oob_accuracy * 100
      << " %\n";
  if (!m.training.description.empty()) out << "  " << m.training.description << "\n";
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
  if (!m.importance.empty()) {
    out << "most important features (scaled importance, Fig. 4.2):\n";
    for (auto j : m.importance.top(top_features))
      out << "  " << std::setw(4) << m.selected[j] << "  " << std::setw(22) << std::left
          << m.features.name(m.selected[j]) << std::right << std::setprecision(1) << std::setw(7)
          << m.importance.scaled[j] << " %\n";
  }
  return out.str();
}

}  // namespace handseg

#include "handseg/io/model_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "handseg/forest/forest_trainer.hpp"
#include "handseg/io/default_model.hpp"
#include "handseg/pipeline/tabular_model.hpp"
#include "handseg/segment/segmenter.hpp"
#include "support/error_of.hpp"
#include "support/synthetic_tables.hpp"
#include "support/temporary_folder.hpp"

namespace handseg {
namespace {

Model trained_model() {
  auto t = testing::informative_table(2000, 3, 3, 1);
  ForestParameters p;
  p.trees = 5;
  p.threads = 1;
  const auto result = ForestTrainer(p).train(t.x, t.y, ImportanceMeasure::OutOfBagPermutation);
  Model m;
  m.features = FeatureSpace::hand(make_hand_features());
  m.selected = {0, 60, 81, 129, 130, 228};
  m.forest = result.forest;
  m.importance = result.importance;
  m.skin_threshold = 3;
  m.filtered_skin_threshold = 2;
  m.training.parameters = p;
  m.training.points = result.points;
  m.training.skin_points = result.skin_points;
  m.training.oob_accuracy = result.oob_accuracy;
  m.training.description = "test";
  return m;
}

std::string error_of(const std::string& bytes) {
  try {
    deserialize_model(bytes, "m.model");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModelFile, RoundTripsEveryField) {
  const Model m = trained_model();
  const std::string bytes = serialize_model(m);
  const Model back = deserialize_model(bytes);
  EXPECT_EQ(serialize_model(back), bytes);
  EXPECT_EQ(back.selected, m.selected);
  EXPECT_EQ(back.skin_threshold, 3);
  EXPECT_EQ(back.filtered_skin_threshold, 2);
  EXPECT_EQ(back.forest.node_count(), m.forest.node_count());
  EXPECT_EQ(back.features.probe_pairs.size(), 100u);
  EXPECT_EQ(back.features.probe_pairs[7].u[1], m.features.probe_pairs[7].u[1]);
  EXPECT_EQ(back.training.description, "test");
  EXPECT_EQ(back.importance.scaled, m.importance.scaled);
  EXPECT_TRUE(back.uses_depth());
  // Same predictions, hard and soft.
  auto t = testing::informative_table(300, 3, 3, 2);
  EXPECT_EQ(back.forest.votes(t.x), m.forest.votes(t.x));
  EXPECT_EQ(back.forest.probabilities(t.x), m.forest.probabilities(t.x));
}

// Files written by the build that trained the installed models read and write back to their
// own bytes: the one description of each section reads what it writes.
TabularModel trained_tabular_model() {
  auto t = testing::informative_table(2000, 3, 3, 1);
  ForestParameters p;
  p.trees = 4;
  p.threads = 1;
  return tabular_model(ForestTrainer(p).train(t.x, t.y, ImportanceMeasure::OutOfBagPermutation),
                       {"a", "b", "c", "d", "e", "f"}, p, "test");
}

// A tabular model is a type of its own, in the same file format (version 3, the feature space
// kind 1): it reads back to its own bytes, and each kind read as the other is an error that says
// which call reads it.
TEST(ModelFile, ATabularModelRoundTripsAndIsNotReadAsASegmentationModel) {
  const TabularModel t = trained_tabular_model();
  const std::string bytes = serialize_model(t);
  EXPECT_EQ(model_kind(bytes), ModelKind::Tabular);
  const TabularModel back = deserialize_tabular_model(bytes);
  EXPECT_EQ(back.column_names, t.column_names);
  EXPECT_EQ(back.forest.node_count(), t.forest.node_count());
  EXPECT_EQ(back.importance.normalized, t.importance.normalized);
  EXPECT_EQ(serialize_model(back), bytes);
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  EXPECT_EQ(version, kTabularModelVersion);
  const std::string as_segmentation =
      testing::error_of([&] { deserialize_model(bytes, "t.model"); });
  EXPECT_NE(as_segmentation.find("t.model: holds a tabular model"), std::string::npos)
      << as_segmentation;
  EXPECT_NE(as_segmentation.find("load_tabular_model"), std::string::npos) << as_segmentation;

  const std::string segmentation = serialize_model(trained_model());
  EXPECT_EQ(model_kind(segmentation), ModelKind::Segmentation);
  const std::string as_tabular =
      testing::error_of([&] { deserialize_tabular_model(segmentation, "m.model"); });
  EXPECT_NE(as_tabular.find("m.model: holds a model that segments RGB-D frames"), std::string::npos)
      << as_tabular;
  EXPECT_NE(testing::error_of([&] { model_kind("not a model"); }).find("wrong magic number"),
            std::string::npos);
}

// A file's kind is read from its header and first field: each kind saved and told apart, and
// a file too short for it, or no model file, named.
TEST(ModelFile, AFilesKindIsReadFromItsHeader) {
  const testing::TemporaryFolder dir("handseg_model_kind");
  save_model(trained_model(), dir.path() / "m.model");
  save_model(trained_tabular_model(), dir.path() / "t.model");
  EXPECT_EQ(model_file_kind(dir.path() / "m.model"), ModelKind::Segmentation);
  EXPECT_EQ(model_file_kind(dir.path() / "t.model"), ModelKind::Tabular);
  EXPECT_EQ(load_tabular_model(dir.path() / "t.model").column_names.size(), 6u);
  const std::string bytes = serialize_model(trained_model());
  std::ofstream(dir.path() / "short.model", std::ios::binary) << bytes.substr(0, 12);
  EXPECT_NE(testing::error_of([&] {
              model_file_kind(dir.path() / "short.model");
            }).find("short.model: truncated"),
            std::string::npos);
  std::ofstream(dir.path() / "text.model") << "not a model file at all";
  EXPECT_NE(testing::error_of([&] {
              model_file_kind(dir.path() / "text.model");
            }).find("wrong magic number"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] { model_file_kind(dir.path()); }).find("is a directory"),
            std::string::npos);
}

// check_model's rules for tabular models: as many names as columns, importance per column.
TEST(ModelFile, ATabularModelNamesEveryColumn) {
  TabularModel t = trained_tabular_model();
  t.column_names.pop_back();
  EXPECT_NE(testing::error_of([&] { check_model(t, "t"); }).find("reads 6 columns and it names 5"),
            std::string::npos);
  t = trained_tabular_model();
  t.importance.scaled.pop_back();
  EXPECT_NE(testing::error_of([&] { check_model(t, "t"); }).find("importance"), std::string::npos);
  t = trained_tabular_model();
  EXPECT_NO_THROW(check_model(t, "t"));
  EXPECT_NE(describe_model(t).find("6 tabular columns"), std::string::npos) << describe_model(t);
}

TEST(ModelFile, TheInstalledModelsReadAndWriteBackToTheirOwnBytes) {
  for (const std::string& name : installed_model_names()) {
    std::ifstream in(installed_model_path(name), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 1000u) << name;
    EXPECT_EQ(serialize_model(deserialize_model(bytes, name)), bytes) << name;
  }
}

TEST(ModelFile, AFloorForMissingDepthProbesIsVersion6) {
  Model m = trained_model();
  EXPECT_EQ(model_file_version(m), 3u);
  m.features.depth.missing_depth_floor_mm = 4000;
  ASSERT_EQ(model_file_version(m), 6u);
  const std::string bytes = serialize_model(m);
  const Model back = deserialize_model(bytes);
  EXPECT_EQ(back.features.depth.missing_depth_floor_mm, 4000);
  EXPECT_FALSE(back.no_depth);
  EXPECT_EQ(serialize_model(back), bytes);
  EXPECT_NE(describe_model(back).find("at least 4000 mm"), std::string::npos);
  EXPECT_EQ(
      back.features.hand_features().get<DepthDifference>().parameters().missing_depth_floor_mm,
      4000)
      << "the segmenter's features read it";
}

TEST(ModelFile, AColorSmoothingIsVersion8AndTheSegmentersFeaturesReadIt) {
  Model m = trained_model();
  m.features.color_smoothing_px = 2.5;
  ASSERT_EQ(model_file_version(m), 8u);
  const std::string bytes = serialize_model(m);
  const Model back = deserialize_model(bytes);
  EXPECT_EQ(back.features.color_smoothing_px, 2.5);
  EXPECT_EQ(serialize_model(back), bytes);
  EXPECT_NE(describe_model(back).find("colors smoothed per frame: Gaussian, sigma 2.50 px"),
            std::string::npos)
      << describe_model(back);
  EXPECT_EQ(back.features.hand_features().color_smoothing(), 2.5);
  m.features.color_smoothing_px = 0.0;
  EXPECT_LT(model_file_version(m), 8u) << "models without it keep the older bytes";
}

TEST(ModelFile, RejectsALeafSkinShareOutsideZeroToOne) {
  Model m = trained_model();
  std::vector<Tree> trees = m.forest.trees();
  std::size_t leaf = 0;
  while (!trees[0].nodes[leaf].is_leaf()) ++leaf;
  trees[0].nodes[leaf].threshold = 1.5f;
  m.forest = Forest(trees, m.forest.feature_count());
  const std::string message = error_of(serialize_model(m));
  EXPECT_NE(message.find("node " + std::to_string(leaf) + ": leaf skin share is not in [0, 1]"),
            std::string::npos)
      << message;
}

// Files whose checksum is valid but whose fields disagree, crafted as an attacker would: each is
// refused by name, before anything runs on it.
TEST(ModelFile, RefusesFieldsThatDisagreeOrExceedTheLimits) {
  auto refused = [](const Model& m, const std::string& expected) {
    const std::string message = error_of(serialize_model(m));
    EXPECT_NE(message.find(expected), std::string::npos)
        << "expected '" << expected << "', got: " << message;
  };
  Model m = trained_model();
  m.selected.clear();
  m.forest = Forest(m.forest.trees(), 0);
  refused(m, "selects no features");
  for (int half_size : {0, -5, 1000, 2147483647}) {
    m = trained_model();
    m.features.gabor.half_size = half_size;
    refused(m, "gabor.half_size " + std::to_string(half_size) + " is not in [1, 64]");
  }
  m = trained_model();
  m.features.gabor.sigma_start = std::nan("");
  refused(m, "gabor.sigma_start is not in");
  m = trained_model();
  m.features.gabor.gamma = -1;
  refused(m, "gabor.gamma is not in");
  m = trained_model();
  m.features.probe_pairs[3].v[1] = std::numeric_limits<float>::infinity();
  refused(m, "probe pair's offset is not a number");
  m = trained_model();
  m.importance.scaled.pop_back();
  refused(m, "an importance list has 5 values for 6 selected features");
  m = trained_model();
  m.importance.spread.push_back(1.0);
  refused(m, "an importance list has 7 values");
  for (const double sigma : {-1.0, 16.5, std::nan("")}) {
    m = trained_model();
    m.features.color_smoothing_px = sigma;
    refused(m, "the color smoothing's sigma is ");
  }
  m = trained_model();
  m.skin_threshold = 999;
  refused(m, "a skin threshold of 999 votes is outside [-1, 255]");
  // Trees that are not trees: a right child that shares the left subtree's nodes (a DAG, which
  // made an 8 KB file take exponential time), nodes nothing reaches, a chain deeper than the limit.
  TreeNode split;
  split.feature = 0;
  TreeNode leaf;
  leaf.threshold = 1.0f;
  leaf.right = 1;
  std::vector<TreeNode> dag(5, leaf);
  dag[0] = split;
  dag[0].right = 2;  // shares node 2 with node 1's subtree
  dag[1] = split;
  dag[1].right = 3;
  m = trained_model();
  m.forest = Forest({Tree{dag}}, m.forest.feature_count());
  refused(m, "tree 0 node 2 is reached out of depth-first order: the nodes are not a tree");
  std::vector<TreeNode> unreached{split, leaf, leaf, leaf};
  unreached[0].right = 2;
  m.forest = Forest({Tree{unreached}}, m.forest.feature_count());
  refused(m, "tree 0: 1 of its nodes are not reached from the root");
  // A chain: node 2i splits into leaf 2i+1 (left) and node 2i+2 (right), 100 levels deep.
  std::vector<TreeNode> chain;
  for (std::uint32_t i = 0; i < 100; ++i) {
    chain.push_back(split);
    chain.back().right = 2 * i + 2;
    chain.push_back(leaf);
  }
  chain.push_back(leaf);
  m.forest = Forest({Tree{chain}}, m.forest.feature_count());
  refused(m, "lies deeper than 64");
  chain.resize(2 * 30 + 1);  // 30 levels: a tree
  chain.back() = leaf;
  m.forest = Forest({Tree{chain}}, m.forest.feature_count());
  m.importance = Importance{};
  m.skin_threshold = m.filtered_skin_threshold = 0;  // within the one tree's votes
  EXPECT_EQ(deserialize_model(serialize_model(m)).forest.node_count(), chain.size());
}

TEST(ModelFile, SavesAtomicallyAndLoads) {
  const auto dir = std::filesystem::temp_directory_path() / "handseg_model_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "m.model";
  save_model(trained_model(), path);
  EXPECT_EQ(load_model(path).skin_threshold, 3);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename(), "m.model") << "no temporary is left behind";
  EXPECT_THROW(load_model(dir / "missing.model"), Error);
  try {
    load_model(dir);
    ADD_FAILURE() << "a directory loaded as a model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(save_model(trained_model(), dir / "no" / "such" / "folder.model"), Error);
  std::filesystem::remove_all(dir);
}

// The probes' reference focal length is kept; a version-2 file, which lacks it, reads as 525 px.
TEST(ModelFile, KeepsTheReferenceFocalLengthAndReadsVersion2) {
  Model m = trained_model();
  m.features.reference_focal_px = 612.5;
  const std::string bytes = serialize_model(m);
  EXPECT_EQ(deserialize_model(bytes).features.reference_focal_px, 612.5);
  // Version 2: the same payload without the 8 bytes after the 100 probe pairs.
  const std::size_t focal_at = 20 + 1 + (8 + 8 + 4) + (8 + 1 + 8) + 8 + 100 * 16;
  double stored = 0;
  std::memcpy(&stored, bytes.data() + focal_at, 8);
  ASSERT_EQ(stored, 612.5) << "the field's place in the file";
  std::string v2 =
      bytes.substr(0, focal_at) + bytes.substr(focal_at + 8, bytes.size() - 8 - focal_at - 8);
  v2[8] = 2;
  const std::uint64_t payload = v2.size() - 20;
  std::memcpy(v2.data() + 12, &payload, 8);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, as docs/model-format.md gives it
  for (char c : v2) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  v2.append(reinterpret_cast<const char*>(&h), 8);
  const Model old = deserialize_model(v2);
  EXPECT_EQ(old.features.reference_focal_px, 525.0);
  EXPECT_EQ(old.forest.node_count(), m.forest.node_count());
  // A reference focal length that no camera has is refused.
  m.features.reference_focal_px = 0.0;
  EXPECT_NE(error_of(serialize_model(m)).find("reference focal length"), std::string::npos);
}

TEST(ModelFile, RejectsWrongMagicVersionTruncationAndCorruption) {
  const std::string bytes = serialize_model(trained_model());
  EXPECT_NE(error_of("PK\x03\x04 not a model").find("wrong magic"), std::string::npos);
  std::string version = bytes;
  version[8] = 10;
  EXPECT_NE(error_of(version).find("version 10 is not supported"), std::string::npos);
  version[8] = 1;  // before leaves held their skin share
  EXPECT_NE(error_of(version).find("version 1 is not supported (this build reads versions 2 to 9)"),
            std::string::npos);
  for (std::size_t keep : {std::size_t{10}, std::size_t{30}, bytes.size() / 2, bytes.size() - 1}) {
    const std::string message = error_of(bytes.substr(0, keep));
    EXPECT_NE(message.find("truncated"), std::string::npos) << keep << ": " << message;
    EXPECT_NE(message.find("m.model"), std::string::npos);
  }
  EXPECT_NE(error_of(bytes + "x").find("unexpected bytes"), std::string::npos);
  // Every single-bit flip past the magic is caught (checksum, or a header check).
  for (std::size_t at = 8; at < bytes.size(); at += 7) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (at % 8)));
    EXPECT_FALSE(error_of(flipped).empty()) << "flip at byte " << at;
  }
}

TEST(ModelFile, DescribeNamesTheEssentials) {
  const std::string text = describe_model(trained_model());
  EXPECT_NE(text.find("5 trees"), std::string::npos);
  EXPECT_NE(text.find("skin threshold: 3 votes"), std::string::npos);
  EXPECT_NE(text.find("6 of the 229-feature"), std::string::npos);
}

// One checking path: what the reader refuses, save_model and a Segmenter refuse too, each
// naming the rule; a model that keeps the rules passes all three.
TEST(ModelFile, SaveLoadAndTheSegmenterCheckAModelTheSameWay) {
  const testing::TemporaryFolder dir("check-model");
  const std::filesystem::path path = dir.path() / "m.model";
  auto refused_everywhere = [&](const Model& m, const std::string& rule) {
    EXPECT_NE(error_of(serialize_model(m)), "") << "the reader refuses it (" << rule << ")";
    for (const std::string& message : {testing::error_of([&] { save_model(m, path); }),
                                       testing::error_of([&] { Segmenter s(m); }),
                                       testing::error_of([&] { check_model(m, "m"); })})
      EXPECT_NE(message.find(rule), std::string::npos) << "expected '" << rule << "': " << message;
    EXPECT_FALSE(std::filesystem::exists(path)) << "nothing written";
  };
  Model m = trained_model();
  EXPECT_NO_THROW(check_model(m, "m"));
  m.selected.pop_back();
  refused_everywhere(m, "forest reads 6 columns for 5 selected features");
  m = trained_model();
  m.selected[2] = 229;
  refused_everywhere(m, "selects feature 229 of a space of 229");
  m = trained_model();
  m.skin_threshold = 6;
  refused_everywhere(m, "skin threshold 6 is outside 0..5");
  m = trained_model();
  m.filtered_skin_threshold = -2;
  refused_everywhere(m, "post-filter threshold -2 is outside 0..5");
  m = trained_model();
  m.importance.spread[0] = std::nan("");
  refused_everywhere(m, "an importance value is not a finite number");
}

}  // namespace handseg

#pragma once
// Shared fixtures of the orf tests: forests on host vectors, toy data sets with known
// answers, and a mixed-scale three-class stream like the paper's descriptor.
#include <cstdint>
#include <memory>
#include <vector>

#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/forest.hpp"
#include "otl/orf/format_version.hpp"

namespace orf_test {

/// A forest with its own arena buffer.
struct OwnedForest {
  explicit OwnedForest(const otl::orf::ForestConfig& config)
      : buffer(otl::orf::Forest::required_bytes(config)), arena(buffer.data(), buffer.size()) {
    status = forest.init(config, arena);
  }
  std::vector<std::uint8_t> buffer;
  otl::Arena arena;
  otl::orf::Forest forest;
  otl::Status status = otl::Status::not_initialized;
};

/// Row-major samples.
struct Samples {
  std::uint32_t num_features = 0;
  std::vector<float> rows;
  std::vector<std::uint32_t> labels;

  std::size_t size() const { return labels.size(); }
  otl::Span<const float> row(std::size_t i) const {
    return otl::Span<const float>(rows.data() + i * num_features, num_features);
  }
  void add(const std::vector<float>& x, std::uint32_t label) {
    rows.insert(rows.end(), x.begin(), x.end());
    labels.push_back(label);
  }
};

/// A memory budget buying nodes_per_tree nodes per tree on average ((n + 1) / 2 leaf slots
/// per tree from the shared pool), for the rest of c as it is.
inline void set_nodes_per_tree(otl::orf::ForestConfig& c, std::uint32_t nodes_per_tree) {
  c.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(c, c.num_trees * ((nodes_per_tree + 1U) / 2U));
}

inline otl::orf::ForestConfig small_config(std::uint32_t classes, std::uint32_t features) {
  otl::orf::ForestConfig c;
  c.num_classes = classes;
  c.num_features = features;
  c.num_trees = 10;
  c.num_random_tests = 10;
  c.counter_threshold = 10;
  c.max_depth = 12;
  c.seed = 11;
  set_nodes_per_tree(c, 255);
  return c;
}

/// Two classes split by x0 > 0.5 with a 0.1 margin; the other features are noise.
inline Samples separable(std::size_t n, std::uint32_t features, std::uint64_t seed) {
  otl::Pcg32 rng(seed);
  Samples s;
  s.num_features = features;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<float> x(features);
    for (float& v : x) v = rng.uniform_float();
    const std::uint32_t label = i % 2U;
    x[0] = label == 1U ? rng.uniform_float(0.6F, 1.0F) : rng.uniform_float(0.0F, 0.4F);
    s.add(x, label);
  }
  return s;
}

/// XOR of (x0 > 0.5) and (x1 > 0.5) with a margin; scales 1 and 1000 to show scaling.
inline Samples xor_set(std::size_t n, std::uint64_t seed) {
  otl::Pcg32 rng(seed);
  Samples s;
  s.num_features = 2;
  for (std::size_t i = 0; i < n; ++i) {
    const bool a = (i & 1U) != 0U;
    const bool b = (i & 2U) != 0U;
    const float x0 = a ? rng.uniform_float(0.55F, 1.0F) : rng.uniform_float(0.0F, 0.45F);
    const float x1 = b ? rng.uniform_float(0.55F, 1.0F) : rng.uniform_float(0.0F, 0.45F);
    s.add({x0, 1000.0F * x1}, a != b ? 1U : 0U);
  }
  return s;
}

/// Three overlapping, imbalanced classes (60/25/15 %) over features of very different
/// scales (point counts ~100s, metres ~10s, fractions ~0.1), like the 61-D descriptor.
inline Samples mixed_scale(std::size_t n, std::uint32_t features, std::uint64_t seed) {
  otl::Pcg32 rng(seed);
  Samples s;
  s.num_features = features;
  for (std::size_t i = 0; i < n; ++i) {
    const float u = rng.uniform_float();
    const std::uint32_t label = u < 0.6F ? 0U : (u < 0.85F ? 1U : 2U);
    std::vector<float> x(features);
    for (std::uint32_t f = 0; f < features; ++f) {
      const float scale = f % 3U == 0U ? 500.0F : (f % 3U == 1U ? 20.0F : 0.2F);
      const float mean = static_cast<float>((label * 7U + f * 3U) % 5U) * 0.35F;
      x[f] = scale * (mean + static_cast<float>(rng.normal()) * 0.6F);
    }
    s.add(x, label);
  }
  return s;
}

inline std::vector<std::uint8_t> compact_bytes(const otl::orf::Forest& forest) {
  std::vector<std::uint8_t> bytes(forest.compact_model_bytes());
  std::size_t written = 0;
  if (forest.write_compact_model(otl::ByteSpan(bytes.data(), bytes.size()), written) != otl::Status::ok) bytes.clear();
  return bytes;
}

inline std::vector<std::uint8_t> checkpoint_bytes(const otl::orf::Forest& forest) {
  std::vector<std::uint8_t> bytes(forest.checkpoint_bytes());
  std::size_t written = 0;
  if (forest.write_checkpoint(otl::ByteSpan(bytes.data(), bytes.size()), written) != otl::Status::ok) bytes.clear();
  return bytes;
}

inline void learn_all(otl::orf::Forest& forest, const Samples& s, std::size_t begin = 0, std::size_t end = SIZE_MAX) {
  for (std::size_t i = begin; i < end && i < s.size(); ++i) (void)forest.update(s.row(i), s.labels[i]);
}

/// A forest of 3 trees of at most 15 nodes over 3 features, 2 classes, 4 tests per leaf:
/// its compact model and checkpoint are a few hundred bytes.
inline otl::orf::ForestConfig tiny_config() {
  otl::orf::ForestConfig c = small_config(2, 3);
  c.num_trees = 3;
  c.num_random_tests = 4;
  c.counter_threshold = 5;
  set_nodes_per_tree(c, 15);
  return c;
}

/// tiny_config() trained on 300 samples.
struct TinyForest {
  TinyForest() : owned(tiny_config()) {
    const Samples s = mixed_scale(300, 3, 17);
    for (std::size_t i = 0; i < s.size(); ++i) (void)owned.forest.update(s.row(i), s.labels[i] % 2U);
  }
  OwnedForest owned;
};

inline otl::ConstByteSpan view(const std::vector<std::uint8_t>& bytes) {
  return otl::ConstByteSpan(bytes.data(), bytes.size());
}

/// Rewrites the trailing CRC-32 of a model or checkpoint after a patch.
inline void reseal(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t crc = otl::crc32(otl::ConstByteSpan(bytes.data(), bytes.size() - 4));
  for (std::size_t i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

/// Field offsets of the checkpoint format this build writes (format 4, docs/model-format.md):
/// everything after the framing, a forest without the replay buffer.
struct CheckpointAt {
  static constexpr std::size_t kConfig = otl::orf::kCheckpointFramingBytes;
  static constexpr std::size_t kClasses = kConfig;
  static constexpr std::size_t kFeatures = kConfig + 4;
  static constexpr std::size_t kTrees = kConfig + 8;
  static constexpr std::size_t kMaxDepth = kConfig + 12;
  static constexpr std::size_t kTests = kConfig + 16;
  static constexpr std::size_t kProjection = kConfig + 20;
  static constexpr std::size_t kSeed = kConfig + 44;
  static constexpr std::size_t kBudget = kConfig + 52;
  static constexpr std::size_t kStats = kConfig + 84;          ///< 9 x u64 after the forest's PCG32
  static constexpr std::size_t kFeatureRanges = kConfig + 156;  ///< 2F x f32, then the tree records
};
/// Field offsets of the compact model format this build writes (format 2): the header counts.
struct CompactModelAt {
  static constexpr std::size_t kShift = otl::orf::kCompactModelHeaderBytes - otl::orf::kCompactModelV1HeaderBytes;
  static constexpr std::size_t kClasses = 6 + kShift;
  static constexpr std::size_t kTotalNodes = 12 + kShift;
  static constexpr std::size_t kTotalLeaves = 16 + kShift;
  static constexpr std::size_t kSize = 20 + kShift;
  static constexpr std::size_t kFeatureMap = otl::orf::kCompactModelHeaderBytes;
};

/// `bytes` (a file of the format this build writes) as the format before the release stamp,
/// as the releases before it wrote it: the 8 stamp bytes after the version removed, the
/// version set to `version` (compact model 1; checkpoint 3 or 2: the same layout), the size
/// field fixed and the CRC resealed.  So every test can also prove the old formats read.
inline std::vector<std::uint8_t> without_release_stamp(const std::vector<std::uint8_t>& bytes, std::uint16_t version) {
  constexpr std::size_t kAfterStamp = otl::orf::kReleaseStampAt + otl::orf::kReleaseStampBytes;
  if (bytes.size() < kAfterStamp + 24U) return {};
  std::vector<std::uint8_t> old(bytes.size() - otl::orf::kReleaseStampBytes);
  for (std::size_t i = 0; i < old.size(); ++i) old[i] = bytes[i < otl::orf::kReleaseStampAt ? i : i + otl::orf::kReleaseStampBytes];
  old[4] = static_cast<std::uint8_t>(version);
  old[5] = static_cast<std::uint8_t>(version >> 8);
  const bool checkpoint = otl::orf::identify_model_file(view(bytes)).kind == otl::orf::ModelFileKind::checkpoint;
  const std::size_t size_at = checkpoint ? otl::orf::kCheckpointV3FramingBytes - 8U : 20U;
  const std::uint64_t size = old.size();
  for (std::size_t i = 0; i < (checkpoint ? 8U : 4U); ++i) old[size_at + i] = static_cast<std::uint8_t>(size >> (8 * i));
  reseal(old);
  return old;
}

template <class Model>
double accuracy(const Model& model, const Samples& s) {
  std::size_t correct = 0;
  std::vector<float> distribution(8);
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::uint32_t label = 99;
    if (model.predict(s.row(i), otl::Span<float>(distribution.data(), distribution.size()), label) == otl::Status::ok &&
        label == s.labels[i]) {
      ++correct;
    }
  }
  return static_cast<double>(correct) / static_cast<double>(s.size());
}

}  // namespace orf_test

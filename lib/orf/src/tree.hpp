#pragma once
// Internals of one tree: index-based node pool, leaf statistics, random tests.
//
// Nodes live in a fixed pool and are never freed; a split takes the next two slots, so the
// children of a split node are always (child, child + 1) and child > the node's index.
// Split nodes keep only their test; leaves point at a leaf slot holding the statistics
// (visit counter, class counts, N random tests with per-side class counts).  A split
// reuses the parent's leaf slot for the left child and takes the next one for the right,
// so a tree with n nodes uses (n + 1) / 2 slots.

#include <cstddef>
#include <cstdint>

#include "otl/core/random.hpp"
#include "otl/orf/forest_config.hpp"
#include "otl/orf/orf_limits.hpp"

namespace otl::orf::detail {

/// Weight and threshold grids shared by the forest and the compact model, so both route
/// every sample through exactly the same float operations.
constexpr float kWeightStep = 1.0F / 127.0F;
constexpr float kThresholdStep = 1.0F / 4096.0F;
constexpr std::int32_t kWeightMax = 127;

inline float weight_value(std::int8_t q) noexcept { return static_cast<float>(q) * kWeightStep; }
inline float threshold_value(std::int16_t q) noexcept { return static_cast<float>(q) * kThresholdStep; }

struct RandomTest {
  std::uint16_t feature[kMaxProjectionFeatures];
  std::int8_t weight[kMaxProjectionFeatures];
  std::int16_t threshold;
};

/// g(x) = sum_j w_j x[f_j] > theta: go right.  The P = 2 path is the paper's and the hot
/// one; it adds in the same order as the loop (0 + a + b and a + b only differ in the sign
/// of a zero, which no comparison sees).
inline bool goes_right(const RandomTest& test, std::uint32_t projection, const float* scaled) noexcept {
  float g = 0.0F;
  if (projection == 2) {
    g = weight_value(test.weight[0]) * scaled[test.feature[0]] + weight_value(test.weight[1]) * scaled[test.feature[1]];
  } else {
    for (std::uint32_t j = 0; j < projection; ++j) g += weight_value(test.weight[j]) * scaled[test.feature[j]];
  }
  return g > threshold_value(test.threshold);
}

struct Node {
  std::uint32_t child;  ///< split: left child (right = child + 1); leaf: leaf slot
  RandomTest test;      ///< split nodes only
  std::uint8_t depth;
  std::uint8_t is_leaf;
};

struct LeafHead {
  std::uint32_t counter;         ///< visits since creation
  std::uint32_t parent_counter;  ///< class counts inherited at creation
};

struct Tree {
  Pcg32 rng{0};
  Node* nodes = nullptr;
  LeafHead* leaves = nullptr;
  std::uint32_t* label_counts = nullptr;  ///< [slot][K], inherited + own
  RandomTest* tests = nullptr;            ///< [slot][N]
  std::uint32_t* test_counts = nullptr;   ///< [slot][N][side][K], side 0 = left (false), 1 = right (true)
  std::uint32_t node_count = 0;
  std::uint32_t leaf_count = 0;
  std::uint64_t oob_samples = 0;
  std::uint64_t oob_errors = 0;
  std::uint64_t splits_refused_pool_full = 0;
};

/// Read-only facts a tree operation needs from the forest.
struct TreeContext {
  const ForestConfig* config;
  const float* draw_lo;  ///< per feature: scaled range thresholds are drawn from
  const float* draw_hi;
};

enum class UpdateOutcome : std::uint8_t { learned, split, refused_pool_full };

std::size_t leaf_capacity(const ForestConfig& config) noexcept;

/// Stores the tree's arrays (from the forest's arena) and plants the root leaf.
void plant_root(Tree& tree, const TreeContext& context) noexcept;
/// One visit of a (scaled) sample: leaf statistics, then the split rule.
UpdateOutcome update_tree(Tree& tree, const TreeContext& context, const float* scaled, std::uint32_t label) noexcept;
/// Index of the leaf node the sample reaches.
std::uint32_t find_leaf(const Tree& tree, std::uint32_t projection, const float* scaled) noexcept;
/// Adds the leaf's class frequencies to votes[K] (uniform for an empty leaf).
void add_leaf_vote(const Tree& tree, std::uint32_t leaf_node, std::uint32_t num_classes, float* votes) noexcept;
/// The leaf's own label: argmax of its class counts, ties to the lower id (0 when empty).
std::uint32_t leaf_label(const Tree& tree, std::uint32_t leaf_node, std::uint32_t num_classes) noexcept;
/// Deepest leaf of the tree.
std::uint32_t tree_depth(const Tree& tree) noexcept;

/// Draws a fresh random test with the tree's generator.
void draw_test(Pcg32& rng, const TreeContext& context, RandomTest& test) noexcept;

/// Index of the first maximum of values[0..count).
template <class T>
std::uint32_t first_argmax(const T* values, std::uint32_t count) noexcept {
  std::uint32_t best = 0;
  for (std::uint32_t k = 1; k < count; ++k) {
    if (values[k] > values[best]) best = k;
  }
  return best;
}

}  // namespace otl::orf::detail

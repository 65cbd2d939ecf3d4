#pragma once
// Internals of one tree: index-based node pool, leaf statistics, random tests.
//
// Nodes live in a per-tree pool; a split takes the next two, so the children of a split
// node are always (child, child + 1) and child > the node's index; a replaced tree returns
// them all at once (node_count back to 1).  Split nodes keep only their test; leaves point
// at a leaf slot holding the statistics (visit counter, class counts, N random tests with
// per-side class counts).  Leaf slots come from one pool shared by all trees: a split
// reuses the parent's slot for the left child and acquires one for the right, so a tree
// with n nodes holds (n + 1) / 2 slots; a replaced tree releases them.

#include <cstddef>
#include <cstdint>

#include "otl/core/index_pool.hpp"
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
/// Exact inverses of weight_value / threshold_value on their grids (leaves keep the float
/// values the hot loop uses; the quantized ones are recovered for splits and checkpoints).
/// weight_value(q) * 127 is within 3e-5 of q, so rounding recovers q; q / 4096 is exact.
inline std::int8_t weight_grid(float w) noexcept {
  const float v = w * 127.0F;
  return static_cast<std::int8_t>(v < 0.0F ? v - 0.5F : v + 0.5F);
}
inline std::int16_t threshold_grid(float t) noexcept { return static_cast<std::int16_t>(t * 4096.0F); }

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
  RandomTest test;      ///< split nodes only (all zero in a leaf); set with set_node_test()
  std::uint8_t depth;
  std::uint8_t is_leaf;
  /// The test's weights and threshold as the floats the decision uses, so walks do not
  /// convert grid codes at every node.
  float weight[kMaxProjectionFeatures];
  float threshold;
};

/// Sets the node's test and its float decision values.
inline void set_node_test(Node& node, RandomTest test) noexcept {
  node.test = test;
  for (std::size_t j = 0; j < kMaxProjectionFeatures; ++j) node.weight[j] = weight_value(test.weight[j]);
  node.threshold = threshold_value(test.threshold);
}

/// goes_right() of the node's test, from its float decision values (the same values).
inline bool node_goes_right(const Node& node, std::uint32_t projection, const float* scaled) noexcept {
  float g = 0.0F;
  if (projection == 2) {
    g = node.weight[0] * scaled[node.test.feature[0]] + node.weight[1] * scaled[node.test.feature[1]];
  } else {
    for (std::uint32_t j = 0; j < projection; ++j) g += node.weight[j] * scaled[node.test.feature[j]];
  }
  return g > node.threshold;
}

struct LeafHead {
  std::uint32_t counter;         ///< visits since creation
  std::uint32_t parent_counter;  ///< class counts inherited at creation
};

/// A leaf's N random tests are stored as structure-of-arrays so the per-visit loop over
/// them reads contiguous features, weights and thresholds (and the weights and thresholds
/// as the floats the decision uses, not their grid codes).
struct Tree {
  Pcg32 rng{0};
  Node* nodes = nullptr;         ///< this tree's node pool, max_nodes entries
  IndexPoolRef* slots = nullptr; ///< the forest's leaf-slot pool; the arrays below are indexed by its slots
  LeafHead* leaves = nullptr;
  std::uint32_t* label_counts = nullptr;     ///< [slot][K], inherited + own
  std::uint16_t* test_features = nullptr;    ///< [slot][P][N]
  float* test_weights = nullptr;             ///< [slot][P][N], weight_value() of the grid code
  float* test_thresholds = nullptr;          ///< [slot][N], threshold_value() of the grid code
  std::uint32_t* test_counts = nullptr;   ///< [slot][N][side][K], side 0 = left (false), 1 = right (true)
  std::uint32_t max_nodes = 0;
  std::uint32_t node_count = 0;
  std::uint32_t leaf_count = 0;
  std::uint64_t oob_samples = 0;     ///< since init, over every regrowth of this tree
  std::uint64_t oob_errors = 0;
  std::uint64_t splits_refused = 0;  ///< since init
  std::uint64_t splits = 0;          ///< since init (the current tree has (node_count - 1) / 2)
  std::uint64_t replaced = 0;        ///< times this tree was discarded and regrown
  std::uint64_t age = 0;             ///< samples the forest learned since this tree was planted
  std::uint32_t window_oob_samples = 0;  ///< OOB samples since the last replacement check
  std::uint32_t window_oob_errors = 0;
};

/// Read-only facts a tree operation needs from the forest.
struct TreeContext {
  const ForestConfig* config;
  const float* draw_lo;  ///< per feature: scaled range thresholds are drawn from
  const float* draw_hi;
};

enum class UpdateOutcome : std::uint8_t { learned, split, refused_pool_full };

/// Asks the cache for the statistics a visit of the leaf node will touch (a hint only).
void prefetch_leaf(const Tree& tree, const ForestConfig& config, std::uint32_t leaf_node) noexcept;

/// Test i of leaf slot `slot`, as grid codes.
RandomTest leaf_test(const Tree& tree, const ForestConfig& config, std::uint32_t slot, std::uint32_t i) noexcept;
/// Stores test i of leaf slot `slot`.
void store_leaf_test(Tree& tree, const ForestConfig& config, std::uint32_t slot, std::uint32_t i,
                     const RandomTest& test) noexcept;

/// Plants the root leaf of an empty tree (its arrays and pools set), one slot from the pool.
void plant_root(Tree& tree, const TreeContext& context) noexcept;
/// Discards the tree: every leaf slot back to the pool, every node back to its node pool,
/// then a fresh root (drawn with the tree's own generator, which runs on).
void replant(Tree& tree, const TreeContext& context) noexcept;
/// One visit of a (scaled) sample: leaf statistics, then the split rule.  `leaf` is where
/// the walk to the sample's leaf starts (0, the root, or the leaf an earlier visit of the
/// same sample reached: a split only changes the tree below it) and receives the leaf.
UpdateOutcome update_tree(Tree& tree, const TreeContext& context, const float* scaled, std::uint32_t label,
                          std::uint32_t& leaf) noexcept;
inline UpdateOutcome update_tree(Tree& tree, const TreeContext& context, const float* scaled,
                                 std::uint32_t label) noexcept {
  std::uint32_t leaf = 0;
  return update_tree(tree, context, scaled, label, leaf);
}
/// Index of the leaf node the sample reaches, walking down from `start` (default the root).
std::uint32_t find_leaf(const Tree& tree, std::uint32_t projection, const float* scaled,
                        std::uint32_t start = 0) noexcept;
/// Leaf nodes reached by the sample in trees[0..count), count <= kLeafBatch, walked in
/// lockstep so the trees' dependent load chains overlap.
constexpr std::size_t kLeafBatch = 8;
void find_leaves(const Tree* trees, std::size_t count, std::uint32_t projection, const float* scaled,
                 std::uint32_t* leaves) noexcept;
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

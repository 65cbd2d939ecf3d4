#include "tree.hpp"

#include <cmath>

#include "split_score.hpp"

namespace otl::orf::detail {
namespace {

std::uint32_t classes(const TreeContext& c) noexcept { return c.config->num_classes; }
std::uint32_t tests_per_leaf(const TreeContext& c) noexcept { return c.config->num_random_tests; }

std::uint32_t* label_counts_of(const Tree& tree, std::uint32_t slot, std::uint32_t num_classes) noexcept {
  return tree.label_counts + static_cast<std::size_t>(slot) * num_classes;
}
/// First entry of the leaf's test arrays with P values per test ([slot][P][N]).
std::size_t projected_at(const ForestConfig& c, std::uint32_t slot) noexcept {
  return static_cast<std::size_t>(slot) * c.num_projection_features * c.num_random_tests;
}
/// Counts of test i, side 0 (left) then side 1 (right), K each.
std::uint32_t* test_counts_of(const Tree& tree, const TreeContext& c, std::uint32_t slot, std::uint32_t i) noexcept {
  const std::size_t per_test = 2U * static_cast<std::size_t>(classes(c));
  return tree.test_counts + (static_cast<std::size_t>(slot) * tests_per_leaf(c) + i) * per_test;
}

std::int32_t clamp_grid(double v) noexcept {
  if (v < -32767.0) return -32767;
  if (v > 32767.0) return 32767;
  return static_cast<std::int32_t>(v);
}

void draw_features(Pcg32& rng, std::uint32_t num_features, std::uint32_t projection, RandomTest& test) noexcept {
  for (std::uint32_t j = 0; j < projection; ++j) {
    bool fresh = false;
    while (!fresh) {  // rejection keeps the features distinct; projection <= 4 << F in practice
      test.feature[j] = static_cast<std::uint16_t>(rng.uniform_u32(num_features));
      fresh = true;
      for (std::uint32_t i = 0; i < j; ++i) fresh = fresh && test.feature[i] != test.feature[j];
    }
    const std::int32_t magnitude = rng.uniform_int(1, kWeightMax);  // no zero weight: every feature counts
    test.weight[j] = static_cast<std::int8_t>((rng.next_u32() & 1U) != 0U ? -magnitude : magnitude);
  }
}

/// Fresh leaf in `slot` with inherited class counts and new tests.
void init_leaf(Tree& tree, const TreeContext& c, std::uint32_t node, std::uint32_t slot, std::uint32_t depth,
               const std::uint32_t* inherited) noexcept {
  const std::uint32_t k_count = classes(c);
  Node& n = tree.nodes[node];
  n = Node{};
  n.child = slot;
  n.depth = static_cast<std::uint8_t>(depth);
  n.is_leaf = 1;
  std::uint32_t* labels = label_counts_of(tree, slot, k_count);
  std::uint32_t sum = 0;
  for (std::uint32_t k = 0; k < k_count; ++k) {
    labels[k] = inherited != nullptr ? inherited[k] : 0U;
    sum += labels[k];
  }
  tree.leaves[slot] = LeafHead{0U, sum};
  for (std::uint32_t i = 0; i < tests_per_leaf(c); ++i) {
    RandomTest test{};
    draw_test(tree.rng, c, test);
    store_leaf_test(tree, *c.config, slot, i, test);
    std::uint32_t* counts = test_counts_of(tree, c, slot, i);
    for (std::uint32_t k = 0; k < 2U * k_count; ++k) counts[k] = 0;
  }
}

bool is_pure(const Tree& tree, std::uint32_t slot, std::uint32_t num_classes) noexcept {
  const std::uint32_t* labels = label_counts_of(tree, slot, num_classes);
  std::uint32_t non_zero = 0;
  for (std::uint32_t k = 0; k < num_classes; ++k) non_zero += labels[k] != 0U ? 1U : 0U;
  return non_zero <= 1;
}

/// Index of the best test (first maximum) and its score.
std::uint32_t best_test(const Tree& tree, const TreeContext& c, std::uint32_t slot, double& best_score) noexcept {
  std::uint32_t best = 0;
  best_score = -1e10;
  ParentEntropy parent;  // every test sees the leaf's same class counts: H0 is computed once
  for (std::uint32_t i = 0; i < tests_per_leaf(c); ++i) {
    const std::uint32_t* counts = test_counts_of(tree, c, slot, i);
    const double s = split_score(c.config->score_formula, counts, counts + classes(c), classes(c), parent);
    if (s > best_score) {
      best_score = s;
      best = i;
    }
  }
  return best;
}

void split_leaf(Tree& tree, const TreeContext& c, std::uint32_t node, std::uint32_t best) noexcept {
  const std::uint32_t k_count = classes(c);
  const std::uint32_t slot = tree.nodes[node].child;
  const std::uint32_t depth = tree.nodes[node].depth;
  std::uint32_t left_counts[kMaxClasses];
  std::uint32_t right_counts[kMaxClasses];
  const std::uint32_t* counts = test_counts_of(tree, c, slot, best);
  for (std::uint32_t k = 0; k < k_count; ++k) {
    left_counts[k] = counts[k];
    right_counts[k] = counts[k_count + k];
  }
  const RandomTest test = leaf_test(tree, *c.config, slot, best);
  const std::uint32_t child = tree.node_count;
  tree.node_count += 2;
  ++tree.leaf_count;
  ++tree.splits;
  const std::uint32_t right_slot = tree.slots->acquire();  // the caller checked one is free
  Node& parent = tree.nodes[node];
  parent.is_leaf = 0;
  parent.child = child;
  set_node_test(parent, test);
  init_leaf(tree, c, child, slot, depth + 1, left_counts);
  init_leaf(tree, c, child + 1, right_slot, depth + 1, right_counts);
}

}  // namespace

void draw_test(Pcg32& rng, const TreeContext& c, RandomTest& test) noexcept {
  test = RandomTest{};
  const std::uint32_t projection = c.config->num_projection_features;
  draw_features(rng, c.config->num_features, projection, test);
  // The threshold is uniform over the projection's range on the box of scaled feature
  // ranges, on the 1/4096 grid the compact model stores.
  float lo = 0.0F;
  float hi = 0.0F;
  for (std::uint32_t j = 0; j < projection; ++j) {
    const float w = weight_value(test.weight[j]);
    const float a = w * c.draw_lo[test.feature[j]];
    const float b = w * c.draw_hi[test.feature[j]];
    lo += a < b ? a : b;
    hi += a < b ? b : a;
  }
  const std::int32_t q_lo = clamp_grid(std::ceil(static_cast<double>(lo) * 4096.0));
  std::int32_t q_hi = clamp_grid(std::floor(static_cast<double>(hi) * 4096.0));
  if (q_hi < q_lo) q_hi = q_lo;
  test.threshold = static_cast<std::int16_t>(rng.uniform_int(q_lo, q_hi));
}

void plant_root(Tree& tree, const TreeContext& context) noexcept {
  tree.node_count = 1;
  tree.leaf_count = 1;
  init_leaf(tree, context, 0, tree.slots->acquire(), 0, nullptr);
}

void replant(Tree& tree, const TreeContext& context) noexcept {
  for (std::uint32_t i = 0; i < tree.node_count; ++i) {
    if (tree.nodes[i].is_leaf != 0) (void)tree.slots->release(tree.nodes[i].child);
  }
  plant_root(tree, context);
}

std::uint32_t find_leaf(const Tree& tree, std::uint32_t projection, const float* scaled, std::uint32_t start) noexcept {
  std::uint32_t node = start;
  while (tree.nodes[node].is_leaf == 0) {
    const Node& n = tree.nodes[node];
    node = node_goes_right(n, projection, scaled) ? n.child + 1U : n.child;
  }
  return node;
}

void find_leaves(const Tree* trees, std::size_t count, std::uint32_t projection, const float* scaled,
                 std::uint32_t* leaves) noexcept {
  // Branch-free steps: a tree that has reached its leaf stays there (a leaf's test is all
  // zero, feature 0, so evaluating it reads in bounds and changes nothing).
  const Node* pools[kLeafBatch];
  std::uint32_t node[kLeafBatch];
  for (std::size_t g = 0; g < kLeafBatch; ++g) {
    pools[g] = trees[g < count ? g : 0].nodes;
    node[g] = 0;
  }
  for (std::size_t step = 0; step <= kMaxDepth; ++step) {
    std::uint32_t splits = 0;
    for (std::size_t g = 0; g < kLeafBatch; ++g) {
      const Node& n = pools[g][node[g]];
      const std::uint32_t next = n.child + (node_goes_right(n, projection, scaled) ? 1U : 0U);
      const std::uint32_t split = n.is_leaf == 0 ? 1U : 0U;
      node[g] = split != 0U ? next : node[g];
      splits += split;
    }
    if (splits == 0) break;
  }
  for (std::size_t g = 0; g < count; ++g) leaves[g] = node[g];
}

namespace {

/// side[i] = K when the sample goes right at test i of the leaf, 0 when it goes left: the
/// offset of its count within the test's [side][K] block (same float operations as
/// goes_right() on the grid codes; a mask, not a branch, so the loop vectorises).
void test_sides(const Tree& tree, const ForestConfig& c, std::uint32_t slot, const float* scaled,
                std::uint32_t* side) noexcept {
  const std::uint32_t right_offset = c.num_classes;
  const std::uint32_t n = c.num_random_tests;
  const std::uint32_t projection = c.num_projection_features;
  const std::uint16_t* f = tree.test_features + projected_at(c, slot);
  const float* w = tree.test_weights + projected_at(c, slot);
  const float* theta = tree.test_thresholds + static_cast<std::size_t>(slot) * n;
  if (projection == 2) {
    const std::uint16_t* f1 = f + n;
    const float* w1 = w + n;
    for (std::uint32_t i = 0; i < n; ++i) {
      side[i] = w[i] * scaled[f[i]] + w1[i] * scaled[f1[i]] > theta[i] ? right_offset : 0U;
    }
    return;
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    float g = 0.0F;
    for (std::uint32_t j = 0; j < projection; ++j) g += w[j * n + i] * scaled[f[j * n + i]];
    side[i] = g > theta[i] ? right_offset : 0U;
  }
}

}  // namespace

namespace {

void prefetch_bytes(const void* p, std::size_t bytes) noexcept {
#if defined(__GNUC__)
  const char* c = static_cast<const char*>(p);
  for (std::size_t at = 0; at < bytes; at += 64) __builtin_prefetch(c + at);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace

void prefetch_leaf(const Tree& tree, const ForestConfig& c, std::uint32_t leaf_node) noexcept {
  const std::uint32_t slot = tree.nodes[leaf_node].child;
  const std::size_t n = c.num_random_tests;
  const std::size_t projected = n * c.num_projection_features;
  prefetch_bytes(tree.test_features + projected_at(c, slot), projected * sizeof(std::uint16_t));
  prefetch_bytes(tree.test_weights + projected_at(c, slot), projected * sizeof(float));
  prefetch_bytes(tree.test_thresholds + slot * n, n * sizeof(float));
  prefetch_bytes(tree.test_counts + slot * n * 2U * c.num_classes, n * 2U * c.num_classes * sizeof(std::uint32_t));
}

RandomTest leaf_test(const Tree& tree, const ForestConfig& c, std::uint32_t slot, std::uint32_t i) noexcept {
  RandomTest test{};
  const std::size_t at = projected_at(c, slot) + i;
  for (std::uint32_t j = 0; j < c.num_projection_features; ++j) {
    test.feature[j] = tree.test_features[at + static_cast<std::size_t>(j) * c.num_random_tests];
    test.weight[j] = weight_grid(tree.test_weights[at + static_cast<std::size_t>(j) * c.num_random_tests]);
  }
  test.threshold = threshold_grid(tree.test_thresholds[static_cast<std::size_t>(slot) * c.num_random_tests + i]);
  return test;
}

void store_leaf_test(Tree& tree, const ForestConfig& c, std::uint32_t slot, std::uint32_t i,
                     const RandomTest& test) noexcept {
  const std::size_t at = projected_at(c, slot) + i;
  for (std::uint32_t j = 0; j < c.num_projection_features; ++j) {
    tree.test_features[at + static_cast<std::size_t>(j) * c.num_random_tests] = test.feature[j];
    tree.test_weights[at + static_cast<std::size_t>(j) * c.num_random_tests] = weight_value(test.weight[j]);
  }
  tree.test_thresholds[static_cast<std::size_t>(slot) * c.num_random_tests + i] = threshold_value(test.threshold);
}

UpdateOutcome update_tree(Tree& tree, const TreeContext& c, const float* scaled, std::uint32_t label,
                          std::uint32_t& leaf) noexcept {
  const ForestConfig& config = *c.config;
  const std::uint32_t node = find_leaf(tree, config.num_projection_features, scaled, leaf);
  leaf = node;
  const std::uint32_t slot = tree.nodes[node].child;
  // Locals, not config fields, in the loop: the count stores could alias them otherwise.
  const std::uint32_t num_tests = config.num_random_tests;
  const std::uint32_t stride = 2U * config.num_classes;
  std::uint32_t side[kMaxRandomTests];
  test_sides(tree, config, slot, scaled, side);
  std::uint32_t* left = test_counts_of(tree, c, slot, 0) + label;  // test i: [2K i + label], right side + K
  for (std::uint32_t i = 0; i < num_tests; ++i, left += stride) ++left[side[i]];
  LeafHead& head = tree.leaves[slot];
  ++head.counter;
  ++label_counts_of(tree, slot, config.num_classes)[label];

  if (head.counter < config.counter_threshold || tree.nodes[node].depth >= config.max_depth ||
      is_pure(tree, slot, config.num_classes)) {
    return UpdateOutcome::learned;
  }
  if (tree.node_count + 2U > tree.max_nodes || tree.slots->available() == 0) {
    ++tree.splits_refused;
    return UpdateOutcome::refused_pool_full;
  }
  double score = 0.0;
  const std::uint32_t best = best_test(tree, c, slot, score);
  if (!(score > static_cast<double>(config.min_gain))) return UpdateOutcome::learned;
  split_leaf(tree, c, node, best);
  return UpdateOutcome::split;
}

void add_leaf_vote(const Tree& tree, std::uint32_t leaf_node, std::uint32_t num_classes, float* votes) noexcept {
  const std::uint32_t slot = tree.nodes[leaf_node].child;
  const LeafHead& head = tree.leaves[slot];
  const std::uint32_t total = head.counter + head.parent_counter;
  if (total == 0) {
    const float uniform = 1.0F / static_cast<float>(num_classes);
    for (std::uint32_t k = 0; k < num_classes; ++k) votes[k] += uniform;
    return;
  }
  const std::uint32_t* labels = label_counts_of(tree, slot, num_classes);
  for (std::uint32_t k = 0; k < num_classes; ++k) votes[k] += static_cast<float>(labels[k]) / static_cast<float>(total);
}

std::uint32_t leaf_label(const Tree& tree, std::uint32_t leaf_node, std::uint32_t num_classes) noexcept {
  return first_argmax(label_counts_of(tree, tree.nodes[leaf_node].child, num_classes), num_classes);
}

std::uint32_t tree_depth(const Tree& tree) noexcept {
  std::uint32_t depth = 0;
  for (std::uint32_t i = 0; i < tree.node_count; ++i) {
    if (tree.nodes[i].is_leaf != 0 && tree.nodes[i].depth > depth) depth = tree.nodes[i].depth;
  }
  return depth;
}

}  // namespace otl::orf::detail

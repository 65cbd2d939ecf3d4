// Split rules, split scores and bagging of the Online Random Forest, checked on one tree
// driven visit by visit (internals from lib/orf/src) and against hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "split_score.hpp"
#include "test_orf_support.hpp"
#include "tree.hpp"

using otl::orf::ForestConfig;
using otl::orf::ScoreFormula;
namespace d = otl::orf::detail;

namespace {

/// One tree on host vectors, visited directly (no Poisson draws in between).
struct TreeFixture {
  /// A tree with a node pool of max_nodes and its own leaf-slot pool of (max_nodes + 1) / 2
  /// slots, or `slots` when given (fewer: the slot pool runs out first).
  explicit TreeFixture(const ForestConfig& c, std::uint32_t max_nodes = 511, std::uint32_t slots = 0)
      : config(c), pool_bytes(4 * 1024 * 1024), pool_arena(pool_bytes.data(), pool_bytes.size()) {
    if (slots == 0) slots = (max_nodes + 1U) / 2U;
    REQUIRE(pool.init(pool_arena, slots) == otl::Status::ok);
    nodes.resize(max_nodes);
    tree.max_nodes = max_nodes;
    tree.slots = &pool;
    leaves.resize(slots);
    labels.resize(slots * c.num_classes);
    features.resize(slots * c.num_random_tests * c.num_projection_features);
    weights.resize(features.size());
    thresholds.resize(slots * c.num_random_tests);
    counts.resize(slots * c.num_random_tests * 2U * c.num_classes);
    lo.assign(c.num_features, 0.0F);
    hi.assign(c.num_features, 1.0F);
    tree.rng.seed_with(5, 1);
    tree.nodes = nodes.data();
    tree.leaves = leaves.data();
    tree.label_counts = labels.data();
    tree.test_features = features.data();
    tree.test_weights = weights.data();
    tree.test_thresholds = thresholds.data();
    tree.test_counts = counts.data();
    context = d::TreeContext{&config, lo.data(), hi.data()};
    d::plant_root(tree, context);
  }
  d::UpdateOutcome visit(const std::vector<float>& x, std::uint32_t label) {
    return d::update_tree(tree, context, x.data(), label);
  }

  ForestConfig config;
  std::vector<std::uint8_t> pool_bytes;
  otl::Arena pool_arena;
  otl::BoundedIndexPool pool;
  std::vector<d::Node> nodes;
  std::vector<d::LeafHead> leaves;
  std::vector<std::uint32_t> labels;
  std::vector<std::uint16_t> features;
  std::vector<float> weights;
  std::vector<float> thresholds;
  std::vector<std::uint32_t> counts;
  std::vector<float> lo;
  std::vector<float> hi;
  d::Tree tree;
  d::TreeContext context{};
};

ForestConfig rule_config() {
  ForestConfig c = orf_test::small_config(2, 2);
  c.counter_threshold = 10;
  c.max_depth = 20;
  return c;
}

/// Visit i of an alternating two-class stream on a grid (class = x0 > 0.5).
std::vector<float> grid_point(std::uint32_t i) {
  return {static_cast<float>(i % 10U) / 9.0F, static_cast<float>((i / 10U) % 10U) / 9.0F};
}
std::uint32_t grid_label(std::uint32_t i) { return i % 10U >= 5U ? 1U : 0U; }

double h2(double p) { return p <= 0.0 || p >= 1.0 ? 0.0 : -p * std::log2(p) - (1 - p) * std::log2(1 - p); }

}  // namespace

TEST_CASE("gain on a hand example, information gain and the reference formula") {
  // left (false) side: 3 of class 0, 1 of class 1; right (true) side: 0 and 4.
  const std::uint32_t left[2] = {3, 1};
  const std::uint32_t right[2] = {0, 4};
  // By hand: H0 = H(3/8) = 0.954434, H1 = (4 * 0 + 4 * H(1/4)) / 8 = 0.405639.
  const double ig = d::split_score(ScoreFormula::information_gain, left, right, 2);
  CHECK(ig == Approx(0.954434 - 0.405639).epsilon(1e-5));
  CHECK(ig == Approx(h2(3.0 / 8.0) - 0.5 * h2(0.25)).epsilon(1e-12));
  // Reference: Hs = -(4/8) log2(4/8) = 0.5 only (no false-side term); 2 * IG / (H0 * Hs).
  const double ref = d::split_score(ScoreFormula::reference, left, right, 2);
  CHECK(ref == Approx(2.0 * 0.548795 / (0.954434 * 0.5)).epsilon(1e-5));
  CHECK(d::entropy_bits(left, 2) == Approx(h2(0.25)).epsilon(1e-12));
}

TEST_CASE("the reference formula prefers a lopsided test that information gain ranks lower") {
  const std::uint32_t lopsided_left[2] = {1, 0};
  const std::uint32_t lopsided_right[2] = {4, 5};
  const std::uint32_t balanced_left[2] = {4, 1};
  const std::uint32_t balanced_right[2] = {1, 4};
  const auto score = [](ScoreFormula f, const std::uint32_t* l, const std::uint32_t* r) {
    return d::split_score(f, l, r, 2);
  };
  CHECK(score(ScoreFormula::information_gain, balanced_left, balanced_right) >
        score(ScoreFormula::information_gain, lopsided_left, lopsided_right));
  CHECK(score(ScoreFormula::reference, lopsided_left, lopsided_right) >
        score(ScoreFormula::reference, balanced_left, balanced_right));
  // By hand: IG(lopsided) = 1 - 0.9 H(4/9), Hs = -0.9 log2 0.9.
  const double ig = 1.0 - 0.9 * h2(4.0 / 9.0);
  CHECK(score(ScoreFormula::reference, lopsided_left, lopsided_right) ==
        Approx(2.0 * ig / (-0.9 * std::log2(0.9))).epsilon(1e-9));
}

TEST_CASE("empty and pure test statistics score zero") {
  const std::uint32_t none[3] = {0, 0, 0};
  const std::uint32_t pure[3] = {0, 7, 0};
  for (ScoreFormula f : {ScoreFormula::information_gain, ScoreFormula::reference}) {
    CHECK(d::split_score(f, none, none, 3) == 0.0);
    CHECK(d::split_score(f, pure, none, 3) == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("a leaf splits exactly when its visit counter reaches the threshold") {
  TreeFixture t(rule_config());
  for (std::uint32_t i = 0; i < 9; ++i) CHECK(t.visit(grid_point(i * 7U), grid_label(i * 7U)) == d::UpdateOutcome::learned);
  CHECK(t.tree.node_count == 1);
  // Visits 0..8 above hold both classes, so the 10th visit splits.
  CHECK(t.visit(grid_point(63), grid_label(63)) == d::UpdateOutcome::split);
  CHECK(t.tree.node_count == 3);
  CHECK(t.tree.leaf_count == 2);
  CHECK(t.nodes[1].depth == 1);
  CHECK(t.nodes[2].depth == 1);
  // Children inherit the best test's side counts: together 10 visits.
  CHECK(t.leaves[0].parent_counter + t.leaves[1].parent_counter == 10);
}

TEST_CASE("a pure leaf never splits, however often it is visited") {
  TreeFixture t(rule_config());
  for (std::uint32_t i = 0; i < 500; ++i) CHECK(t.visit(grid_point(i), 1) == d::UpdateOutcome::learned);
  CHECK(t.tree.node_count == 1);
  CHECK(t.visit(grid_point(3), 0) == d::UpdateOutcome::split);  // one other label makes it impure
}

TEST_CASE("depth cap: nodes at max_depth never split") {
  ForestConfig c = rule_config();
  c.max_depth = 0;
  TreeFixture root_only(c);
  for (std::uint32_t i = 0; i < 300; ++i) root_only.visit(grid_point(i), grid_label(i) ^ (i % 3U == 0U ? 1U : 0U));
  CHECK(root_only.tree.node_count == 1);

  c.max_depth = 3;
  TreeFixture capped(c);
  for (std::uint32_t i = 0; i < 3000; ++i) capped.visit(grid_point(i), grid_label(i) ^ (i % 3U == 0U ? 1U : 0U));
  CHECK(capped.tree.node_count > 3);
  CHECK(d::tree_depth(capped.tree) == 3);
}

TEST_CASE("a full node pool stops splitting and counts every refused split") {
  ForestConfig c = rule_config();
  TreeFixture t(c, 3);
  std::size_t refused = 0;
  for (std::uint32_t i = 0; i < 400; ++i) {
    if (t.visit(grid_point(i), grid_label(i) ^ (i % 3U == 0U ? 1U : 0U)) == d::UpdateOutcome::refused_pool_full) {
      ++refused;
    }
  }
  CHECK(t.tree.node_count == 3);
  CHECK(refused > 0);
  CHECK(t.tree.splits_refused == refused);
}

TEST_CASE("a full leaf-slot pool refuses splits though nodes are free, and replant returns every slot") {
  ForestConfig c = rule_config();
  TreeFixture t(c, 511, 3);  // three slots: at most two splits
  std::size_t refused = 0;
  std::uint64_t visits = 0;
  for (std::uint32_t i = 0; i < 2000; ++i) {
    if (t.visit(grid_point(i), grid_label(i) ^ (i % 3U == 0U ? 1U : 0U)) == d::UpdateOutcome::refused_pool_full) {
      ++refused;
    }
    ++visits;
  }
  CHECK(t.tree.node_count == 5);
  CHECK(t.tree.leaf_count == 3);
  CHECK(t.pool.available() == 0);
  CHECK(refused > 0);
  CHECK(t.tree.splits_refused == refused);
  CHECK(t.tree.splits == 2);
  // The leaves kept learning: their counts add up to every visit.
  std::uint64_t counted = 0;
  for (std::uint32_t n = 0; n < t.tree.node_count; ++n) {
    if (t.tree.nodes[n].is_leaf != 0) counted += t.tree.leaves[t.tree.nodes[n].child].counter;
  }
  CHECK(counted > visits / 2);
  d::replant(t.tree, t.context);
  CHECK(t.tree.node_count == 1);
  CHECK(t.tree.leaf_count == 1);
  CHECK(t.pool.used() == 1);
  CHECK(t.tree.splits == 2);  // counted since the start, over regrowths
}

TEST_CASE("beta = 0 by default: no split ever sends nothing to a side (both children inherit samples)") {
  ForestConfig c = rule_config();
  CHECK(ForestConfig{}.min_gain == 0.0F);
  REQUIRE(c.min_gain == 0.0F);
  // A stream with few distinct points, many repeats and noisy labels: a test with an empty
  // side is common among the leaves' 10 tests, and each split is checked as it happens.
  for (const float noise_every : {3.0F, 5.0F}) {
    TreeFixture t(c);
    std::size_t splits = 0;
    for (std::uint32_t i = 0; i < 4000; ++i) {
      const std::uint32_t p = (i * 7U) % 4U;  // four points
      const std::vector<float> x = {p < 2U ? 0.2F : 0.8F, p % 2U == 0U ? 0.3F : 0.6F};
      const std::uint32_t label = (p >= 2U ? 1U : 0U) ^ (i % static_cast<std::uint32_t>(noise_every) == 0U ? 1U : 0U);
      if (t.visit(x, label) != d::UpdateOutcome::split) continue;
      ++splits;
      for (std::uint32_t n = 1; n < t.tree.node_count; ++n) {  // every child inherited at least one count
        if (t.tree.nodes[n].is_leaf != 0) CHECK(t.tree.leaves[t.tree.nodes[n].child].parent_counter > 0U);
      }
    }
    CHECK(splits > 0);
  }
  // With beta off (the released code), the same kind of stream does split on an empty side.
  c.min_gain = -std::numeric_limits<float>::infinity();
  TreeFixture ungated(c);
  for (std::uint32_t i = 0; i < 10; ++i) ungated.visit({0.3F, 0.7F}, i % 2U);
  REQUIRE(ungated.tree.node_count == 3);
  const std::uint32_t left = ungated.tree.leaves[ungated.tree.nodes[1].child].parent_counter;
  const std::uint32_t right = ungated.tree.leaves[ungated.tree.nodes[2].child].parent_counter;
  CHECK((left == 0U || right == 0U));
}

TEST_CASE("min_gain: no split when no test separates anything") {
  ForestConfig c = rule_config();
  c.min_gain = 0.0F;  // same point every time: every test sends all to one side, gain 0
  TreeFixture gated(c);
  for (std::uint32_t i = 0; i < 100; ++i) gated.visit({0.3F, 0.7F}, i % 2U);
  CHECK(gated.tree.node_count == 1);
  c.min_gain = -std::numeric_limits<float>::infinity();  // off, as in the released code
  TreeFixture ungated(c);
  for (std::uint32_t i = 0; i < 10; ++i) ungated.visit({0.3F, 0.7F}, i % 2U);
  CHECK(ungated.tree.node_count == 3);
}

TEST_CASE("random tests: distinct features, non-zero weights, threshold inside the projection range") {
  ForestConfig c = orf_test::small_config(3, 5);
  c.num_projection_features = 3;
  std::vector<float> lo(5, 0.0F);
  std::vector<float> hi(5, 1.0F);
  const d::TreeContext context{&c, lo.data(), hi.data()};
  otl::Pcg32 rng(3);
  for (int i = 0; i < 2000; ++i) {
    d::RandomTest test{};
    d::draw_test(rng, context, test);
    float min_g = 0.0F;
    float max_g = 0.0F;
    for (std::uint32_t j = 0; j < 3; ++j) {
      REQUIRE(test.feature[j] < 5);
      for (std::uint32_t k = 0; k < j; ++k) REQUIRE(test.feature[k] != test.feature[j]);
      REQUIRE(test.weight[j] != 0);
      const float w = d::weight_value(test.weight[j]);
      min_g += w < 0.0F ? w : 0.0F;
      max_g += w > 0.0F ? w : 0.0F;
    }
    const float theta = d::threshold_value(test.threshold);
    REQUIRE(theta >= min_g - 1.0F / 4096.0F);
    REQUIRE(theta <= max_g + 1.0F / 4096.0F);
  }
}

TEST_CASE("Poisson(1) bagging: draw histogram and out-of-bag share match e^-1 / k!") {
  otl::Pcg32 rng(2021);
  constexpr int kDraws = 200000;
  std::vector<int> histogram(16, 0);
  for (int i = 0; i < kDraws; ++i) ++histogram[std::min<std::size_t>(rng.poisson(1.0), 15)];
  double factorial = 1.0;
  for (int k = 0; k < 8; ++k) {
    if (k > 0) factorial *= k;
    const double p = std::exp(-1.0) / factorial;
    const double sigma = std::sqrt(kDraws * p * (1.0 - p));
    CHECK(std::abs(histogram[static_cast<std::size_t>(k)] - kDraws * p) < 5.0 * sigma + 1.0);
  }
  // The forest draws exactly these: the share of (tree, sample) pairs left out is e^-1.
  ForestConfig c = orf_test::small_config(2, 3);
  c.num_trees = 50;
  orf_test::OwnedForest f(c);
  const orf_test::Samples s = orf_test::separable(400, 3, 4);
  orf_test::learn_all(f.forest, s);
  std::uint64_t oob = 0;
  for (std::size_t t = 0; t < c.num_trees; ++t) oob += f.forest.tree_info(t).oob_samples;
  const double share = static_cast<double>(oob) / (50.0 * 400.0);
  CHECK(share == Approx(std::exp(-1.0)).margin(0.02));
}

TEST_CASE("leaf tests keep float weights and thresholds: the grid codes are recovered exactly") {
  for (std::int32_t q = -d::kWeightMax; q <= d::kWeightMax; ++q) {
    REQUIRE(d::weight_grid(d::weight_value(static_cast<std::int8_t>(q))) == q);
  }
  for (std::int32_t q = -32768; q <= 32767; ++q) {
    REQUIRE(d::threshold_grid(d::threshold_value(static_cast<std::int16_t>(q))) == q);
  }
  // Stored and read back through the leaf's structure-of-arrays storage.
  ForestConfig c = orf_test::small_config(3, 7);
  c.num_projection_features = 3;
  TreeFixture fixture(c);
  otl::Pcg32 rng(11);
  for (std::uint32_t i = 0; i < c.num_random_tests; ++i) {
    d::RandomTest test{};
    d::draw_test(rng, fixture.context, test);
    d::store_leaf_test(fixture.tree, c, 0, i, test);
    const d::RandomTest back = d::leaf_test(fixture.tree, c, 0, i);
    for (std::uint32_t j = 0; j < 3; ++j) {
      REQUIRE(back.feature[j] == test.feature[j]);
      REQUIRE(back.weight[j] == test.weight[j]);
    }
    REQUIRE(back.threshold == test.threshold);
  }
}

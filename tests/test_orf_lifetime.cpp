// A forest that lasts a whole drive (issue 15): pools derived from a byte budget and shared
// leaf slots, learning that goes on when they are full, tree replacement (Saffari 2009,
// temporal knowledge weighting) and feature scaling frozen after a warm-up.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <vector>

#include "otl/orf/compact_model.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_orf_support.hpp"

using otl::Span;
using otl::Status;
using otl::orf::ForestConfig;

namespace {

/// mixed_scale() with its labels rotated (0 -> 1 -> 2 -> 0) from sample `flip` on: what the
/// trees learned before is wrong afterwards, a concept drift.
orf_test::Samples drifting(std::size_t n, std::size_t flip, std::uint32_t features, std::uint64_t seed) {
  orf_test::Samples s = orf_test::mixed_scale(n, features, seed);
  for (std::size_t i = flip; i < n; ++i) s.labels[i] = (s.labels[i] + 1U) % 3U;
  return s;
}

ForestConfig drift_config() {
  ForestConfig c = orf_test::small_config(3, 8);
  c.replacement_interval_samples = 200;
  return c;
}

/// The feature map (offset, scale per feature) section of a compact model.
std::vector<std::uint8_t> feature_map(const std::vector<std::uint8_t>& model, std::uint32_t features) {
  const std::size_t at = otl::orf::kCompactModelHeaderBytes;
  return std::vector<std::uint8_t>(model.begin() + static_cast<std::ptrdiff_t>(at),
                                   model.begin() + static_cast<std::ptrdiff_t>(at + 8U * features));
}

std::uint64_t total_leaves(const otl::orf::Forest& forest) {
  std::uint64_t leaves = 0;
  for (std::size_t t = 0; t < forest.config().num_trees; ++t) leaves += forest.tree_info(t).leaf_count;
  return leaves;
}

}  // namespace

TEST_CASE("replacement: after a drift bad trees are discarded and regrown, deterministically for a seed") {
  const orf_test::Samples s = drifting(3000, 1000, 8, 41);
  orf_test::OwnedForest a(drift_config());
  orf_test::OwnedForest b(drift_config());
  orf_test::learn_all(a.forest, s, 0, 1000);
  const std::uint64_t before = a.forest.stats().trees_replaced;
  orf_test::learn_all(a.forest, s, 1000);
  orf_test::learn_all(b.forest, s);
  const otl::orf::ForestStats& st = a.forest.stats();
  INFO("replaced before the drift " << before << ", after " << st.trees_replaced);
  CHECK(st.trees_replaced > before);
  CHECK(st.trees_replaced >= a.forest.config().num_trees / 2);  // most trees were wrong after the flip
  CHECK(orf_test::checkpoint_bytes(a.forest) == orf_test::checkpoint_bytes(b.forest));
  std::uint64_t replaced = 0;
  for (std::size_t t = 0; t < a.forest.config().num_trees; ++t) {
    const otl::orf::TreeInfo info = a.forest.tree_info(t);
    replaced += info.replaced;
    CHECK(info.age + info.replaced * 200U <= st.samples_learned);
    if (info.replaced == 0) CHECK(info.age == st.samples_learned);
  }
  CHECK(replaced == st.trees_replaced);
  CHECK(total_leaves(a.forest) <= otl::orf::Forest::pools(a.forest.config()).leaf_slots);
  // Regrown trees learned the new concept: most of a fresh drifted sample set is right.
  const orf_test::Samples fresh = drifting(600, 0, 8, 42);
  const ForestConfig no_replacement = [] {
    ForestConfig c = drift_config();
    c.replacement_interval_samples = 0;
    return c;
  }();
  orf_test::OwnedForest kept(no_replacement);
  orf_test::learn_all(kept.forest, s);
  CHECK(kept.forest.stats().trees_replaced == 0);
  INFO("accuracy after the drift: replacement " << orf_test::accuracy(a.forest, fresh) << ", none "
                                                << orf_test::accuracy(kept.forest, fresh));
  CHECK(orf_test::accuracy(a.forest, fresh) > orf_test::accuracy(kept.forest, fresh));
}

TEST_CASE("replacement: a stationary, learnable stream replaces no tree") {
  const orf_test::Samples s = orf_test::separable(3000, 4, 7);
  ForestConfig c = orf_test::small_config(2, 4);
  c.replacement_interval_samples = 200;
  orf_test::OwnedForest f(c);
  orf_test::learn_all(f.forest, s);
  CHECK(f.forest.stats().trees_replaced == 0);
}

TEST_CASE("replacement frees the pool: a full forest splits again after a drift, and resumes bit-exactly") {
  ForestConfig c = drift_config();
  orf_test::set_nodes_per_tree(c, 15);  // full long before the drift
  const orf_test::Samples s = drifting(3000, 1500, 8, 43);
  orf_test::OwnedForest f(c);
  orf_test::learn_all(f.forest, s, 0, 1500);
  const otl::orf::ForestPools pools = otl::orf::Forest::pools(c);
  CHECK(total_leaves(f.forest) == pools.leaf_slots);
  const std::uint64_t refused = f.forest.stats().splits_refused;
  const std::uint64_t splits = f.forest.stats().splits;
  CHECK(refused > 0);
  const std::vector<std::uint8_t> mid = orf_test::checkpoint_bytes(f.forest);
  orf_test::learn_all(f.forest, s, 1500);
  CHECK(f.forest.stats().trees_replaced > 0);
  CHECK(f.forest.stats().splits > splits);  // regrown trees split in the freed slots
  CHECK(total_leaves(f.forest) <= pools.leaf_slots);
  CHECK(f.forest.stats().samples_lost() == 0);
  // Restoring the mid-drive checkpoint and learning the rest gives the same bytes.
  orf_test::OwnedForest resumed(c);
  REQUIRE(resumed.forest.restore_checkpoint(orf_test::view(mid)) == Status::ok);
  orf_test::learn_all(resumed.forest, s, 1500);
  CHECK(orf_test::checkpoint_bytes(resumed.forest) == orf_test::checkpoint_bytes(f.forest));
  CHECK(orf_test::compact_bytes(resumed.forest) == orf_test::compact_bytes(f.forest));
}

TEST_CASE("replacement, full pools and the frozen scaling allocate nothing after init") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  ForestConfig c = drift_config();
  orf_test::set_nodes_per_tree(c, 15);
  const orf_test::Samples s = drifting(2000, 800, 8, 44);
  orf_test::OwnedForest f(c);
  REQUIRE(f.status == Status::ok);
  std::size_t allocations = 0;
  {
    otl::test::AllocRegion region;
    orf_test::learn_all(f.forest, s);
    allocations = region.allocations();
  }
  CHECK(allocations == 0U);
  CHECK(f.forest.stats().trees_replaced > 0);
  CHECK(f.forest.stats().splits_refused > 0);
}

TEST_CASE("scaling frozen after the warm-up: a new extreme moves no split for any raw input") {
  ForestConfig c = orf_test::small_config(3, 8);
  const orf_test::Samples s = orf_test::mixed_scale(1000, 8, 45);
  orf_test::OwnedForest f(c);
  orf_test::learn_all(f.forest, s, 0, 600);
  REQUIRE(f.forest.stats().splits > 0);
  const std::vector<std::uint8_t> before = orf_test::compact_bytes(f.forest);
  // Extremes far beyond every feature's range, both ways, then ordinary samples.
  std::vector<float> extreme(8);
  for (float sign : {1.0F, -1.0F}) {
    for (float& v : extreme) v = sign * 1.0e6F;
    CHECK(f.forest.update(Span<const float>(extreme.data(), extreme.size()), 0) == Status::ok);
  }
  orf_test::learn_all(f.forest, s, 600);
  const std::vector<std::uint8_t> after = orf_test::compact_bytes(f.forest);
  // A split's decision on raw x is sum_j w_j (x_fj - offset_fj) scale_fj > theta; its test
  // never changes, and the map from raw to scaled values is byte-identical: no decision moved.
  CHECK(feature_map(after, 8) == feature_map(before, 8));
  for (std::size_t i = 0; i < 8; ++i) CHECK(f.forest.feature_max(i) < 1.0e6F);
  // Every split node of the earlier model is still there, same test (the trees only grew,
  // none was replaced on this stationary stream): the first records of each tree agree
  // on their tests (bytes 2.. of each 8-byte record: threshold, features, weights).
  CHECK(f.forest.stats().trees_replaced == 0);
  otl::orf::CompactModel m_before;
  otl::orf::CompactModel m_after;
  REQUIRE(m_before.open(orf_test::view(before)) == Status::ok);
  REQUIRE(m_after.open(orf_test::view(after)) == Status::ok);
  // Each tree's root record (the compact record's test: threshold, features, weights) is
  // unchanged for every tree that had split before: the trees only grew below it.
  std::size_t at_before = otl::orf::kCompactModelHeaderBytes + 8U * 8U + 4U * c.num_trees;
  std::size_t at_after = at_before;
  std::size_t split_roots = 0;
  for (std::size_t t = 0; t < c.num_trees; ++t) {
    if (m_before.tree_shape(t).node_count > 1) {
      ++split_roots;
      for (std::size_t i = 2; i < 8; ++i) CHECK(before[at_before + i] == after[at_after + i]);
    }
    at_before += 8U * m_before.tree_shape(t).node_count;
    at_after += 8U * m_after.tree_shape(t).node_count;
  }
  CHECK(split_roots > 0);

  // Without the freeze (warm-up longer than the stream) the same extremes move the map.
  ForestConfig moving = c;
  moving.scaling_warmup_samples = 1000000;
  orf_test::OwnedForest g(moving);
  orf_test::learn_all(g.forest, s, 0, 600);
  const std::vector<std::uint8_t> g_before = orf_test::compact_bytes(g.forest);
  for (float sign : {1.0F, -1.0F}) {
    for (float& v : extreme) v = sign * 1.0e6F;
    (void)g.forest.update(Span<const float>(extreme.data(), extreme.size()), 0);
  }
  CHECK(feature_map(orf_test::compact_bytes(g.forest), 8) != feature_map(g_before, 8));
}

TEST_CASE("scaling: a feature constant during the warm-up keeps raw units once frozen (it still counts)") {
  ForestConfig c = orf_test::small_config(2, 2);
  c.scaling_warmup_samples = 20;
  orf_test::OwnedForest f(c);
  otl::Pcg32 rng(3);
  for (int i = 0; i < 20; ++i) {  // x1 is always 5 during the warm-up
    const float x[2] = {rng.uniform_float(), 5.0F};
    REQUIRE(f.forest.update(Span<const float>(x, 2), static_cast<std::uint32_t>(i % 2)) == Status::ok);
  }
  const std::vector<std::uint8_t> model = orf_test::compact_bytes(f.forest);
  const std::vector<std::uint8_t> map = feature_map(model, 2);
  float offset1 = 0.0F;
  float scale1 = 0.0F;
  std::memcpy(&offset1, map.data() + 8, 4);
  std::memcpy(&scale1, map.data() + 12, 4);
  CHECK(offset1 == 5.0F);
  CHECK(scale1 == 1.0F);
}

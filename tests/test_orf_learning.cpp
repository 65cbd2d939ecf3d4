// Learning behaviour of the forest through its public API: toy problems with known
// answers, determinism, bad input, caps, and the zero-allocation proof.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "otl/core/crc32.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_orf_support.hpp"

using otl::Span;
using otl::Status;
using otl::orf::ForestConfig;

TEST_CASE("separable toy data is learned to 100 % (online pass and batch epochs)") {
  const orf_test::Samples train = orf_test::separable(400, 4, 1);
  const orf_test::Samples test = orf_test::separable(400, 4, 2);
  orf_test::OwnedForest online(orf_test::small_config(2, 4));
  REQUIRE(online.status == Status::ok);
  orf_test::learn_all(online.forest, train);
  CHECK(orf_test::accuracy(online.forest, test) == 1.0);

  ForestConfig c = orf_test::small_config(2, 4);
  c.num_epochs = 5;
  orf_test::OwnedForest batch(c);
  std::vector<std::uint32_t> order(100);
  const orf_test::Samples small = orf_test::separable(100, 4, 3);
  CHECK(batch.forest.train(Span<const float>(small.rows.data(), small.rows.size()),
                           Span<const std::uint32_t>(small.labels.data(), small.size()),
                           Span<std::uint32_t>(order.data(), order.size())) == Status::ok);
  CHECK(batch.forest.stats().samples_learned == 500);
  // 100 distinct samples, scaling frozen after the first 50 of them: one test sample of 400
  // near the margin may fall on the wrong side of a split drawn from the warm-up range.
  CHECK(orf_test::accuracy(batch.forest, test) >= 0.9975);
}

TEST_CASE("XOR is learnable with 2-feature projections, even with features 1000x apart") {
  const orf_test::Samples train = orf_test::xor_set(2000, 5);
  const orf_test::Samples test = orf_test::xor_set(1000, 6);
  ForestConfig c = orf_test::small_config(2, 2);
  c.num_trees = 20;
  orf_test::OwnedForest f(c);
  orf_test::learn_all(f.forest, train);
  CHECK(orf_test::accuracy(f.forest, test) >= 0.97);
}

TEST_CASE("predict: soft vote is a distribution, an untrained forest votes uniform, class 0") {
  ForestConfig c = orf_test::small_config(3, 2);
  orf_test::OwnedForest f(c);
  float distribution[3] = {-1, -1, -1};
  std::uint32_t label = 9;
  const float x[2] = {0.5F, 0.5F};
  REQUIRE(f.forest.predict(Span<const float>(x, 2), Span<float>(distribution, 3), label) == Status::ok);
  CHECK(label == 0);  // ties go to the lower class id
  for (float p : distribution) CHECK(p == Approx(1.0F / 3.0F));
  const orf_test::Samples s = orf_test::mixed_scale(300, 2, 8);
  orf_test::learn_all(f.forest, s);
  REQUIRE(f.forest.predict(s.row(0), Span<float>(distribution, 3), label) == Status::ok);
  CHECK(distribution[0] + distribution[1] + distribution[2] == Approx(1.0F).epsilon(1e-5));
  CHECK(label == (distribution[1] > distribution[0] ? (distribution[2] > distribution[1] ? 2U : 1U)
                                                      : (distribution[2] > distribution[0] ? 2U : 0U)));
}

TEST_CASE("determinism: same seed, same compact bytes, golden CRC shared by x86, aarch64 and armhf") {
  const orf_test::Samples s = orf_test::mixed_scale(600, 8, 21);
  ForestConfig c = orf_test::small_config(3, 8);
  orf_test::OwnedForest a(c);
  orf_test::OwnedForest b(c);
  orf_test::learn_all(a.forest, s);
  orf_test::learn_all(b.forest, s);
  const std::vector<std::uint8_t> bytes_a = orf_test::compact_bytes(a.forest);
  REQUIRE(!bytes_a.empty());
  CHECK(bytes_a == orf_test::compact_bytes(b.forest));
  CHECK(orf_test::checkpoint_bytes(a.forest) == orf_test::checkpoint_bytes(b.forest));
  c.seed = 12;
  orf_test::OwnedForest other(c);
  orf_test::learn_all(other.forest, s);
  CHECK(bytes_a != orf_test::compact_bytes(other.forest));
  // Recorded on x86-64; the cross builds run this same test under qemu.
  // The content fingerprint: CRC-32 of the bytes after the header and before the file's own
  // trailing CRC (over the whole file it is the residue 0x2144df1c for every valid file), so
  // it moves with the learned forest only, never with the writer's release stamp.
  const std::uint32_t fingerprint = otl::orf::content_fingerprint(orf_test::view(bytes_a));
  INFO("compact model fingerprint 0x" << std::hex << fingerprint << " size " << std::dec << bytes_a.size());
  CHECK(fingerprint == 0xc5c45375U);  // issue 20: the body only (the header's CRC 0x2d840af6 of issue 15, below)
  // The same model in format 1 is the file issue 15 recorded: header + body CRC 0x2d840af6.
  const std::vector<std::uint8_t> v1 = orf_test::without_release_stamp(bytes_a, 1);
  CHECK(otl::crc32(otl::ConstByteSpan(v1.data(), v1.size() - 4)) == 0x2d840af6U);
}

TEST_CASE("bad input is refused and counted: NaN, infinity, label >= K, feature count") {
  orf_test::OwnedForest f(orf_test::small_config(3, 2));
  float x[2] = {std::numeric_limits<float>::quiet_NaN(), 1.0F};
  CHECK(f.forest.update(Span<const float>(x, 2), 0) == Status::non_finite_input);
  x[0] = std::numeric_limits<float>::infinity();
  CHECK(f.forest.update(Span<const float>(x, 2), 0) == Status::non_finite_input);
  x[0] = 0.5F;
  CHECK(f.forest.update(Span<const float>(x, 2), 3) == Status::invalid_argument);
  CHECK(f.forest.update(Span<const float>(x, 1), 0) == Status::invalid_argument);
  const otl::orf::ForestStats& st = f.forest.stats();
  CHECK(st.rejected_non_finite == 2);
  CHECK(st.rejected_bad_label == 1);
  CHECK(st.rejected_bad_size == 1);
  CHECK(st.samples_learned == 0);
  CHECK(f.forest.feature_max(0) == 0.0F);  // refused samples leave no trace
  float distribution[3];
  std::uint32_t label = 0;
  x[1] = std::numeric_limits<float>::quiet_NaN();
  CHECK(f.forest.predict(Span<const float>(x, 2), Span<float>(distribution, 3), label) == Status::non_finite_input);
  CHECK(f.forest.predict(Span<const float>(x, 1), Span<float>(distribution, 3), label) == Status::invalid_argument);
  x[1] = 0.0F;
  CHECK(f.forest.predict(Span<const float>(x, 2), Span<float>(distribution, 2), label) == Status::invalid_argument);
  otl::orf::Forest uninitialised;
  CHECK(uninitialised.update(Span<const float>(x, 2), 0) == Status::not_initialized);
  CHECK(uninitialised.predict(Span<const float>(x, 2), Span<float>(distribution, 3), label) == Status::not_initialized);
}

TEST_CASE("config validation and an arena that is too small") {
  ForestConfig good;
  CHECK(good.validate() == Status::ok);
  const auto rejects = [](auto mutate) {
    ForestConfig c;
    mutate(c);
    return c.validate() == Status::invalid_config;
  };
  CHECK(rejects([](ForestConfig& c) { c.num_classes = 1; }));
  CHECK(rejects([](ForestConfig& c) { c.num_features = 0; }));
  CHECK(rejects([](ForestConfig& c) { c.num_features = 256; }));
  CHECK(rejects([](ForestConfig& c) { c.num_trees = 0; }));
  CHECK(rejects([](ForestConfig& c) { c.max_depth = 256; }));
  CHECK(rejects([](ForestConfig& c) { c.num_random_tests = 0; }));
  CHECK(rejects([](ForestConfig& c) { c.num_projection_features = 5; }));
  CHECK(rejects([](ForestConfig& c) {
    c.num_features = 1;
    c.num_projection_features = 2;
  }));
  CHECK(rejects([](ForestConfig& c) { c.counter_threshold = 0; }));
  CHECK(rejects([](ForestConfig& c) { c.memory_budget_bytes = 0; }));
  CHECK(rejects([](ForestConfig& c) {  // one byte short of a root slot per tree
    c.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(c, c.num_trees) - 1U;
  }));
  CHECK(rejects([](ForestConfig& c) { c.scaling_warmup_samples = 0; }));
  CHECK(rejects([](ForestConfig& c) { c.replacement_max_oob_error = 1.5F; }));
  CHECK(rejects([](ForestConfig& c) { c.replacement_max_oob_error = std::numeric_limits<float>::quiet_NaN(); }));
  CHECK(rejects([](ForestConfig& c) { c.min_gain = std::numeric_limits<float>::quiet_NaN(); }));
  CHECK(otl::orf::Forest::required_bytes(ForestConfig{}) > 0);

  const ForestConfig c = orf_test::small_config(3, 4);
  std::vector<std::uint8_t> buffer(otl::orf::Forest::required_bytes(c) / 2);
  otl::Arena arena(buffer.data(), buffer.size());
  otl::orf::Forest f;
  CHECK(f.init(c, arena) == Status::capacity_exceeded);
  CHECK(!f.initialized());
  ForestConfig bad = c;
  bad.num_trees = 0;
  CHECK(f.init(bad, arena) == Status::invalid_config);
}

TEST_CASE("a full pool: update returns ok, the sample is learned, refusals are counted, counters add up") {
  ForestConfig c = orf_test::small_config(3, 8);
  c.replacement_interval_samples = 0;  // nothing frees slots: the pool stays full
  orf_test::set_nodes_per_tree(c, 7);  // 4 leaf slots per tree on average, shared
  const otl::orf::ForestPools pools = otl::orf::Forest::pools(c);
  CHECK(pools.leaf_slots == 4 * c.num_trees);
  CHECK(pools.nodes_per_tree == 15);  // a tree may take twice its share
  orf_test::OwnedForest f(c);
  const orf_test::Samples s = orf_test::mixed_scale(800, 8, 3);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(f.forest.update(s.row(i), s.labels[i]) == Status::ok);
  CHECK(f.forest.stats().samples_learned == 800);
  CHECK(f.forest.stats().samples_lost() == 0);
  std::uint64_t refused = 0;
  std::uint64_t leaves = 0;
  for (std::size_t t = 0; t < c.num_trees; ++t) {
    const otl::orf::TreeInfo info = f.forest.tree_info(t);
    CHECK(info.node_count <= pools.nodes_per_tree);
    CHECK(info.leaf_count == (info.node_count + 1) / 2);
    refused += info.splits_refused;
    leaves += info.leaf_count;
  }
  CHECK(leaves == pools.leaf_slots);  // the shared pool is full ...
  CHECK(refused > 0);                  // ... and said so
  CHECK(refused == f.forest.stats().splits_refused);
  CHECK(f.forest.stats().splits == leaves - c.num_trees);
  CHECK(f.forest.memory_footprint() <= otl::orf::Forest::required_bytes(c));
}

TEST_CASE("required_bytes is what init takes, up to alignment padding, and never above the budget") {
  for (const std::uint32_t nodes : {7U, 63U, 255U, 1023U}) {
    ForestConfig c = orf_test::small_config(3, 8);
    orf_test::set_nodes_per_tree(c, nodes);
    INFO("nodes per tree " << nodes);
    const std::size_t need = otl::orf::Forest::required_bytes(c);
    CHECK(need == c.memory_budget_bytes);  // the budget of exactly these slots
    c.memory_budget_bytes += 100;          // a few bytes more buy nothing: same pools, same bytes
    CHECK(otl::orf::Forest::required_bytes(c) == need);
    std::vector<std::uint8_t> buffer(need);
    otl::Arena arena(buffer.data(), buffer.size());
    otl::orf::Forest forest;
    REQUIRE(forest.init(c, arena) == Status::ok);
    CHECK(arena.used() == forest.memory_footprint());
    // Each of the 16 arrays pads at most alignof - 1 bytes (<= 7): the rest is exact.
    CHECK(forest.memory_footprint() <= need);
    CHECK(forest.memory_footprint() + 16U * 7U + c.num_trees * 7U >= need);
  }
  ForestConfig big;  // paper defaults: the 32 MiB budget
  CHECK(otl::orf::Forest::required_bytes(big) <= big.memory_budget_bytes);
  CHECK(otl::orf::Forest::required_bytes(big) + 2000U > big.memory_budget_bytes);  // within one slot of it
}

TEST_CASE("update and predict allocate nothing after init (allocation harness)") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const orf_test::Samples s = orf_test::mixed_scale(500, 61, 9);
  ForestConfig c;  // paper defaults, smaller pool
  c.num_trees = 20;
  orf_test::set_nodes_per_tree(c, 127);
  orf_test::OwnedForest f(c);
  REQUIRE(f.status == Status::ok);
  std::vector<float> distribution(3);
  std::vector<std::uint8_t> model(1 << 20);
  std::size_t written = 0;
  std::uint32_t label = 0;
  std::size_t allocations = 0;
  {
    otl::test::AllocRegion region;
    for (std::size_t i = 0; i < s.size(); ++i) {
      (void)f.forest.update(s.row(i), s.labels[i]);
      (void)f.forest.predict(s.row(i), Span<float>(distribution.data(), 3), label);
    }
    (void)f.forest.write_compact_model(otl::ByteSpan(model.data(), model.size()), written);
    allocations = region.allocations();
  }
  CHECK(allocations == 0);
  CHECK(f.forest.stats().splits > 0);
}

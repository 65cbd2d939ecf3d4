// The replay buffer (issue 15 item 8; docs/design/orf.md, "Replay buffer"): bounded memory
// counted in required_bytes and inside the budget, no allocation per sample, determinism,
// checkpoint round trip, off = the forest as it was.
#include <catch2/catch.hpp>

#include <vector>

#include "otl/test/alloc_counter.hpp"
#include "test_orf_support.hpp"

using otl::Status;
using otl::orf::ForestConfig;

namespace {

ForestConfig replay_config(std::uint32_t capacity, std::uint32_t updates) {
  ForestConfig c = orf_test::small_config(3, 61);
  c.replay_capacity_samples = capacity;
  c.replay_updates_per_sample = updates;
  return c;
}

}  // namespace

TEST_CASE("replay buffer: validated, its memory in required_bytes and inside the budget", "[orf][replay]") {
  ForestConfig off = replay_config(0, 0);
  ForestConfig on = replay_config(100, 9);
  REQUIRE(off.validate() == Status::ok);
  REQUIRE(on.validate() == Status::ok);
  CHECK(replay_config(100, 0).validate() == Status::invalid_config);  // both or neither
  CHECK(replay_config(0, 5).validate() == Status::invalid_config);
  CHECK(replay_config(static_cast<std::uint32_t>(otl::orf::kMaxReplaySamples) + 1U, 1).validate() ==
        Status::invalid_config);
  CHECK(replay_config(10, static_cast<std::uint32_t>(otl::orf::kMaxReplayUpdates) + 1U).validate() ==
        Status::invalid_config);
  // Same pools (the budget is set for the slots without the buffer; the buffer's 24.5 kB
  // costs slots): the buffer is taken from the budget, never beside it.
  CHECK(otl::orf::Forest::required_bytes(on) <= on.memory_budget_bytes);
  CHECK(otl::orf::Forest::pools(on).leaf_slots < otl::orf::Forest::pools(off).leaf_slots);
  ForestConfig same_slots = on;
  same_slots.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(on, otl::orf::Forest::pools(off).leaf_slots);
  const std::size_t buffer_bytes = 100U * (61U * sizeof(float) + 1U);
  CHECK(otl::orf::Forest::required_bytes(same_slots) >= otl::orf::Forest::required_bytes(off) + buffer_bytes);
  CHECK(otl::orf::Forest::required_bytes(same_slots) < otl::orf::Forest::required_bytes(off) + buffer_bytes + 16U);
  orf_test::OwnedForest f(on);
  REQUIRE(f.status == Status::ok);
  CHECK(f.arena.used() == f.buffer.size());
}

TEST_CASE("replay buffer: each sample costs 1 + R learning rounds, counted, and learning is deterministic", "[orf][replay]") {
  const orf_test::Samples s = orf_test::mixed_scale(300, 61, 5);
  const ForestConfig c = replay_config(50, 4);
  orf_test::OwnedForest a(c);
  orf_test::OwnedForest b(c);
  REQUIRE(a.status == Status::ok);
  REQUIRE(b.status == Status::ok);
  orf_test::learn_all(a.forest, s);
  orf_test::learn_all(b.forest, s);
  CHECK(a.forest.stats().samples_learned == 300);
  CHECK(a.forest.stats().replays == 300U * 4U);
  CHECK(a.forest.stats().oob_samples <= 300);  // replays feed no OOB estimate
  CHECK(orf_test::compact_bytes(a.forest) == orf_test::compact_bytes(b.forest));
  CHECK(orf_test::checkpoint_bytes(a.forest) == orf_test::checkpoint_bytes(b.forest));
  for (std::size_t t = 0; t < c.num_trees; ++t) CHECK(a.forest.tree_info(t).age == 300);  // ages count new samples

  ForestConfig other_seed = c;
  other_seed.seed = c.seed + 1;
  orf_test::OwnedForest d(other_seed);
  orf_test::learn_all(d.forest, s);
  CHECK(orf_test::compact_bytes(a.forest) != orf_test::compact_bytes(d.forest));

  orf_test::OwnedForest plain(replay_config(0, 0));
  orf_test::learn_all(plain.forest, s);
  CHECK(plain.forest.stats().replays == 0);
  CHECK(a.forest.stats().splits > plain.forest.stats().splits);  // replays grow the trees
}

TEST_CASE("replay buffer off: the forest learns exactly as without the feature", "[orf][replay]") {
  // The golden CRC test of test_orf_learning.cpp pins the default; here: off writes the
  // version-2 checkpoint layout (flags word 0) and no replay state.
  const orf_test::Samples s = orf_test::mixed_scale(200, 61, 6);
  orf_test::OwnedForest plain(replay_config(0, 0));
  orf_test::learn_all(plain.forest, s);
  const std::vector<std::uint8_t> cp = orf_test::checkpoint_bytes(plain.forest);
  REQUIRE(cp.size() > 16U + 40U);
  CHECK(cp[16U + 9U * 4U + 4U + 2U] == 0U);  // the config's flags word after min_gain, formula, scaling
  CHECK(cp[16U + 9U * 4U + 4U + 3U] == 0U);
}

TEST_CASE("replay buffer: allocation-free per sample", "[orf][replay]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const orf_test::Samples s = orf_test::mixed_scale(300, 61, 7);
  orf_test::OwnedForest f(replay_config(64, 8));
  REQUIRE(f.status == Status::ok);
  std::size_t allocations = 0;
  {
    otl::test::AllocRegion region;
    orf_test::learn_all(f.forest, s);  // every update() keeps the sample and replays 8
    allocations = region.allocations();
  }
  CHECK(allocations == 0);
  CHECK(f.forest.stats().replays == 300U * 8U);
}

TEST_CASE("replay buffer: a checkpoint carries the buffer, the restored forest continues identically",
          "[orf][replay][checkpoint]") {
  const orf_test::Samples s = orf_test::mixed_scale(400, 61, 8);
  const ForestConfig c = replay_config(64, 3);
  for (const std::size_t cut : {std::size_t{20}, std::size_t{250}}) {  // buffer filling / full (wrapped)
    INFO("checkpoint after " << cut << " samples");
    orf_test::OwnedForest original(c);
    orf_test::learn_all(original.forest, s, 0, cut);
    const std::vector<std::uint8_t> cp = orf_test::checkpoint_bytes(original.forest);
    REQUIRE_FALSE(cp.empty());
    ForestConfig stored;
    REQUIRE(otl::orf::Forest::read_checkpoint_config(otl::ConstByteSpan(cp.data(), cp.size()), stored) == Status::ok);
    CHECK(stored == c);
    orf_test::OwnedForest restored(stored);
    REQUIRE(restored.forest.restore_checkpoint(otl::ConstByteSpan(cp.data(), cp.size())) == Status::ok);
    CHECK(orf_test::checkpoint_bytes(restored.forest) == cp);
    CHECK(restored.forest.stats().replays == original.forest.stats().replays);
    orf_test::learn_all(original.forest, s, cut);
    orf_test::learn_all(restored.forest, s, cut);
    CHECK(orf_test::compact_bytes(restored.forest) == orf_test::compact_bytes(original.forest));

    // A checkpoint is only for its own config: a forest without the buffer refuses it.
    orf_test::OwnedForest plain(replay_config(0, 0));
    CHECK(plain.forest.restore_checkpoint(otl::ConstByteSpan(cp.data(), cp.size())) == Status::invalid_argument);
  }
}

TEST_CASE("replay buffer: a damaged replay section is refused and changes nothing", "[orf][replay][checkpoint]") {
  const orf_test::Samples s = orf_test::mixed_scale(120, 61, 9);
  const ForestConfig c = replay_config(32, 2);
  orf_test::OwnedForest original(c);
  orf_test::learn_all(original.forest, s);
  std::vector<std::uint8_t> cp = orf_test::checkpoint_bytes(original.forest);
  // The last buffered label sits just before the CRC: make it an unknown class, reseal.
  cp[cp.size() - 5U] = 7U;
  const std::uint32_t crc = otl::crc32(otl::ConstByteSpan(cp.data(), cp.size() - 4U));
  for (std::size_t i = 0; i < 4; ++i) cp[cp.size() - 4U + i] = static_cast<std::uint8_t>(crc >> (8U * i));
  orf_test::OwnedForest target(c);
  orf_test::learn_all(target.forest, s, 0, 10);
  const std::vector<std::uint8_t> before = orf_test::checkpoint_bytes(target.forest);
  CHECK(target.forest.restore_checkpoint(otl::ConstByteSpan(cp.data(), cp.size())) == Status::corrupt_data);
  CHECK(orf_test::checkpoint_bytes(target.forest) == before);
}

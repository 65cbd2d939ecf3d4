// Fleet merge (issue 20): determinism, copies of one checkpoint, a hand-checked ranking,
// bad inputs, pools too small for the best trees, no allocation.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/forest_merge.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_orf_support.hpp"

using otl::ConstByteSpan;
using otl::Status;
using otl::orf::ForestConfig;
using otl::orf::ForestMerge;
using otl::orf::MergeOptions;
using otl::orf::MergeProblem;
using otl::orf::MergeReport;

namespace {

using Bytes = std::vector<std::uint8_t>;

ForestConfig fleet_config() {
  ForestConfig c = orf_test::small_config(3, 6);
  c.replacement_interval_samples = 200;
  c.replacement_max_oob_error = 0.3F;
  return c;
}

/// The base every vehicle starts from (it fixes the warm-up ranges), and three vehicles that
/// learned different streams after it.
struct Fleet {
  Fleet() {
    orf_test::OwnedForest base(config);
    orf_test::learn_all(base.forest, orf_test::mixed_scale(200, 6, 1));
    base_checkpoint = orf_test::checkpoint_bytes(base.forest);
    for (std::size_t v = 0; v < 3; ++v) {
      orf_test::OwnedForest vehicle(config);
      REQUIRE(vehicle.forest.restore_checkpoint(orf_test::view(base_checkpoint)) == Status::ok);
      orf_test::learn_all(vehicle.forest, orf_test::mixed_scale(300 + 200 * v, 6, 10 + v));
      vehicles.push_back(orf_test::checkpoint_bytes(vehicle.forest));
    }
  }
  ForestConfig config = fleet_config();
  Bytes base_checkpoint;
  std::vector<Bytes> vehicles;
};

struct MergeResult {
  Status status = Status::not_initialized;
  MergeReport report;
  Bytes checkpoint;
  Bytes model;
};

MergeResult run_merge(const std::vector<const Bytes*>& inputs, const MergeOptions& options = MergeOptions{}) {
  std::vector<ConstByteSpan> spans;
  for (const Bytes* b : inputs) spans.push_back(orf_test::view(*b));
  const otl::Span<const ConstByteSpan> view(spans.data(), spans.size());
  std::vector<std::uint8_t> scratch(ForestMerge::scratch_bytes(view, options) + 1U);
  otl::Arena arena(scratch.data(), scratch.size());
  ForestMerge merge;
  MergeResult r;
  r.status = merge.merge(view, options, arena, r.report);
  if (r.status == Status::ok) {
    r.checkpoint = orf_test::checkpoint_bytes(merge.forest());
    r.model = orf_test::compact_bytes(merge.forest());
  }
  return r;
}

/// The merged checkpoint restores into a fresh forest of its config and keeps learning.
void check_usable(const Bytes& checkpoint) {
  ForestConfig stored;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(checkpoint), stored) == Status::ok);
  orf_test::OwnedForest again(stored);
  REQUIRE(again.forest.restore_checkpoint(orf_test::view(checkpoint)) == Status::ok);
  CHECK(orf_test::checkpoint_bytes(again.forest) == checkpoint);
  orf_test::learn_all(again.forest, orf_test::mixed_scale(100, stored.num_features, 99));
  CHECK(again.forest.stats().samples_lost() == 0U);
}

// Checkpoint layout (docs/model-format.md): trees start at 172 + 8F; per tree an 80-byte
// header (16 generator, 6 x u64 counters, 2 x u32 window, u32 nodes, u32 leaves).
struct TreeOffsets {
  std::vector<std::size_t> at;
};
std::uint64_t get(const Bytes& b, std::size_t at, std::size_t width) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < width; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
void put(Bytes& b, std::size_t at, std::uint64_t v, std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
TreeOffsets tree_offsets(const Bytes& b, const ForestConfig& c) {
  TreeOffsets o;
  std::size_t at = orf_test::CheckpointAt::kFeatureRanges + 8 * c.num_features;
  const std::size_t node = 10 + 3 * c.num_projection_features;
  const std::size_t leaf = 8 + 4 * c.num_classes + c.num_random_tests * (3 * c.num_projection_features + 2 + 8 * c.num_classes);
  for (std::uint32_t t = 0; t < c.num_trees; ++t) {
    o.at.push_back(at);
    at += 80 + static_cast<std::size_t>(get(b, at + 72, 4)) * node + static_cast<std::size_t>(get(b, at + 76, 4)) * leaf;
  }
  return o;
}
/// mixed_scale() over 3 features with the classes folded onto 2 (tiny_config()).
orf_test::Samples two_class(std::size_t n, std::uint64_t seed) {
  orf_test::Samples s = orf_test::mixed_scale(n, 3, seed);
  for (std::uint32_t& label : s.labels) label %= 2U;
  return s;
}

/// The merge in the cross-target test below: its content fingerprint (CRC-32 after the
/// framing, the same in every checkpoint format and release), and the stored CRC-32 of the
/// same merge in checkpoint format 3, as recorded before the release stamp (format 4).
constexpr std::uint32_t kMergedCheckpointFingerprint = 0x4ba35bc7U;
constexpr std::uint32_t kMergedCheckpointV3Crc = 0x3534f428U;

constexpr std::size_t kOobSamples = 16;
constexpr std::size_t kOobErrors = 24;
constexpr std::size_t kAge = 56;
constexpr std::size_t kForestOobSamples = orf_test::CheckpointAt::kStats + 6 * 8;
constexpr std::size_t kForestOobErrors = orf_test::CheckpointAt::kStats + 7 * 8;

}  // namespace

TEST_CASE("fleet merge: the same inputs give byte-identical outputs, and a valid forest") {
  const Fleet fleet;
  const std::vector<const Bytes*> inputs{&fleet.vehicles[0], &fleet.vehicles[1], &fleet.vehicles[2]};
  const MergeResult a = run_merge(inputs);
  const MergeResult b = run_merge(inputs);
  REQUIRE(a.status == Status::ok);
  CHECK(a.report.problem == MergeProblem::none);
  CHECK(a.report.candidates == 3U * fleet.config.num_trees);
  CHECK(a.report.chosen + a.report.fresh == fleet.config.num_trees);
  CHECK(a.report.chosen == fleet.config.num_trees);
  CHECK(a.checkpoint == b.checkpoint);
  CHECK(a.model == b.model);
  check_usable(a.checkpoint);
  otl::orf::CompactModel model;
  CHECK(model.open(orf_test::view(a.model)) == Status::ok);

  // Another order picks the same trees (the ranking's last ties only are input order) but
  // takes its forest-wide state from its own first input.
  const MergeResult reversed = run_merge({&fleet.vehicles[2], &fleet.vehicles[1], &fleet.vehicles[0]});
  REQUIRE(reversed.status == Status::ok);
  CHECK(reversed.report.chosen_from[0] == a.report.chosen_from[2]);
  CHECK(reversed.report.chosen_from[2] == a.report.chosen_from[0]);
}

TEST_CASE("fleet merge: N copies of one checkpoint give that checkpoint back, byte for byte") {
  const Fleet fleet;
  const Bytes& one = fleet.vehicles[1];
  for (std::size_t copies : {1U, 2U, 4U}) {
    const std::vector<const Bytes*> inputs(copies, &one);
    const MergeResult r = run_merge(inputs);
    REQUIRE(r.status == Status::ok);
    // Each tree's copies rank side by side; the scan stops at the T-th tree, before its copies.
    CHECK(r.report.duplicates == (copies - 1U) * (fleet.config.num_trees - 1U));
    CHECK(r.report.chosen_from[0] == fleet.config.num_trees);
    CHECK(r.checkpoint == one);
  }
}

TEST_CASE("fleet merge: the ranking by hand on two tiny forests (error, age floor, ties)") {
  ForestConfig c = orf_test::tiny_config();
  c.replacement_interval_samples = 0;  // no windows: a tree's OOB counts are its own
  orf_test::OwnedForest base(c);
  orf_test::learn_all(base.forest, two_class(100, 5));
  const Bytes base_bytes = orf_test::checkpoint_bytes(base.forest);
  std::vector<Bytes> forests;
  for (std::uint64_t v = 0; v < 2; ++v) {
    orf_test::OwnedForest f(c);
    REQUIRE(f.forest.restore_checkpoint(orf_test::view(base_bytes)) == Status::ok);
    orf_test::learn_all(f.forest, two_class(500, 40 + v));  // 600 samples with the base's
    forests.push_back(orf_test::checkpoint_bytes(f.forest));
  }
  // (age, OOB samples n, OOB errors m) per tree; smoothed error e = (m + 1) / (n + 2).
  struct Set {
    std::uint64_t age, n, m;
  };
  const std::vector<Set> x = {{500, 100, 10}, {500, 100, 40}, {50, 10, 0}};  // e .108, .402, .083 (too young)
  const std::vector<Set> y = {{300, 60, 5}, {300, 60, 30}, {300, 100, 10}};  // e .097, .500, .108
  for (std::size_t v = 0; v < 2; ++v) {
    Bytes& b = forests[v];
    const TreeOffsets o = tree_offsets(b, c);
    for (std::size_t t = 0; t < 3; ++t) {
      const Set& s = v == 0 ? x[t] : y[t];
      put(b, o.at[t] + kAge, s.age, 8);
      put(b, o.at[t] + kOobSamples, s.n, 8);
      put(b, o.at[t] + kOobErrors, s.m, 8);
    }
    put(b, kForestOobSamples, 150, 8);  // between the trees' largest and their sum
    put(b, kForestOobErrors, 20, 8);
    orf_test::reseal(b);
    orf_test::OwnedForest check(c);
    REQUIRE(check.forest.restore_checkpoint(orf_test::view(b)) == Status::ok);
  }
  MergeOptions options;
  options.min_age_samples = 100;
  options.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(c, 3U * 16U);  // any three trees fit
  // Relative errors e / mean e of the own forest: x .545, 2.033, .421 (mean .198);
  // y .412, 2.129, .459 (mean .235).  Ranked, floor 100: y0, y2, x0, x1, y1, then x2 (young).
  // The three best, in input order: x0, y0, y2.
  const MergeResult r = run_merge({&forests[0], &forests[1]}, options);
  REQUIRE(r.status == Status::ok);
  CHECK(r.report.chosen == 3U);
  CHECK(r.report.chosen_from[0] == 1U);
  CHECK(r.report.chosen_from[1] == 2U);
  CHECK(r.report.below_age_floor == 0U);
  ForestConfig stored;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(r.checkpoint), stored) == Status::ok);
  const auto check_trees = [&stored](const Bytes& checkpoint, const std::vector<Set>& expected) {
    orf_test::OwnedForest merged(stored);
    REQUIRE(merged.forest.restore_checkpoint(orf_test::view(checkpoint)) == Status::ok);
    for (std::size_t t = 0; t < expected.size(); ++t) {
      const otl::orf::TreeInfo info = merged.forest.tree_info(t);
      INFO("tree " << t);
      CHECK(info.age == expected[t].age);
      CHECK(info.oob_samples == expected[t].n);
      CHECK(info.oob_errors == expected[t].m);
    }
    CHECK(merged.forest.stats().samples_learned == 600U);
  };
  check_trees(r.checkpoint, {x[0], y[0], y[2]});

  // Without the floor the young x2 (.421) ranks second: x2, y0, y2.
  options.min_age_samples = 0;
  const MergeResult no_floor = run_merge({&forests[0], &forests[1]}, options);
  REQUIRE(no_floor.status == Status::ok);
  check_trees(no_floor.checkpoint, {x[2], y[0], y[2]});
  // Absolute errors (x .108, .402, .083; y .097, .500, .108 — y2 ties x0 and is younger), no
  // floor: x2, y0, x0 -> in input order x0, x2, y0.
  options.ranking = otl::orf::MergeRanking::absolute;
  const MergeResult absolute = run_merge({&forests[0], &forests[1]}, options);
  REQUIRE(absolute.status == Status::ok);
  check_trees(absolute.checkpoint, {x[0], x[2], y[0]});
  // ... with the floor of 100: y0, x0 (older than y2 at the same error), y2.
  options.min_age_samples = 100;
  check_trees(run_merge({&forests[0], &forests[1]}, options).checkpoint, {x[0], y[0], y[2]});
  // A floor above every age: all rank by error alone, all counted as below it.
  options.min_age_samples = 10000;
  const MergeResult high_floor = run_merge({&forests[0], &forests[1]}, options);
  REQUIRE(high_floor.status == Status::ok);
  CHECK(high_floor.report.below_age_floor == 3U);
  CHECK(high_floor.checkpoint == absolute.checkpoint);
}

TEST_CASE("fleet merge: mismatched classes, features, parameters or scaling give a clear status") {
  const Fleet fleet;
  const Bytes& good = fleet.vehicles[0];
  struct Case {
    ForestConfig config;
    MergeProblem problem;
  };
  ForestConfig classes = fleet.config;
  classes.num_classes = 2;
  ForestConfig features = fleet.config;
  features.num_features = 5;
  ForestConfig counter = fleet.config;
  counter.counter_threshold = 11;
  ForestConfig same = fleet.config;  // the same parameters, but its own warm-up ranges
  const Case cases[] = {{classes, MergeProblem::classes_differ},
                        {features, MergeProblem::features_differ},
                        {counter, MergeProblem::config_differs},
                        {same, MergeProblem::feature_scaling_differs}};
  for (const Case& c : cases) {
    orf_test::OwnedForest other(c.config);
    const orf_test::Samples s = orf_test::mixed_scale(200, c.config.num_features, 77);
    for (std::size_t i = 0; i < s.size(); ++i) (void)other.forest.update(s.row(i), s.labels[i] % c.config.num_classes);
    const Bytes bytes = orf_test::checkpoint_bytes(other.forest);
    const MergeResult r = run_merge({&good, &bytes});
    CHECK(r.status == Status::invalid_argument);
    CHECK(r.report.problem == c.problem);
    CHECK(r.report.problem_input == 1U);
  }
  // Only the seed differs: mergeable (it seeds init() only; the generators are stored).
  Bytes reseeded = good;
  put(reseeded, orf_test::CheckpointAt::kSeed, fleet.config.seed + 1, 8);
  orf_test::reseal(reseeded);
  CHECK(run_merge({&good, &reseeded}).status == Status::ok);
  CHECK(otl::orf::to_string(MergeProblem::feature_scaling_differs) == std::string("feature_scaling_differs"));
}

TEST_CASE("fleet merge: damaged checkpoints are refused with the decoder's status") {
  const Fleet fleet;
  const Bytes& good = fleet.vehicles[0];
  Bytes flipped = good;
  flipped[flipped.size() / 2] ^= 0x40U;
  Bytes truncated(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 2));
  Bytes too_old = good;  // a tree older than its forest: no forest reaches that state
  const TreeOffsets o = tree_offsets(too_old, fleet.config);
  put(too_old, o.at[1] + kAge, get(too_old, orf_test::CheckpointAt::kStats, 8) + 1, 8);
  orf_test::reseal(too_old);
  Bytes text(200, 'x');
  struct Case {
    const Bytes* bytes;
    Status status;
  };
  for (const Case& c : {Case{&flipped, Status::checksum_mismatch}, Case{&truncated, Status::truncated},
                        Case{&too_old, Status::corrupt_data}, Case{&text, Status::bad_magic}}) {
    const MergeResult r = run_merge({&good, &fleet.vehicles[1], c.bytes});
    CHECK(r.status == c.status);
    CHECK(r.report.problem == MergeProblem::damaged_checkpoint);
    CHECK(r.report.input_status == c.status);
    CHECK(r.report.problem_input == 2U);
  }
}

TEST_CASE("fleet merge: zero inputs, too many inputs, an invalid target, a short arena") {
  const Fleet fleet;
  ForestMerge merge;
  MergeReport report;
  std::vector<std::uint8_t> small(64);
  otl::Arena arena(small.data(), small.size());
  CHECK(merge.merge(otl::Span<const ConstByteSpan>(), MergeOptions{}, arena, report) == Status::empty_input);
  CHECK(report.problem == MergeProblem::no_inputs);
  const std::vector<ConstByteSpan> many(otl::orf::kMaxMergeInputs + 1U, orf_test::view(fleet.vehicles[0]));
  CHECK(merge.merge(otl::Span<const ConstByteSpan>(many.data(), many.size()), MergeOptions{}, arena, report) ==
        Status::capacity_exceeded);
  CHECK(report.problem == MergeProblem::too_many_inputs);
  // kMaxMergeInputs of them are fine.
  const std::vector<const Bytes*> most(otl::orf::kMaxMergeInputs, &fleet.vehicles[0]);
  CHECK(run_merge(most).status == Status::ok);

  MergeOptions options;
  options.num_trees = otl::orf::kMaxTrees + 1U;
  const MergeResult invalid = run_merge({&fleet.vehicles[0]}, options);
  CHECK(invalid.status == Status::invalid_config);
  CHECK(invalid.report.problem == MergeProblem::target_invalid);

  const ConstByteSpan one[] = {orf_test::view(fleet.vehicles[0])};
  CHECK(merge.merge(otl::Span<const ConstByteSpan>(one, 1), MergeOptions{}, arena, report) == Status::capacity_exceeded);
  CHECK(report.problem == MergeProblem::scratch_too_small);
}

TEST_CASE("fleet merge: a target pool too small for the best trees takes what fits and reports the rest") {
  const Fleet fleet;
  const std::vector<const Bytes*> inputs{&fleet.vehicles[0], &fleet.vehicles[1], &fleet.vehicles[2]};
  const MergeResult full = run_merge(inputs);
  REQUIRE(full.status == Status::ok);
  ForestConfig stored;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(full.checkpoint), stored) == Status::ok);
  orf_test::OwnedForest full_forest(stored);
  REQUIRE(full_forest.forest.restore_checkpoint(orf_test::view(full.checkpoint)) == Status::ok);
  std::uint32_t leaves = 0;
  for (std::size_t t = 0; t < stored.num_trees; ++t) leaves += full_forest.forest.tree_info(t).leaf_count;
  REQUIRE(leaves > 2U * stored.num_trees);

  // Half the leaves the full merge took: the best trees no longer all fit.
  MergeOptions options;
  options.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(stored, leaves / 2U);
  const MergeResult capped = run_merge(inputs, options);
  REQUIRE(capped.status == Status::ok);
  CHECK(capped.report.did_not_fit_slots + capped.report.did_not_fit_nodes > 0U);
  CHECK(capped.report.chosen + capped.report.fresh == stored.num_trees);
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(capped.checkpoint), stored) == Status::ok);
  orf_test::OwnedForest capped_forest(stored);
  REQUIRE(capped_forest.forest.restore_checkpoint(orf_test::view(capped.checkpoint)) == Status::ok);
  std::uint32_t capped_leaves = 0;
  for (std::size_t t = 0; t < stored.num_trees; ++t) {
    const otl::orf::TreeInfo info = capped_forest.forest.tree_info(t);
    capped_leaves += info.leaf_count;
    CHECK(info.node_count <= otl::orf::Forest::pools(stored).nodes_per_tree);
  }
  CHECK(capped_leaves <= otl::orf::Forest::pools(stored).leaf_slots);
  check_usable(capped.checkpoint);

  // One slot per tree: nothing grown fits, every tree is a fresh root.
  options.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(stored, stored.num_trees);
  const MergeResult roots = run_merge(inputs, options);
  REQUIRE(roots.status == Status::ok);
  CHECK(roots.report.fresh == stored.num_trees);
  check_usable(roots.checkpoint);

  // A smaller tree count: the best T trees of all.
  options = MergeOptions{};
  options.num_trees = 4;
  const MergeResult fewer = run_merge(inputs, options);
  REQUIRE(fewer.status == Status::ok);
  CHECK(fewer.report.chosen == 4U);
  check_usable(fewer.checkpoint);
}

TEST_CASE("fleet merge: merge() allocates nothing beyond the caller's arena") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  const Fleet fleet;
  const ConstByteSpan spans[] = {orf_test::view(fleet.vehicles[0]), orf_test::view(fleet.vehicles[1]),
                                 orf_test::view(fleet.vehicles[2])};
  const otl::Span<const ConstByteSpan> inputs(spans, 3);
  std::vector<std::uint8_t> scratch(ForestMerge::scratch_bytes(inputs, MergeOptions{}));
  otl::Arena arena(scratch.data(), scratch.size());
  ForestMerge merge;
  MergeReport report;
  std::size_t allocations = 0;
  Status s = Status::not_initialized;
  {
    otl::test::AllocRegion region;
    s = merge.merge(inputs, MergeOptions{}, arena, report);
    allocations = region.allocations();
  }
  CHECK(s == Status::ok);
  CHECK(allocations == 0U);
  CHECK(arena.used() <= scratch.size());
}

TEST_CASE("fleet merge: the same bytes on every target (from the golden checkpoint, integer-drawn data)") {
  // mixed_scale() draws normals through libm, whose last bits differ between targets; these
  // samples are uniform grid values from Pcg32 alone, so every target learns the same forests.
  std::ifstream in(std::string(OTL_GOLDEN_DIR) + "/checkpoint-v3.otlc", std::ios::binary);
  REQUIRE(in.good());
  const Bytes golden((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ForestConfig config;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(golden), config) == Status::ok);
  std::vector<Bytes> vehicles;
  for (std::uint64_t v = 0; v < 3; ++v) {
    orf_test::OwnedForest vehicle(config);
    REQUIRE(vehicle.forest.restore_checkpoint(orf_test::view(golden)) == Status::ok);
    otl::Pcg32 rng(500 + v);
    std::vector<float> x(config.num_features);
    for (std::size_t i = 0; i < 300 + 100 * v; ++i) {
      for (float& value : x) value = static_cast<float>(rng.uniform_u32(1024)) * 0.5F;
      const std::uint32_t label = (x[0] > 256.0F ? 1U : 0U) + (x[1] > 300.0F ? 1U : 0U);
      REQUIRE(vehicle.forest.update(otl::Span<const float>(x.data(), x.size()), label) == Status::ok);
    }
    vehicles.push_back(orf_test::checkpoint_bytes(vehicle.forest));
  }
  const MergeResult r = run_merge({&vehicles[0], &vehicles[1], &vehicles[2]});
  REQUIRE(r.status == Status::ok);
  CHECK(otl::orf::content_fingerprint(orf_test::view(r.checkpoint)) == kMergedCheckpointFingerprint);
  const Bytes v3 = orf_test::without_release_stamp(r.checkpoint, 3);
  CHECK(otl::crc32(ConstByteSpan(v3.data(), v3.size() - 4)) == kMergedCheckpointV3Crc);
}

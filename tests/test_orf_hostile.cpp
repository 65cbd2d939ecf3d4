// Hostile checkpoints and compact models with a *valid* CRC (issue 17): a real file written
// by the forest, one field patched, the CRC recomputed with otl::crc32.  Every such file is
// refused with a status, or (when the patch leaves a state the forest could have reached)
// accepted and usable; nothing reads outside the bytes (the asan preset runs this file).
#include <catch2/catch.hpp>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "otl/orf/compact_model.hpp"
#include "test_orf_support.hpp"

using otl::Span;
using otl::Status;
using otl::orf::CompactModel;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::uint64_t get(const Bytes& b, std::size_t at, std::size_t width) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < width; ++i) v |= static_cast<std::uint64_t>(b.at(at + i)) << (8 * i);
  return v;
}

/// A count or offset read from the file, as an index.
std::size_t get_size(const Bytes& b, std::size_t at, std::size_t width) {
  return static_cast<std::size_t>(get(b, at, width));
}

void put(Bytes& b, std::size_t at, std::uint64_t v, std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) b.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

/// Offsets of every field of a checkpoint (docs/model-format.md, "Checkpoint"), read from
/// the file itself.
struct CheckpointMap {
  explicit CheckpointMap(const Bytes& b) {
    k = get_size(b, At::kClasses, 4);
    f = get_size(b, At::kFeatures, 4);
    const std::size_t t = get_size(b, At::kTrees, 4);
    n = get_size(b, At::kTests, 4);
    p = get_size(b, At::kProjection, 4);
    node_bytes = 10 + 3 * p;
    test_bytes = 3 * p + 2;
    leaf_bytes = 8 + 4 * k + n * (test_bytes + 8 * k);
    std::size_t at = kTrees + 8 * f;
    for (std::size_t i = 0; i < t; ++i) {
      tree_at.push_back(at);
      node_count.push_back(get_size(b, at + kNodeCount, 4));
      at += kTreeHeader + node_count.back() * node_bytes + get_size(b, at + kNodeCount + 4, 4) * leaf_bytes;
    }
    end = at;
  }
  using At = orf_test::CheckpointAt;
  static constexpr std::size_t kStats = At::kStats;          // 9 x u64 after the config and the forest's PCG32
  static constexpr std::size_t kTrees = At::kFeatureRanges;  // + 8F (feature ranges)
  static constexpr std::size_t kTreeHeader = 80;  // PCG32, 6 x u64 counters, 2 x u32 window, 2 x u32 counts
  static constexpr std::size_t kNodeCount = 72;   // within the tree header; the leaf count follows
  static constexpr std::size_t kWindow = 64;      // window OOB samples, errors (u32 each)
  /// samples_learned, rejected x3, splits, splits_refused, oob_samples, oob_errors, trees_replaced
  static std::size_t stat(std::size_t i) { return kStats + 8 * i; }
  /// oob_samples, oob_errors, splits_refused, splits, replaced, age
  std::size_t tree_counter(std::size_t t, std::size_t i) const { return tree_at[t] + 16 + 8 * i; }
  std::size_t node(std::size_t t, std::size_t i) const { return tree_at[t] + kTreeHeader + i * node_bytes; }
  std::size_t leaf(std::size_t t, std::size_t s) const { return node(t, node_count[t]) + s * leaf_bytes; }
  std::size_t label(std::size_t t, std::size_t s, std::size_t c) const { return leaf(t, s) + 8 + 4 * c; }
  std::size_t leaf_test(std::size_t t, std::size_t s, std::size_t i) const {
    return leaf(t, s) + 8 + 4 * k + i * (test_bytes + 8 * k);
  }
  /// Count of class c on `side` (0 left, 1 right) of test i of leaf slot s.
  std::size_t side_count(std::size_t t, std::size_t s, std::size_t i, std::size_t side, std::size_t c) const {
    return leaf_test(t, s, i) + test_bytes + 4 * (side * k + c);
  }
  std::size_t leaf_count(std::size_t t) const { return node_count[t] / 2 + 1; }

  std::size_t k, f, n, p, node_bytes, test_bytes, leaf_bytes, end;
  std::vector<std::size_t> tree_at, node_count;
};

/// A trained tiny forest, its checkpoint and the map of that checkpoint.
struct Fixture {
  Fixture() : checkpoint(orf_test::checkpoint_bytes(tiny.owned.forest)), map(checkpoint) {}
  orf_test::TinyForest tiny;
  Bytes checkpoint;
  CheckpointMap map;
};

/// Some samples to keep learning on after an accepted restore.
const orf_test::Samples& more_samples() {
  static const orf_test::Samples s = orf_test::mixed_scale(40, 3, 5);
  return s;
}

/// Uses every path of a restored forest: learning, prediction, both writers, and the
/// compact model it writes must open.
void exercise(otl::orf::Forest& forest) {
  const orf_test::Samples& s = more_samples();
  for (std::size_t i = 0; i < s.size(); ++i) (void)forest.update(s.row(i), s.labels[i] % 2U);
  float distribution[2];
  std::uint32_t label = 0;
  for (std::size_t i = 0; i < s.size(); ++i) (void)forest.predict(s.row(i), Span<float>(distribution, 2), label);
  const Bytes model = orf_test::compact_bytes(forest);
  CompactModel compact;
  CHECK(compact.open(orf_test::view(model)) == Status::ok);
  CHECK(!orf_test::checkpoint_bytes(forest).empty());
}

/// Restores `patched` (resealed) into a fresh forest of the same config: the status; with the
/// CRC bypassed too, on an exact-size copy (so ASan sees a read past the end).  A refused
/// file leaves the forest as it was.
Status restore(const Bytes& patched_in, const otl::orf::ForestConfig& config = orf_test::tiny_config()) {
  Bytes patched = patched_in;
  orf_test::reseal(patched);
  orf_test::OwnedForest target(config);
  const Bytes before = orf_test::checkpoint_bytes(target.forest);
  const Status status = target.forest.restore_checkpoint(orf_test::view(patched));
  if (status != Status::ok) {
    CHECK(orf_test::checkpoint_bytes(target.forest) == before);
  } else {
    exercise(target.forest);
  }
  const Bytes copy = patched;
  orf_test::OwnedForest bypass(config);
  CHECK(otl::orf::detail::restore_checkpoint_without_checksum(bypass.forest, orf_test::view(copy)) == status);
  return status;
}

Status with_field(const Bytes& good, std::size_t at, std::uint64_t v, std::size_t width) {
  Bytes b = good;
  put(b, at, v, width);
  return restore(b);
}

/// samples_learned = v and every tree's age with it (the fixtures' trees were never
/// replaced, so each has aged with every sample): only the value changes, no relation.
void set_samples_learned(Bytes& b, const CheckpointMap& m, std::uint64_t v) {
  put(b, CheckpointMap::stat(0), v, 8);
  for (std::size_t t = 0; t < m.tree_at.size(); ++t) put(b, m.tree_counter(t, 5), v, 8);
}

/// Index of a tree with at least one split (node 0 is then a split node).
std::size_t split_tree(const CheckpointMap& map) {
  for (std::size_t t = 0; t < map.node_count.size(); ++t) {
    if (map.node_count[t] >= 3) return t;
  }
  FAIL("no tree of the fixture has split");
  return 0;
}

}  // namespace

TEST_CASE("hostile checkpoint: the fixture is mapped exactly and restores") {
  Fixture fx;
  CHECK(fx.map.end + 4 == fx.checkpoint.size());
  CHECK(restore(fx.checkpoint) == Status::ok);
  CHECK(fx.map.node_count[split_tree(fx.map)] >= 3);
}

TEST_CASE("hostile checkpoint: child indices near 2^32 are refused (the bound check no longer wraps)") {
  Fixture fx;
  const std::size_t t = split_tree(fx.map);
  const std::size_t root = fx.map.node(t, 0);
  REQUIRE(get(fx.checkpoint, root + 5, 1) == 0);  // node 0 is a split
  const std::uint64_t nodes = fx.map.node_count[t];
  const std::uint64_t real_child = get(fx.checkpoint, root, 4);
  // 0xFFFFFFFF is odd and > every node index: child + 1 wrapped to 0 and passed `< node_count`.
  for (const std::uint64_t child : std::initializer_list<std::uint64_t>{0xFFFFFFFFULL, 0xFFFFFFFDULL, 0x80000001ULL, nodes, nodes + 2, nodes - 2}) {
    if (child == real_child) continue;
    INFO("child " << child);
    CHECK(with_field(fx.checkpoint, root, child, 4) == Status::corrupt_data);
  }
  // A leaf's slot index.
  std::size_t leaf_node = 1;
  while (get(fx.checkpoint, fx.map.node(t, leaf_node) + 5, 1) != 1) ++leaf_node;
  for (const std::uint64_t slot : std::initializer_list<std::uint64_t>{0xFFFFFFFFULL, 0x80000000ULL, static_cast<std::uint64_t>(fx.map.leaf_count(t))}) {
    INFO("slot " << slot);
    CHECK(with_field(fx.checkpoint, fx.map.node(t, leaf_node), slot, 4) == Status::corrupt_data);
  }
  // Node and leaf-slot counts.
  for (const std::uint64_t count : std::initializer_list<std::uint64_t>{0ULL, 0xFFFFFFFFULL, 0xFFFFFFFEULL, nodes + 1, 17ULL}) {
    INFO("node count " << count);
    CHECK(with_field(fx.checkpoint, fx.map.tree_at[t] + CheckpointMap::kNodeCount, count, 4) == Status::corrupt_data);
  }
  for (const std::uint64_t count : std::initializer_list<std::uint64_t>{0ULL, 0xFFFFFFFFULL, nodes}) {
    INFO("leaf count " << count);
    CHECK(with_field(fx.checkpoint, fx.map.tree_at[t] + CheckpointMap::kNodeCount + 4, count, 4) == Status::corrupt_data);
  }
}

TEST_CASE("hostile checkpoint: depths and feature ids are checked field by field") {
  Fixture fx;
  const std::size_t t = split_tree(fx.map);
  const std::size_t root = fx.map.node(t, 0);
  const std::size_t left = fx.map.node(t, get_size(fx.checkpoint, root, 4));
  CHECK(with_field(fx.checkpoint, root + 4, 1, 1) == Status::corrupt_data);          // root depth 1
  CHECK(with_field(fx.checkpoint, left + 4, 2, 1) == Status::corrupt_data);          // child depth != parent + 1
  CHECK(with_field(fx.checkpoint, left + 4, 0xFF, 1) == Status::corrupt_data);
  CHECK(with_field(fx.checkpoint, root + 5, 2, 1) == Status::corrupt_data);          // is_leaf not 0 / 1
  CHECK(with_field(fx.checkpoint, root + 6, 1, 2) == Status::corrupt_data);          // reserved
  CHECK(with_field(fx.checkpoint, root + 8, fx.map.f, 2) == Status::corrupt_data);   // feature id = F
  CHECK(with_field(fx.checkpoint, root + 8, 0xFFFF, 2) == Status::corrupt_data);
  CHECK(with_field(fx.checkpoint, root + 10, 0, 1) == Status::corrupt_data);         // weight 0
  CHECK(with_field(fx.checkpoint, root + 10, 0x80, 1) == Status::corrupt_data);      // weight -128
  {
    Bytes b = fx.checkpoint;  // the two features of the test the same
    put(b, root + 11, get(b, root + 8, 2), 2);
    CHECK(restore(b) == Status::corrupt_data);
  }
  // A leaf node's test bytes are zero as written.
  std::size_t leaf_node = 1;
  while (get(fx.checkpoint, fx.map.node(t, leaf_node) + 5, 1) != 1) ++leaf_node;
  REQUIRE(get(fx.checkpoint, fx.map.node(t, leaf_node) + 8, 2) == 0);
  CHECK(with_field(fx.checkpoint, fx.map.node(t, leaf_node) + 8, 1, 2) == Status::corrupt_data);
  CHECK(with_field(fx.checkpoint, fx.map.node(t, leaf_node) + 8 + fx.map.test_bytes - 2, 7, 2) == Status::corrupt_data);
  // The leaf slots' own tests: feature id = F, weight 0.
  const std::size_t test = fx.map.leaf_test(t, 0, 1);
  CHECK(with_field(fx.checkpoint, test, fx.map.f, 2) == Status::corrupt_data);
  CHECK(with_field(fx.checkpoint, test + 2, 0, 1) == Status::corrupt_data);
  // The stored config: one that fails validate() is corrupt, a valid other one a mismatch.
  using At = orf_test::CheckpointAt;
  CHECK(with_field(fx.checkpoint, At::kMaxDepth, 256, 4) == Status::corrupt_data);  // max_depth > 255
  CHECK(with_field(fx.checkpoint, At::kClasses, 0, 4) == Status::corrupt_data);     // K = 0
  CHECK(with_field(fx.checkpoint, At::kMaxDepth, 11, 4) == Status::invalid_argument);
  // A split at the depth limit: the deepest split's depth d becomes max_depth (in the file
  // and in the forest restoring it), so that split may not exist; max_depth d + 1 is fine.
  std::uint64_t deepest = 0;
  for (std::size_t tree = 0; tree < fx.map.tree_at.size(); ++tree) {
    for (std::size_t i = 0; i < fx.map.node_count[tree]; ++i) {
      const std::size_t node = fx.map.node(tree, i);
      if (get(fx.checkpoint, node + 5, 1) == 0 && get(fx.checkpoint, node + 4, 1) > deepest) {
        deepest = get(fx.checkpoint, node + 4, 1);
      }
    }
  }
  for (const std::uint64_t limit : std::initializer_list<std::uint64_t>{deepest, deepest + 1}) {
    otl::orf::ForestConfig config = orf_test::tiny_config();
    config.max_depth = static_cast<std::uint32_t>(limit);
    Bytes b = fx.checkpoint;
    put(b, orf_test::CheckpointAt::kMaxDepth, limit, 4);
    INFO("max_depth " << limit << ", deepest split at " << deepest);
    CHECK(restore(b, config) == (limit == deepest ? Status::corrupt_data : Status::ok));
  }
}

TEST_CASE("hostile checkpoint: implausible forest and tree counters are refused") {
  Fixture fx;
  const Bytes& good = fx.checkpoint;
  // Any forest counter at 2^64 - 1 or past 2^53 (samples_learned first: every relation
  // between the counters still holds, only the bound refuses it).
  for (std::size_t i = 0; i < 9; ++i) {
    for (const std::uint64_t v : std::initializer_list<std::uint64_t>{~0ULL, (1ULL << 53) + 1}) {
      INFO("stat " << i << " = " << v);
      Bytes b = good;
      if (i == 0) set_samples_learned(b, fx.map, v);
      put(b, CheckpointMap::stat(i), v, 8);
      CHECK(restore(b) == Status::corrupt_data);
    }
  }
  {
    Bytes b = good;  // the bound itself
    set_samples_learned(b, fx.map, 1ULL << 53);
    CHECK(restore(b) == Status::ok);
  }
  CHECK(with_field(good, CheckpointMap::stat(1), 1ULL << 53, 8) == Status::ok);
  // The forest's split and refusal counters are the trees' sums.
  const std::uint64_t splits = get(good, CheckpointMap::stat(4), 8);
  CHECK(with_field(good, CheckpointMap::stat(4), splits + 1, 8) == Status::corrupt_data);
  CHECK(with_field(good, CheckpointMap::stat(4), splits - 1, 8) == Status::corrupt_data);
  const std::uint64_t refused = get(good, CheckpointMap::stat(5), 8);
  CHECK(with_field(good, CheckpointMap::stat(5), refused + 1, 8) == Status::corrupt_data);
  {
    Bytes b = good;  // a tree's refusals moved to another tree: still consistent
    const std::uint64_t r0 = get(b, fx.map.tree_counter(0, 2), 8);
    put(b, fx.map.tree_counter(0, 2), r0 + 3, 8);
    put(b, CheckpointMap::stat(5), refused + 3, 8);
    CHECK(restore(b) == Status::ok);
    put(b, fx.map.tree_counter(0, 2), (1ULL << 53) + 1, 8);  // ... but not past the bound
    put(b, CheckpointMap::stat(5), refused - r0 + (1ULL << 53) + 1, 8);
    CHECK(restore(b) == Status::corrupt_data);
  }
  // OOB: a tree is out of bag at most once per sample; the forest counts a sample when at
  // least one tree is out of bag.
  const std::uint64_t samples = get(good, CheckpointMap::stat(0), 8);
  std::uint64_t tree_oob_sum = 0;
  std::uint64_t tree_oob_max = 0;
  for (std::size_t t = 0; t < fx.map.tree_at.size(); ++t) {
    const std::uint64_t v = get(good, fx.map.tree_counter(t, 0), 8);
    tree_oob_sum += v;
    tree_oob_max = v > tree_oob_max ? v : tree_oob_max;
  }
  REQUIRE(tree_oob_max > 0);
  CHECK(with_field(good, fx.map.tree_counter(0, 0), samples + 1, 8) == Status::corrupt_data);
  CHECK(with_field(good, fx.map.tree_counter(0, 0), ~0ULL, 8) == Status::corrupt_data);
  CHECK(with_field(good, fx.map.tree_counter(0, 1), get(good, fx.map.tree_counter(0, 0), 8) + 1, 8) ==
        Status::corrupt_data);
  {
    Bytes b = good;
    set_samples_learned(b, fx.map, tree_oob_sum + 10);
    put(b, CheckpointMap::stat(6), tree_oob_sum + 1, 8);  // more forest OOB samples than tree OOB events
    CHECK(restore(b) == Status::corrupt_data);
    put(b, CheckpointMap::stat(6), tree_oob_max - 1, 8);  // fewer than one tree's
    put(b, CheckpointMap::stat(7), 0, 8);
    CHECK(restore(b) == Status::corrupt_data);
    put(b, CheckpointMap::stat(6), tree_oob_max, 8);
    CHECK(restore(b) == Status::ok);
  }
}

TEST_CASE("hostile checkpoint: leaf statistics no update can produce are refused") {
  Fixture fx;
  const Bytes& good = fx.checkpoint;
  const CheckpointMap& m = fx.map;
  // Find leaves to work on: one with visits, and one class whose counts are all its own.
  std::size_t visited_t = 0, visited_s = 0, own_t = 0, own_s = 0, own_c = 0;
  bool visited = false, own = false;
  for (std::size_t t = 0; t < m.tree_at.size(); ++t) {
    for (std::size_t s = 0; s < m.leaf_count(t); ++s) {
      if (!visited && get(good, m.leaf(t, s), 4) > 0) {
        visited = true;
        visited_t = t;
        visited_s = s;
      }
      for (std::size_t c = 0; c < m.k && !own; ++c) {
        const std::uint64_t sides = get(good, m.side_count(t, s, 0, 0, c), 4) + get(good, m.side_count(t, s, 0, 1, c), 4);
        if (sides > 0 && sides == get(good, m.label(t, s, c), 4)) {
          own = true;
          own_t = t;
          own_s = s;
          own_c = c;
        }
      }
    }
  }
  REQUIRE(visited);
  REQUIRE(own);
  const std::size_t head = m.leaf(visited_t, visited_s);
  {
    // counter + parent counter past 2^32 - 1, the class counts raised to match in u64: the
    // vote's u32 divisor would wrap.
    Bytes b = good;
    const std::uint64_t parent = get(b, head + 4, 4);
    const std::uint64_t raise = 0xFFFFFFFFULL - parent;
    put(b, head + 4, 0xFFFFFFFFULL, 4);
    put(b, m.label(visited_t, visited_s, 0), get(b, m.label(visited_t, visited_s, 0), 4) + raise / 2, 4);
    put(b, m.label(visited_t, visited_s, 1), get(b, m.label(visited_t, visited_s, 1), 4) + (raise - raise / 2), 4);
    CHECK(restore(b) == Status::corrupt_data);
  }
  {
    // One visit moved from class 0 to class 1 in one test's counts: visits still sum to the
    // counter, but the tests no longer split the same own visits per class.
    Bytes b = good;
    std::size_t from = 0;
    for (std::size_t side = 0; side < 2 && from == 0; ++side) {
      for (std::size_t c = 0; c < 2 && from == 0; ++c) {
        const std::size_t at = m.side_count(visited_t, visited_s, 1, side, c);
        if (get(b, at, 4) > 0) {
          from = at;
          const std::size_t to = m.side_count(visited_t, visited_s, 1, side, 1 - c);
          put(b, from, get(b, from, 4) - 1, 4);
          put(b, to, get(b, to, 4) + 1, 4);
        }
      }
    }
    REQUIRE(from != 0);
    CHECK(restore(b) == Status::corrupt_data);
  }
  {
    // A class count below the leaf's own visits of that class (the total kept).
    Bytes b = good;
    const std::size_t other = 1 - own_c;
    put(b, m.label(own_t, own_s, own_c), get(b, m.label(own_t, own_s, own_c), 4) - 1, 4);
    put(b, m.label(own_t, own_s, other), get(b, m.label(own_t, own_s, other), 4) + 1, 4);
    CHECK(restore(b) == Status::corrupt_data);
  }
  // Counters at the u32 limit whose class counts do not match.
  CHECK(with_field(good, head, 0xFFFFFFFFULL, 4) == Status::corrupt_data);
  CHECK(with_field(good, head + 4, 0xFFFFFFFFULL, 4) == Status::corrupt_data);
  CHECK(with_field(good, m.label(visited_t, visited_s, 0), 0xFFFFFFFFULL, 4) == Status::corrupt_data);
  CHECK(with_field(good, m.side_count(visited_t, visited_s, 0, 1, 1), 0xFFFFFFFFULL, 4) == Status::corrupt_data);
}

TEST_CASE("hostile checkpoint: visits before any sample, and inherited counts at a root, are refused") {
  orf_test::OwnedForest fresh(orf_test::tiny_config());
  const Bytes good = orf_test::checkpoint_bytes(fresh.forest);
  const CheckpointMap m(good);
  REQUIRE(restore(good) == Status::ok);
  Bytes b = good;  // one consistent visit of class 0 at tree 0's root, samples_learned still 0
  put(b, m.leaf(0, 0), 1, 4);
  put(b, m.label(0, 0, 0), 1, 4);
  for (std::size_t i = 0; i < m.n; ++i) put(b, m.side_count(0, 0, i, 0, 0), 1, 4);
  CHECK(restore(b) == Status::corrupt_data);
  set_samples_learned(b, m, 1);  // with one sample learned it is a reachable state
  CHECK(restore(b) == Status::ok);
  // A root leaf inherited nothing: class counts carried as a parent counter are refused.
  Bytes inherited = b;
  put(inherited, m.leaf(0, 0) + 4, 2, 4);
  put(inherited, m.label(0, 0, 1), 2, 4);
  CHECK(restore(inherited) == Status::corrupt_data);
}

TEST_CASE("hostile checkpoint: every field set to all-ones or zero is refused or usable, never a crash") {
  Fixture fx;
  std::size_t refused = 0;
  std::size_t accepted = 0;
  orf_test::OwnedForest target(orf_test::tiny_config());  // a restore replaces its whole state
  for (std::size_t at = otl::orf::kReleaseStampAt; at + 4 <= fx.map.end; ++at) {
    for (const std::size_t width : {std::size_t{4}, std::size_t{8}}) {
      if (at + width > fx.map.end) continue;
      for (const std::uint64_t v : std::initializer_list<std::uint64_t>{~0ULL, 0ULL, 0x80000001ULL}) {
        Bytes b = fx.checkpoint;
        put(b, at, v, width);
        if (b == fx.checkpoint) continue;
        orf_test::reseal(b);
        const Bytes copy = b;
        if (target.forest.restore_checkpoint(orf_test::view(copy)) == Status::ok) {
          ++accepted;
          exercise(target.forest);
        } else {
          ++refused;
        }
      }
    }
  }
  CHECK(refused > 0);
  CHECK(accepted < refused);
}

TEST_CASE("hostile checkpoint: tree age, replacement and window counters are checked against the forest's") {
  Fixture fx;
  const Bytes& good = fx.checkpoint;
  const CheckpointMap& m = fx.map;
  const std::uint64_t samples = get(good, CheckpointMap::stat(0), 8);
  REQUIRE(get(good, m.tree_counter(0, 5), 8) == samples);  // never replaced: aged with every sample
  // Younger than the forest is reachable (a tree a fleet merge brought in), older is not.
  CHECK(with_field(good, m.tree_counter(0, 5), samples - 1, 8) == Status::ok);
  CHECK(with_field(good, m.tree_counter(0, 5), samples + 1, 8) == Status::corrupt_data);
  {  // ... except in format 2, written before fleet merges: there it aged with every sample
    Bytes younger = good;
    put(younger, m.tree_counter(0, 5), samples - 1, 8);
    CHECK(restore(orf_test::without_release_stamp(good, 2)) == Status::ok);
    CHECK(restore(orf_test::without_release_stamp(younger, 2)) == Status::corrupt_data);
    CHECK(restore(orf_test::without_release_stamp(younger, 3)) == Status::ok);
  }
  // A replacement needs a full interval (1000 samples) of age: not reachable at 300 samples.
  {
    Bytes b = good;
    put(b, m.tree_counter(0, 4), 1, 8);
    put(b, CheckpointMap::stat(8), 1, 8);
    CHECK(restore(b) == Status::corrupt_data);
    set_samples_learned(b, m, 1000 + samples);  // ... but it is after 1000 more samples, at age 300
    put(b, m.tree_counter(0, 5), samples, 8);
    CHECK(restore(b) == Status::ok);
    put(b, CheckpointMap::stat(8), 0, 8);  // the forest's count is the trees' sum
    CHECK(restore(b) == Status::corrupt_data);
  }
  // Splits: at least the current tree's (node count - 1) / 2, exactly that while never replaced.
  const std::size_t t = split_tree(m);
  const std::uint64_t splits = get(good, m.tree_counter(t, 3), 8);
  REQUIRE(splits == m.node_count[t] / 2);
  {
    Bytes b = good;
    put(b, m.tree_counter(t, 3), splits + 1, 8);
    put(b, CheckpointMap::stat(4), get(b, CheckpointMap::stat(4), 8) + 1, 8);
    CHECK(restore(b) == Status::corrupt_data);
  }
  // The window: errors <= samples <= the age since the last check (age mod 1000 here).
  const std::size_t window = m.tree_at[0] + CheckpointMap::kWindow;
  const std::uint64_t window_samples = get(good, window, 4);
  REQUIRE(window_samples == get(good, m.tree_counter(0, 0), 8));  // no check yet: every OOB sample of the tree
  CHECK(with_field(good, window, window_samples + 1, 4) == Status::corrupt_data);
  CHECK(with_field(good, window + 4, window_samples + 1, 4) == Status::corrupt_data);
  CHECK(with_field(good, window, 0xFFFFFFFFULL, 4) == Status::corrupt_data);
  CHECK(with_field(good, window + 4, 0, 4) == Status::ok);  // fewer errors: reachable
}

TEST_CASE("hostile checkpoint: the trees' leaves must fit the shared slot pool of the stored budget") {
  Fixture fx;
  std::uint32_t leaves = 0;
  for (std::size_t t = 0; t < fx.map.tree_at.size(); ++t) leaves += static_cast<std::uint32_t>(fx.map.leaf_count(t));
  for (const std::uint32_t slots : {leaves - 1U, leaves}) {
    otl::orf::ForestConfig config = orf_test::tiny_config();
    config.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(config, slots);
    REQUIRE(otl::orf::Forest::pools(config).leaf_slots == slots);
    Bytes b = fx.checkpoint;
    put(b, orf_test::CheckpointAt::kBudget, config.memory_budget_bytes, 8);  // the stored config's budget
    INFO("slots " << slots << ", leaves " << leaves);
    // (the per-tree node pool is twice the fair share, so no single tree is over its own)
    CHECK(restore(b, config) == (slots < leaves ? Status::corrupt_data : Status::ok));
  }
}

TEST_CASE("hostile checkpoint: versions 1, 0, 5 are refused as unsupported_version, 2, 3 and 4 read") {
  Fixture fx;
  Bytes b = fx.checkpoint;
  REQUIRE(get(b, 4, 2) == 4);
  for (const std::uint64_t version : {1U, 0U, 5U, 0xFFFFU}) {
    put(b, 4, version, 2);
    CHECK(restore(b) == Status::unsupported_version);
    otl::orf::ForestConfig config;
    orf_test::reseal(b);
    CHECK(otl::orf::Forest::read_checkpoint_config(orf_test::view(b), config) == Status::unsupported_version);
  }
  CHECK(restore(fx.checkpoint) == Status::ok);
  CHECK(restore(orf_test::without_release_stamp(fx.checkpoint, 3)) == Status::ok);
  CHECK(restore(orf_test::without_release_stamp(fx.checkpoint, 2)) == Status::ok);
  // Format 4 read as 3 (no stamp where the size is expected) or 3 as 4: refused.
  put(b, 4, 3, 2);
  CHECK(restore(b) != Status::ok);
  Bytes old = orf_test::without_release_stamp(fx.checkpoint, 3);
  put(old, 4, 4, 2);
  CHECK(restore(old) != Status::ok);
}

TEST_CASE("hostile checkpoint: the release stamp is checked field by field") {
  Fixture fx;
  const Bytes& good = fx.checkpoint;
  otl::orf::Release writer;
  REQUIRE(otl::orf::read_release_stamp(orf_test::view(good), writer) == Status::ok);
  CHECK(writer == otl::orf::kThisRelease);
  CHECK(otl::orf::identify_model_file(orf_test::view(good)).writer == otl::orf::kThisRelease);
  const std::size_t at = otl::orf::kReleaseStampAt;
  CHECK(with_field(good, at + 6, 1, 2) == Status::corrupt_data);   // the stamp's reserved field
  CHECK(with_field(good, at + 8, 1, 2) == Status::corrupt_data);   // the framing's reserved field
  CHECK(with_field(good, at, 0, 6) == Status::corrupt_data);       // 0.0.0: no release
  Bytes before_stamps = good;  // a release before the first that stamps: no such writer
  put(before_stamps, at, 0, 2);
  put(before_stamps, at + 2, 2, 2);
  put(before_stamps, at + 4, 9, 2);  // 0.2.9
  CHECK(restore(before_stamps) == Status::corrupt_data);
  Bytes later = good;  // a later release writing the same format: read
  put(later, at, 7, 2);
  put(later, at + 2, 0xFFFF, 2);
  put(later, at + 4, 0xFFFF, 2);
  CHECK(restore(later) == Status::ok);
  orf_test::reseal(later);
  CHECK(otl::orf::identify_model_file(orf_test::view(later)).writer == (otl::orf::Release{7, 0xFFFF, 0xFFFF}));
  // The content after the framing is the same, so is the fingerprint, in every format.
  const std::uint32_t fingerprint = otl::orf::content_fingerprint(orf_test::view(good));
  CHECK(fingerprint != 0U);
  CHECK(otl::orf::content_fingerprint(orf_test::view(later)) == fingerprint);
  CHECK(otl::orf::content_fingerprint(orf_test::view(orf_test::without_release_stamp(good, 3))) == fingerprint);
}

// ---- compact model -------------------------------------------------------------------

namespace {

/// Opens `patched` (resealed) with and without the CRC check; an accepted model is used.
Status open_model(const Bytes& patched_in) {
  Bytes patched = patched_in;
  orf_test::reseal(patched);
  const Bytes copy = patched;
  CompactModel model;
  const Status status = model.open(orf_test::view(copy));
  CompactModel bypass;
  CHECK(otl::orf::detail::open_compact_model(orf_test::view(copy), false, bypass) == status);
  if (status == Status::ok) {
    std::vector<float> x(model.num_features(), 0.5F);
    std::vector<float> distribution(model.num_classes());
    std::uint32_t label = 0;
    CHECK(model.predict(Span<const float>(x.data(), x.size()), Span<float>(distribution.data(), distribution.size()),
                        label) == Status::ok);
    for (std::size_t t = 0; t < model.num_trees(); ++t) (void)model.tree_shape(t);
  }
  return status;
}

Status model_with_field(const Bytes& good, std::size_t at, std::uint64_t v, std::size_t width) {
  Bytes b = good;
  put(b, at, v, width);
  return open_model(b);
}

}  // namespace

TEST_CASE("hostile compact model: header counts that wrap 32-bit size arithmetic are refused") {
  orf_test::TinyForest tiny;
  const Bytes good = orf_test::compact_bytes(tiny.owned.forest);
  REQUIRE(open_model(good) == Status::ok);
  using At = orf_test::CompactModelAt;
  const std::uint64_t nodes = get(good, At::kTotalNodes, 4);
  const std::uint64_t leaves = get(good, At::kTotalLeaves, 4);
  // Node records are 8 bytes (P = 2) and leaf payloads 4 (K = 2): 2^29 more nodes or 2^30
  // more leaves add exactly 2^32 bytes, which a 32-bit size formula would not notice.
  CHECK(model_with_field(good, At::kTotalNodes, nodes + (1ULL << 29), 4) == Status::corrupt_data);
  CHECK(model_with_field(good, At::kTotalLeaves, leaves + (1ULL << 30), 4) == Status::corrupt_data);
  for (const std::uint64_t v : std::initializer_list<std::uint64_t>{0ULL, 0xFFFFFFFFULL}) {
    CHECK(model_with_field(good, At::kTotalNodes, v, 4) == Status::corrupt_data);
    CHECK(model_with_field(good, At::kTotalLeaves, v, 4) == Status::corrupt_data);
  }
  // Tree table: node count and leaf count 0xFFFF.
  const std::size_t table = At::kFeatureMap + 8 * 3;
  CHECK(model_with_field(good, table, 0xFFFF, 2) == Status::corrupt_data);
  CHECK(model_with_field(good, table + 2, 0xFFFF, 2) == Status::corrupt_data);
}

TEST_CASE("hostile compact model: leaf frequencies that do not sum to one are refused") {
  orf_test::TinyForest tiny;
  const Bytes good = orf_test::compact_bytes(tiny.owned.forest);
  const std::size_t total_leaves = get_size(good, orf_test::CompactModelAt::kTotalLeaves, 4);
  const std::size_t leaves_at = good.size() - 4 - 4 * total_leaves;  // K = 2: 4 bytes a leaf
  for (std::size_t leaf = 0; leaf < total_leaves; ++leaf) {
    const std::uint64_t sum = get(good, leaves_at + 4 * leaf, 2) + get(good, leaves_at + 4 * leaf + 2, 2);
    CHECK(sum >= 65535 - 1);
    CHECK(sum <= 65535 + 1);
  }
  CHECK(model_with_field(good, leaves_at, 0xFFFFFFFFULL, 4) == Status::corrupt_data);  // twice the mass
  CHECK(model_with_field(good, leaves_at, 0, 4) == Status::corrupt_data);              // no mass at all
  CHECK(model_with_field(good, leaves_at, 65535 - 2, 4) == Status::corrupt_data);      // 2 short (K = 2)
  // Mass moved between the classes: still a distribution.
  const std::uint64_t q0 = get(good, leaves_at, 2);
  const std::uint64_t q1 = get(good, leaves_at + 2, 2);
  const std::uint64_t first = q0 + q1 < 65535 ? q0 + q1 : 65535;
  CHECK(model_with_field(good, leaves_at, first | ((q0 + q1 - first) << 16), 4) == Status::ok);
}

TEST_CASE("hostile compact model: every field set to all-ones or zero is refused or usable, never a crash") {
  orf_test::TinyForest tiny;
  const Bytes good = orf_test::compact_bytes(tiny.owned.forest);
  std::size_t refused = 0;
  for (std::size_t at = 6; at + 4 <= good.size() - 4; ++at) {
    for (const std::size_t width : {std::size_t{2}, std::size_t{4}}) {
      for (const std::uint64_t v : std::initializer_list<std::uint64_t>{~0ULL, 0ULL, 0x8001ULL}) {
        Bytes b = good;
        put(b, at, v, width);
        if (b == good) continue;
        refused += open_model(b) != Status::ok ? 1U : 0U;
      }
    }
  }
  CHECK(refused > 0);
}

TEST_CASE("hostile compact model: the release stamp and the format-1 header are checked field by field") {
  orf_test::TinyForest tiny;
  const Bytes good = orf_test::compact_bytes(tiny.owned.forest);
  REQUIRE(get(good, 4, 2) == 2);
  const std::size_t at = otl::orf::kReleaseStampAt;
  CHECK(model_with_field(good, at + 6, 1, 2) == Status::corrupt_data);  // the stamp's reserved field
  CHECK(model_with_field(good, at, 0, 6) == Status::corrupt_data);      // 0.0.0: no release
  Bytes before_stamps = good;                                           // 0.2.9: before the first stamping release
  put(before_stamps, at + 2, 2, 2);
  put(before_stamps, at + 4, 9, 2);
  CHECK(open_model(before_stamps) == Status::corrupt_data);
  Bytes later = good;  // a later release writing the same format: read, and named
  put(later, at, 1, 2);
  CHECK(open_model(later) == Status::ok);
  orf_test::reseal(later);
  CompactModel model;
  REQUIRE(model.open(orf_test::view(later)) == Status::ok);
  CHECK(model.format_version() == 2U);
  CHECK(model.writer_release() == (otl::orf::Release{1, otl::orf::kThisRelease.minor, otl::orf::kThisRelease.patch}));
  // The same forest as format 1: read, no writer recorded, the same predictions and fingerprint.
  const Bytes v1 = orf_test::without_release_stamp(good, 1);
  CHECK(v1.size() + otl::orf::kReleaseStampBytes == good.size());
  CompactModel old;
  REQUIRE(old.open(orf_test::view(v1)) == Status::ok);
  REQUIRE(model.open(orf_test::view(good)) == Status::ok);
  CHECK(old.format_version() == 1U);
  CHECK_FALSE(old.writer_release().known());
  CHECK(model.writer_release() == otl::orf::kThisRelease);
  CHECK(old.fingerprint() == model.fingerprint());
  CHECK(old.fingerprint() == otl::orf::content_fingerprint(orf_test::view(good)));
  const orf_test::Samples& s = more_samples();
  for (std::size_t i = 0; i < s.size(); ++i) {
    float a[2];
    float b[2];
    std::uint32_t la = 9;
    std::uint32_t lb = 8;
    REQUIRE(old.predict(s.row(i), Span<float>(a, 2), la) == Status::ok);
    REQUIRE(model.predict(s.row(i), Span<float>(b, 2), lb) == Status::ok);
    CHECK(la == lb);
    CHECK(a[0] == b[0]);
  }
  // Format 1 bytes claiming format 2 and the reverse: refused, never misread.
  Bytes v1_as_2 = v1;
  put(v1_as_2, 4, 2, 2);
  CHECK(open_model(v1_as_2) != Status::ok);
  Bytes v2_as_1 = good;
  put(v2_as_1, 4, 1, 2);
  CHECK(open_model(v2_as_1) != Status::ok);
  for (const std::uint64_t version : {0U, 3U, 0xFFFFU}) {
    Bytes b = good;
    put(b, 4, version, 2);
    CHECK(open_model(b) == Status::unsupported_version);
  }
  // Every field of the format-1 copy set to all-ones or zero: refused or usable.
  std::size_t refused = 0;
  for (std::size_t field = 6; field + 4 <= v1.size() - 4; ++field) {
    Bytes b = v1;
    put(b, field, ~0ULL, 4);
    if (b != v1) refused += open_model(b) != Status::ok ? 1U : 0U;
  }
  CHECK(refused > 0);
}

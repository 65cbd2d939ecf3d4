// Full checkpoint: every bit of learning state, so training resumes exactly where it
// stopped (docs/model-format.md, "Checkpoint").  Restoring runs the decoder twice over the
// bytes: a first pass only validates, the second writes; so a rejected checkpoint leaves
// the forest untouched.
#include <cmath>
#include <initializer_list>

#include "little_endian.hpp"
#include "otl/core/byte_io.hpp"
#include "otl/core/crc32.hpp"
#include "otl/orf/forest.hpp"
#include "otl/orf/format_version.hpp"
#include "tree.hpp"

namespace otl::orf {
namespace {

constexpr std::size_t kConfigBytes = 9 * 4 + 4 + 4 + 8 + 8 + 4 + 4;
/// Bit 0 of the config's flags word (formerly reserved, 0): the replay buffer is on; its two
/// config fields follow the config and its state the trees.  A forest without it writes the
/// version-2 bytes it always wrote.
constexpr std::uint16_t kFlagReplay = 1U;
constexpr std::size_t kReplayConfigBytes = 2 * 4;
constexpr std::size_t kReplayStateBytes = 4 + 4 + 16 + 8;
constexpr std::size_t kStatCount = 9;
constexpr std::size_t kTreeHeaderBytes = 16 + 6 * 8 + 2 * 4 + 2 * 4;
constexpr std::uint8_t kNodeReferenced = 1U;
constexpr std::uint8_t kSlotUsed = 2U;
/// Largest value a restored 64-bit counter may hold: 2^53.  Every count stays exact as a
/// double in the host tools' reports, and no increment can wrap (at 10^6 samples a second
/// 2^53 takes 285 years), so a count beyond it is not a state a forest can have reached.
constexpr std::uint64_t kMaxPlausibleCount = std::uint64_t{1} << 53;
/// A leaf's counter + parent counter is its vote's divisor, a u32 (add_leaf_vote, the
/// compact model's quantizer): a leaf whose statistics do not fit is refused.
constexpr std::uint64_t kMaxLeafTotal = 0xFFFFFFFFU;

std::size_t node_record_bytes(const ForestConfig& c) noexcept { return 10U + 3U * c.num_projection_features; }
std::size_t test_record_bytes(const ForestConfig& c) noexcept { return 3U * c.num_projection_features + 2U; }
std::size_t leaf_record_bytes(const ForestConfig& c) noexcept {
  return 8U + 4U * c.num_classes + c.num_random_tests * (test_record_bytes(c) + 8U * c.num_classes);
}

void write_config(ByteWriter& w, const ForestConfig& c) noexcept {
  for (std::uint32_t v : {c.num_classes, c.num_features, c.num_trees, c.max_depth, c.num_random_tests,
                          c.num_projection_features, c.counter_threshold, c.num_epochs, c.scaling_warmup_samples}) {
    w.write_u32(v);
  }
  w.write_f32(c.min_gain);
  w.write_u8(static_cast<std::uint8_t>(c.score_formula));
  w.write_u8(static_cast<std::uint8_t>(c.feature_scaling));
  const bool replay = c.replay_capacity_samples != 0;
  w.write_u16(replay ? kFlagReplay : 0U);
  w.write_u64(c.seed);
  w.write_u64(c.memory_budget_bytes);
  w.write_f32(c.replacement_max_oob_error);
  w.write_u32(c.replacement_interval_samples);
  if (replay) {
    w.write_u32(c.replay_capacity_samples);
    w.write_u32(c.replay_updates_per_sample);
  }
}

void read_config(ByteReader& r, ForestConfig& c) noexcept {
  for (std::uint32_t* v : {&c.num_classes, &c.num_features, &c.num_trees, &c.max_depth, &c.num_random_tests,
                           &c.num_projection_features, &c.counter_threshold, &c.num_epochs, &c.scaling_warmup_samples}) {
    r.read_u32(*v);
  }
  r.read_f32(c.min_gain);
  std::uint8_t formula = 0;
  std::uint8_t scaling = 0;
  std::uint16_t reserved = 0;
  r.read_u8(formula);
  r.read_u8(scaling);
  r.read_u16(reserved);
  r.read_u64(c.seed);
  r.read_u64(c.memory_budget_bytes);
  r.read_f32(c.replacement_max_oob_error);
  r.read_u32(c.replacement_interval_samples);
  c.score_formula = static_cast<ScoreFormula>(formula);
  c.feature_scaling = static_cast<FeatureScaling>(scaling);
  c.replay_capacity_samples = 0;
  c.replay_updates_per_sample = 0;
  if ((reserved & kFlagReplay) != 0U) {
    r.read_u32(c.replay_capacity_samples);
    r.read_u32(c.replay_updates_per_sample);
    if (c.replay_capacity_samples == 0) c.num_classes = 0;  // a set flag with the buffer off: damage
  }
  if ((reserved & ~kFlagReplay) != 0U) c.num_classes = 0;  // fails validate(): reserved bits must be zero
}

void write_rng(ByteWriter& w, const Pcg32& rng) noexcept {
  w.write_u64(rng.state());
  w.write_u64(rng.increment());
}

void write_test(ByteWriter& w, const detail::RandomTest& test, std::uint32_t projection) noexcept {
  for (std::uint32_t j = 0; j < projection; ++j) {
    w.write_u16(test.feature[j]);
    w.write_u8(static_cast<std::uint8_t>(test.weight[j]));
  }
  w.write_u16(static_cast<std::uint16_t>(test.threshold));
}

/// Bytes before the config: magic, version, the release stamp (format 4), a reserved u16 and
/// the total size.
std::size_t framing_bytes(ConstByteSpan bytes) noexcept {
  return header_bytes(ModelFileKind::checkpoint, detail::load_u16(bytes.data() + 4));
}

/// Framing (size, magic, version, release stamp, CRC) of a whole checkpoint.
Status check_framing(ConstByteSpan bytes, bool verify_checksum) noexcept {
  if (bytes.size() < kCheckpointV3FramingBytes + kConfigBytes + 4U) return Status::truncated;
  const std::uint8_t* p = bytes.data();
  if (detail::load_u32(p) != kCheckpointMagic) return Status::bad_magic;
  const std::uint16_t version = detail::load_u16(p + 4);
  if (version < kOldestCheckpointVersionRead || version > kCheckpointVersion) return Status::unsupported_version;
  const std::size_t framing = framing_bytes(bytes);
  if (bytes.size() < framing + kConfigBytes + 4U) return Status::truncated;
  const std::uint8_t* size_at = p + framing - 8U;
  const std::uint64_t declared = detail::load_u32(size_at) | (static_cast<std::uint64_t>(detail::load_u32(size_at + 4)) << 32);
  if (declared > bytes.size()) return Status::truncated;
  if (declared < bytes.size() || detail::load_u16(size_at - 2) != 0) return Status::corrupt_data;
  Release writer;
  if (stamps_release(ModelFileKind::checkpoint, version) && read_release_stamp(bytes, writer) != Status::ok) {
    return Status::corrupt_data;
  }
  const std::size_t crc_at = bytes.size() - 4U;
  if (!verify_checksum) return Status::ok;
  return crc32(bytes.first(crc_at)) == detail::load_u32(p + crc_at) ? Status::ok : Status::checksum_mismatch;
}

bool test_valid(const detail::RandomTest& test, const ForestConfig& c) noexcept {
  for (std::uint32_t j = 0; j < c.num_projection_features; ++j) {
    if (test.feature[j] >= c.num_features || test.weight[j] == 0 || test.weight[j] < -detail::kWeightMax) return false;
    for (std::uint32_t i = 0; i < j; ++i) {
      if (test.feature[i] == test.feature[j]) return false;
    }
  }
  return true;
}

/// A leaf node's test: the writer stores it all zero (init_leaf), so anything else is damage.
bool test_zero(const detail::RandomTest& test, const ForestConfig& c) noexcept {
  for (std::uint32_t j = 0; j < c.num_projection_features; ++j) {
    if (test.feature[j] != 0U || test.weight[j] != 0) return false;
  }
  return test.threshold == 0;
}

/// True when first and first + 1 are both below count, without computing first + 1 (which
/// wraps for first = 0xFFFFFFFF).
bool pair_below(std::uint32_t first, std::uint32_t count) noexcept { return count >= 2U && first <= count - 2U; }

/// True when count records of record_bytes each fit in remaining bytes (no multiplication).
bool records_fit(std::size_t count, std::size_t record_bytes, std::size_t remaining) noexcept {
  return count <= remaining / record_bytes;
}

/// What a tree record's leaf slots may hold besides their own consistency.
struct LeafRules {
  bool learned_any;  // the tree's age > 0: without it no leaf of it was ever visited
  bool split_tree;   // node count > 1: else slot 0 is the root's, which inherited nothing
};

/// Test i's counts (left[K], right[K]) against the slot's class counts: both sides together
/// are the slot's own visits of each class, the same for every test (`own`, set by test 0)
/// and within the class count; they sum to the visit counter.
bool test_counts_consistent(const std::uint32_t* counts, const std::uint32_t* labels, std::uint32_t k,
                            std::uint32_t i, std::uint64_t counter, std::uint64_t* own) noexcept {
  std::uint64_t visits = 0;
  bool ok = true;
  for (std::uint32_t j = 0; j < k; ++j) {
    const std::uint64_t sides = static_cast<std::uint64_t>(counts[j]) + counts[k + j];
    if (i == 0) own[j] = sides;
    ok = ok && sides == own[j] && sides <= labels[j];
    visits += sides;
  }
  return ok && visits == counter;  // every visit since creation went to one side
}

/// What the forest-wide counters must agree with, summed over the trees as they are read.
struct TreeTotals {
  std::uint64_t splits = 0;          // Σ of the trees' split counters
  std::uint64_t splits_refused = 0;  // Σ of the trees' own counters
  std::uint64_t replaced = 0;        // Σ of the trees' replacement counters
  std::uint64_t leaves = 0;          // Σ leaf counts: slots taken from the shared pool
  std::uint64_t oob_samples = 0;               // Σ of the trees' OOB counts
  std::uint64_t max_oob_samples = 0;           // the largest of them
};

}  // namespace

namespace detail {

struct CheckpointCodec {
  static std::size_t size(const Forest& f) noexcept {
    const ForestConfig& c = f.config_;
    std::size_t n = kCheckpointFramingBytes + kConfigBytes + 16U + 8U * kStatCount + 8U * c.num_features + 4U;
    if (c.replay_capacity_samples != 0) {
      n += kReplayConfigBytes + kReplayStateBytes + static_cast<std::size_t>(f.replay_count_) * (4U * c.num_features + 1U);
    }
    for (std::size_t t = 0; t < c.num_trees; ++t) {
      const Tree& tree = f.trees_[t];
      n += kTreeHeaderBytes + tree.node_count * node_record_bytes(c) + tree.leaf_count * leaf_record_bytes(c);
    }
    return n;
  }

  static void write_stats(ByteWriter& w, const ForestStats& s) noexcept {
    for (std::uint64_t v : {s.samples_learned, s.rejected_non_finite, s.rejected_bad_label, s.rejected_bad_size,
                            s.splits, s.splits_refused, s.oob_samples, s.oob_errors, s.trees_replaced}) {
      w.write_u64(v);
    }
  }

  /// The replay buffer: fill, next row, its generator, the replay count, then the rows held
  /// (oldest first is not needed: rows are stored in buffer order) and their labels.
  static void write_replay(ByteWriter& w, const Forest& f) noexcept {
    w.write_u32(f.replay_count_);
    w.write_u32(f.replay_next_);
    write_rng(w, f.replay_rng_);
    w.write_u64(f.stats_.replays);
    const std::size_t values = static_cast<std::size_t>(f.replay_count_) * f.config_.num_features;
    for (std::size_t i = 0; i < values; ++i) w.write_f32(f.replay_rows_[i]);
    for (std::uint32_t i = 0; i < f.replay_count_; ++i) w.write_u8(f.replay_labels_[i]);
  }

  static bool read_replay(ByteReader& r, Forest& f, bool apply) noexcept {
    const ForestConfig& c = f.config_;
    std::uint32_t count = 0;
    std::uint32_t next = 0;
    std::uint64_t replays = 0;
    r.read_u32(count);
    r.read_u32(next);
    bool ok = read_rng(r, f.replay_rng_, apply);
    r.read_u64(replays);
    // A ring fills from row 0: until it is full the next row is the fill.
    ok = ok && count <= c.replay_capacity_samples && next < c.replay_capacity_samples &&
         (count == c.replay_capacity_samples || next == count) && replays <= kMaxPlausibleCount &&
         records_fit(count, 4U * c.num_features + 1U, r.remaining());
    if (!ok) return false;
    const std::size_t values = static_cast<std::size_t>(count) * c.num_features;
    for (std::size_t i = 0; i < values; ++i) {
      float v = 0.0F;
      r.read_f32(v);
      ok = ok && std::isfinite(v);
      if (apply) f.replay_rows_[i] = v;
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      std::uint8_t label = 0;
      r.read_u8(label);
      ok = ok && label < c.num_classes;
      if (apply) f.replay_labels_[i] = label;
    }
    if (apply) {
      f.replay_count_ = count;
      f.replay_next_ = next;
      f.stats_.replays = replays;
    }
    return ok;
  }

  static void write_tree(ByteWriter& w, const Tree& tree, const ForestConfig& c) noexcept {
    write_rng(w, tree.rng);
    for (std::uint64_t v : {tree.oob_samples, tree.oob_errors, tree.splits_refused, tree.splits, tree.replaced, tree.age}) {
      w.write_u64(v);
    }
    w.write_u32(tree.window_oob_samples);
    w.write_u32(tree.window_oob_errors);
    w.write_u32(tree.node_count);
    w.write_u32(tree.leaf_count);
    // Leaves are numbered by their rank in node order: which pool slots a tree holds is no
    // part of the learning state (it never changes a decision), so it is not written.
    std::uint32_t rank = 0;
    for (std::uint32_t i = 0; i < tree.node_count; ++i) {
      const Node& n = tree.nodes[i];
      w.write_u32(n.is_leaf != 0U ? rank++ : n.child);
      w.write_u8(n.depth);
      w.write_u8(n.is_leaf);
      w.write_u16(0);
      write_test(w, n.test, c.num_projection_features);
    }
    const std::uint32_t k = c.num_classes;
    const std::uint32_t tests = c.num_random_tests;
    for (std::uint32_t node = 0; node < tree.node_count; ++node) {
      if (tree.nodes[node].is_leaf == 0U) continue;
      const std::uint32_t s = tree.nodes[node].child;
      w.write_u32(tree.leaves[s].counter);
      w.write_u32(tree.leaves[s].parent_counter);
      for (std::uint32_t i = 0; i < k; ++i) w.write_u32(tree.label_counts[static_cast<std::size_t>(s) * k + i]);
      for (std::uint32_t i = 0; i < tests; ++i) {
        write_test(w, leaf_test(tree, c, s, i), c.num_projection_features);
        const std::uint32_t* counts = tree.test_counts + (static_cast<std::size_t>(s) * tests + i) * 2U * k;
        for (std::uint32_t j = 0; j < 2U * k; ++j) w.write_u32(counts[j]);
      }
    }
  }

  static Status write(const Forest& f, ByteSpan out, std::size_t& written) noexcept {
    written = 0;
    if (!f.initialized_) return Status::not_initialized;
    const std::size_t total = size(f);
    if (out.size() < total) return Status::out_of_bounds;
    ByteWriter w(out.first(total));
    w.write_u32(kCheckpointMagic);
    w.write_u16(kCheckpointVersion);
    for (std::uint16_t v : {kThisRelease.major, kThisRelease.minor, kThisRelease.patch, std::uint16_t{0}}) {
      w.write_u16(v);  // the release stamp (format_version.hpp)
    }
    w.write_u16(0);
    w.write_u64(total);
    write_config(w, f.config_);
    write_rng(w, f.rng_);
    write_stats(w, f.stats_);
    for (std::size_t i = 0; i < f.config_.num_features; ++i) w.write_f32(f.feature_min_[i]);
    for (std::size_t i = 0; i < f.config_.num_features; ++i) w.write_f32(f.feature_max_[i]);
    for (std::size_t t = 0; t < f.config_.num_trees; ++t) write_tree(w, f.trees_[t], f.config_);
    if (f.config_.replay_capacity_samples != 0) write_replay(w, f);
    w.write_u32(crc32(w.written()));
    if (w.status() != Status::ok) return w.status();
    written = w.size();
    return Status::ok;
  }

  // ---- decoding: every read goes through `apply`; with apply == false nothing changes ----

  static bool read_rng(ByteReader& r, Pcg32& rng, bool apply) noexcept {
    std::uint64_t state = 0;
    std::uint64_t increment = 0;
    r.read_u64(state);
    r.read_u64(increment);
    if (apply) rng.set_state(state, increment);
    return (increment & 1U) != 0U;  // PCG increments are odd
  }

  static void read_test(ByteReader& r, RandomTest& test, std::uint32_t projection) noexcept {
    test = RandomTest{};
    for (std::uint32_t j = 0; j < projection; ++j) {
      std::uint8_t weight = 0;
      r.read_u16(test.feature[j]);
      r.read_u8(weight);
      test.weight[j] = static_cast<std::int8_t>(weight);
    }
    std::uint16_t threshold = 0;
    r.read_u16(threshold);
    test.threshold = static_cast<std::int16_t>(threshold);
  }

  /// Marks the children of split node i (and checks their index and depth); false on a
  /// structural defect.
  static bool check_split(const Node& n, std::uint32_t i, const std::uint8_t* nodes_at, std::size_t record,
                          std::uint32_t node_count, std::uint8_t* visit, const ForestConfig& c) noexcept {
    const std::uint32_t child = n.child;
    if (child <= i || (child & 1U) == 0U || !pair_below(child, node_count) || n.depth >= c.max_depth) return false;
    if ((visit[child] & kNodeReferenced) != 0U || (visit[child + 1U] & kNodeReferenced) != 0U) return false;
    visit[child] |= kNodeReferenced;
    visit[child + 1U] |= kNodeReferenced;
    const std::uint32_t depth_left = nodes_at[record * child + 4U];
    const std::uint32_t depth_right = nodes_at[record * (child + 1U) + 4U];
    return depth_left == n.depth + 1U && depth_right == n.depth + 1U && test_valid(n.test, c);
  }

  static bool read_nodes(ByteReader& r, ConstByteSpan bytes, Tree& tree, std::uint32_t node_count,
                         std::uint32_t leaf_count, std::uint8_t* visit, const std::uint32_t* slot_map,
                         const ForestConfig& c, bool apply) noexcept {
    const std::size_t record = node_record_bytes(c);
    if (!records_fit(node_count, record, r.remaining())) return false;
    const std::uint8_t* nodes_at = bytes.data() + r.position();
    for (std::uint32_t i = 0; i < node_count; ++i) visit[i] = 0;
    bool ok = true;
    for (std::uint32_t i = 0; i < node_count; ++i) {
      Node n{};
      std::uint16_t reserved = 0;
      r.read_u32(n.child);
      r.read_u8(n.depth);
      r.read_u8(n.is_leaf);
      r.read_u16(reserved);
      read_test(r, n.test, c.num_projection_features);
      ok = ok && reserved == 0 && n.is_leaf <= 1U && (i != 0 || n.depth == 0);
      if (ok && n.is_leaf != 0U) {
        ok = n.child < leaf_count && (visit[n.child] & kSlotUsed) == 0U && test_zero(n.test, c);
        if (ok) visit[n.child] |= kSlotUsed;
      } else if (ok) {
        ok = check_split(n, i, nodes_at, record, node_count, visit, c);
      }
      set_node_test(n, n.is_leaf != 0U ? RandomTest{} : n.test);  // a leaf's test is zero (find_leaves evaluates it)
      if (apply && n.is_leaf != 0U) n.child = slot_map[n.child];  // the file's slot -> the pool's
      if (apply) tree.nodes[i] = n;
    }
    for (std::uint32_t i = 1; ok && i < node_count; ++i) ok = (visit[i] & kNodeReferenced) != 0U;
    for (std::uint32_t s = 0; ok && s < leaf_count; ++s) ok = (visit[s] & kSlotUsed) != 0U;
    return ok;
  }

  /// One leaf slot.  Its statistics must be a state update_tree() can produce: class counts
  /// = inherited + own visits, so they sum to counter + parent counter (which must fit the
  /// u32 the vote divides by), every test splits the same own visits of each class, no
  /// visit before any sample, nothing inherited by a root.
  static bool read_leaf(ByteReader& r, Tree& tree, std::uint32_t s, const ForestConfig& c, LeafRules rules,
                        bool apply) noexcept {  // s: the pool slot the file's leaf goes to (apply only)
    const std::uint32_t k = c.num_classes;
    const std::uint32_t tests = c.num_random_tests;
    LeafHead head{};
    r.read_u32(head.counter);
    r.read_u32(head.parent_counter);
    std::uint32_t labels[kMaxClasses] = {};
    std::uint64_t label_total = 0;
    for (std::uint32_t i = 0; i < k; ++i) {
      r.read_u32(labels[i]);
      label_total += labels[i];
      if (apply) tree.label_counts[static_cast<std::size_t>(s) * k + i] = labels[i];
    }
    const std::uint64_t total = static_cast<std::uint64_t>(head.counter) + head.parent_counter;
    bool ok = label_total == total && total <= kMaxLeafTotal && (rules.learned_any || head.counter == 0U) &&
              (rules.split_tree || head.parent_counter == 0U);
    std::uint64_t own[kMaxClasses] = {};
    for (std::uint32_t i = 0; i < tests; ++i) {
      RandomTest test{};
      read_test(r, test, c.num_projection_features);
      std::uint32_t counts[2U * kMaxClasses] = {};
      for (std::uint32_t j = 0; j < 2U * k; ++j) r.read_u32(counts[j]);
      ok = ok && test_valid(test, c) && test_counts_consistent(counts, labels, k, i, head.counter, own);
      if (apply) {
        std::uint32_t* stored = tree.test_counts + (static_cast<std::size_t>(s) * tests + i) * 2U * k;
        for (std::uint32_t j = 0; j < 2U * k; ++j) stored[j] = counts[j];
        store_leaf_test(tree, c, s, i, test);
      }
    }
    if (apply) tree.leaves[s] = head;
    return ok;
  }

  /// The tree's six u64 counters and two u32 window counters against the forest's stats and
  /// its node count: a state update() and the replacement rule can reach.
  struct TreeCounters {
    std::uint64_t oob_samples, oob_errors, splits_refused, splits, replaced, age;
    std::uint32_t window_samples, window_errors;
  };
  static bool counters_valid(const TreeCounters& k, std::uint32_t node_count, const ForestStats& stats,
                             const ForestConfig& c, std::uint16_t version) noexcept {
    const std::uint64_t interval = c.replacement_interval_samples;
    bool ok = k.oob_errors <= k.oob_samples && k.oob_samples <= stats.samples_learned &&
              k.splits_refused <= kMaxPlausibleCount && k.splits <= kMaxPlausibleCount &&
              k.splits >= node_count / 2U && (k.replaced != 0U || k.splits == node_count / 2U) &&
              k.age <= stats.samples_learned && k.window_errors <= k.window_samples &&
              k.window_samples <= k.oob_samples;
    // From format 3 a tree may be younger than its forest without a replacement: a fleet
    // merge (forest_merge.hpp) brings trees from forests that learned fewer samples.  In
    // format 2 every tree never replaced was planted at init and aged with every sample.
    const bool planted_at_init = version < 3U && k.replaced == 0U;
    ok = ok && (!planted_at_init || k.age == stats.samples_learned);
    if (interval == 0U) return ok && k.replaced == 0U && k.window_samples == 0U;  // no replacement, no window
    // Each replacement happened at an age that was a multiple of the interval (>= 1 of them),
    // so age + replaced * interval <= samples_learned (compared by division: no product); the
    // window holds the OOB samples since the last multiple of the interval.
    ok = ok && k.replaced <= (stats.samples_learned - k.age) / interval;
    return ok && k.window_samples <= k.age % interval;
  }

  /// One tree record; `stats` are the forest's counters (already read), `totals` gathers
  /// what they must agree with.
  static bool read_tree(ByteReader& r, ConstByteSpan bytes, Forest& f, Tree& tree, const ForestStats& stats,
                        TreeTotals& totals, bool apply) noexcept {
    const ForestConfig& c = f.config_;
    bool ok = read_rng(r, tree.rng, apply);
    TreeCounters k{};
    for (std::uint64_t* v : {&k.oob_samples, &k.oob_errors, &k.splits_refused, &k.splits, &k.replaced, &k.age}) {
      r.read_u64(*v);
    }
    r.read_u32(k.window_samples);
    r.read_u32(k.window_errors);
    std::uint32_t node_count = 0;
    std::uint32_t leaf_count = 0;
    r.read_u32(node_count);
    r.read_u32(leaf_count);
    // A tree is out of bag at most once per sample; node_count is bounded before it is used,
    // and all trees' leaves together fit the shared slot pool.
    ok = ok && r.status() == Status::ok && node_count >= 1 && node_count <= f.pools_.nodes_per_tree &&
         (node_count & 1U) == 1U && leaf_count == node_count / 2U + 1U &&
         leaf_count <= f.pools_.leaf_slots - totals.leaves &&
         counters_valid(k, node_count, stats, c, detail::load_u16(bytes.data() + 4));
    if (!ok) return false;
    totals.leaves += leaf_count;
    if (apply) {  // the validating pass proved every tree's slots fit the pool
      for (std::uint32_t s = 0; s < leaf_count; ++s) f.slot_map_[s] = f.slots_.acquire();
    }
    if (!read_nodes(r, bytes, tree, node_count, leaf_count, f.visit_scratch_, f.slot_map_, c, apply)) return false;
    if (!records_fit(leaf_count, leaf_record_bytes(c), r.remaining())) return false;
    const LeafRules rules{k.age > 0, node_count > 1};
    for (std::uint32_t s = 0; ok && s < leaf_count; ++s) ok = read_leaf(r, tree, apply ? f.slot_map_[s] : 0U, c, rules, apply);
    totals.splits += k.splits;
    totals.splits_refused += k.splits_refused;
    totals.replaced += k.replaced;
    totals.oob_samples += k.oob_samples;
    if (k.oob_samples > totals.max_oob_samples) totals.max_oob_samples = k.oob_samples;
    if (apply) {
      tree.oob_samples = k.oob_samples;
      tree.oob_errors = k.oob_errors;
      tree.splits_refused = k.splits_refused;
      tree.splits = k.splits;
      tree.replaced = k.replaced;
      tree.age = k.age;
      tree.window_oob_samples = k.window_samples;
      tree.window_oob_errors = k.window_errors;
      tree.node_count = node_count;
      tree.leaf_count = leaf_count;
    }
    return ok;
  }

  /// The forest's generator, counters (into `s`) and feature ranges.
  static bool read_forest_state(ByteReader& r, Forest& f, ForestStats& s, bool apply) noexcept {
    bool ok = read_rng(r, f.rng_, apply);
    s = ForestStats{};
    for (std::uint64_t* v : {&s.samples_learned, &s.rejected_non_finite, &s.rejected_bad_label, &s.rejected_bad_size,
                             &s.splits, &s.splits_refused, &s.oob_samples, &s.oob_errors, &s.trees_replaced}) {
      r.read_u64(*v);
      ok = ok && *v <= kMaxPlausibleCount;
    }
    ok = ok && s.oob_errors <= s.oob_samples && s.oob_samples <= s.samples_learned;
    const std::size_t features = f.config_.num_features;
    float minimum[kMaxFeatures];
    for (std::size_t i = 0; i < features; ++i) r.read_f32(minimum[i]);
    for (std::size_t i = 0; i < features; ++i) {
      float maximum = 0.0F;
      r.read_f32(maximum);
      ok = ok && std::isfinite(minimum[i]) && std::isfinite(maximum) && minimum[i] <= maximum;
      if (apply) {
        f.feature_min_[i] = minimum[i];
        f.feature_max_[i] = maximum;
      }
    }
    if (apply) f.stats_ = s;
    return ok;
  }

  static Status decode(Forest& f, ConstByteSpan bytes, bool apply) noexcept {
    ByteReader r(bytes.first(bytes.size() - 4U));
    (void)r.skip(framing_bytes(bytes));
    ForestConfig stored{};
    read_config(r, stored);
    if (stored.validate() != Status::ok) return Status::corrupt_data;
    if (stored != f.config_) return Status::invalid_argument;
    ForestStats stats{};
    bool ok = read_forest_state(r, f, stats, apply);
    if (apply) f.slots_.reset();  // every tree's slots are taken anew
    TreeTotals totals{};
    for (std::size_t t = 0; ok && t < f.config_.num_trees; ++t) {
      ok = read_tree(r, bytes, f, f.trees_[t], stats, totals, apply);
    }
    if (ok && f.config_.replay_capacity_samples != 0) ok = read_replay(r, f, apply);
    if (r.status() != Status::ok || r.remaining() != 0U) return Status::corrupt_data;
    // The forest's counters are the trees' (every split, refusal and replacement is counted
    // in both; a sample is out of bag for the forest when it is for at least one tree).
    ok = ok && stats.splits == totals.splits && stats.splits_refused == totals.splits_refused &&
         stats.trees_replaced == totals.replaced && totals.max_oob_samples <= stats.oob_samples &&
         stats.oob_samples <= totals.oob_samples;
    return ok ? Status::ok : Status::corrupt_data;
  }

  static Status restore(Forest& f, ConstByteSpan bytes, bool verify_checksum) noexcept {
    if (!f.initialized_) return Status::not_initialized;
    const Status framing = check_framing(bytes, verify_checksum);
    if (framing != Status::ok) return framing;
    const Status checked = decode(f, bytes, false);
    if (checked != Status::ok) return checked;
    const Status applied = decode(f, bytes, true);
    f.refresh_scaling();
    return applied;
  }
};

}  // namespace detail

std::size_t Forest::checkpoint_bytes() const noexcept {
  return initialized_ ? detail::CheckpointCodec::size(*this) : 0U;
}

Status Forest::write_checkpoint(ByteSpan out, std::size_t& written) const noexcept {
  return detail::CheckpointCodec::write(*this, out, written);
}

Status Forest::read_checkpoint_config(ConstByteSpan checkpoint, ForestConfig& config) noexcept {
  const Status framing = check_framing(checkpoint, true);
  if (framing != Status::ok) return framing;
  ByteReader r(checkpoint);
  (void)r.skip(framing_bytes(checkpoint));
  ForestConfig stored{};
  read_config(r, stored);
  if (r.status() != Status::ok || stored.validate() != Status::ok) return Status::corrupt_data;
  config = stored;
  return Status::ok;
}

Status Forest::restore_checkpoint(ConstByteSpan checkpoint) noexcept {
  return detail::CheckpointCodec::restore(*this, checkpoint, true);
}

namespace detail {
Status restore_checkpoint_without_checksum(Forest& forest, ConstByteSpan checkpoint) noexcept {
  return CheckpointCodec::restore(forest, checkpoint, false);
}
}  // namespace detail

}  // namespace otl::orf

// Fleet merge (docs/design/orf.md, "Fleet merge").  Two passes over the inputs through one
// scratch forest: the first restores each checkpoint (the decoder validates it) and lists
// its trees as candidates; after the ranking, the second restores the inputs again and
// copies the chosen trees into the merged forest, input by input, tree by tree.
#include "otl/orf/forest_merge.hpp"

#include <algorithm>

#include "tree.hpp"

namespace otl::orf {
namespace {

/// One tree of one input, with what the ranking and the duplicate check need.
struct Candidate {
  std::uint64_t age;
  std::uint64_t evidence_samples;  // n: OOB samples of the tree as it stands
  std::uint64_t evidence_errors;   // m: of those, misclassified by the tree
  // Identity: two trees with the same generator state and counters grew from one history.
  std::uint64_t rng_state;
  std::uint64_t rng_increment;
  std::uint64_t oob_samples;
  std::uint64_t oob_errors;
  std::uint64_t splits;
  std::uint64_t replaced;
  std::uint32_t input;
  std::uint32_t tree;
  std::uint32_t nodes;
  std::uint32_t leaves;
  bool chosen;
  /// The smoothed error over the mean smoothed error of its forest's trees (1 with
  /// MergeRanking::absolute).
  double relative_error;
};

double smoothed_error(const Candidate& c) noexcept {
  return (static_cast<double>(c.evidence_errors) + 1.0) / (static_cast<double>(c.evidence_samples) + 2.0);
}

/// Sets relative_error of one input's candidates (IEEE double: the same on every target).
void relate_to_forest(Candidate* trees, std::uint32_t count, MergeRanking ranking) noexcept {
  double sum = 0.0;
  for (std::uint32_t t = 0; t < count; ++t) sum += smoothed_error(trees[t]);
  const double mean = sum / static_cast<double>(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    trees[t].relative_error = ranking == MergeRanking::absolute ? 1.0 : smoothed_error(trees[t]) / mean;
  }
}

/// a * b as a 128-bit (hi, lo) pair, from 32-bit halves (no __int128 on 32-bit targets).
struct Wide {
  std::uint64_t hi;
  std::uint64_t lo;
};
Wide multiply(std::uint64_t a, std::uint64_t b) noexcept {
  const std::uint64_t a_lo = a & 0xFFFFFFFFU;
  const std::uint64_t a_hi = a >> 32;
  const std::uint64_t b_lo = b & 0xFFFFFFFFU;
  const std::uint64_t b_hi = b >> 32;
  const std::uint64_t low = a_lo * b_lo;
  const std::uint64_t mid1 = a_hi * b_lo;
  const std::uint64_t mid2 = a_lo * b_hi;
  const std::uint64_t carry = ((low >> 32) + (mid1 & 0xFFFFFFFFU) + (mid2 & 0xFFFFFFFFU)) >> 32;
  return Wide{a_hi * b_hi + (mid1 >> 32) + (mid2 >> 32) + carry, a * b};
}
int compare(Wide a, Wide b) noexcept {
  if (a.hi != b.hi) return a.hi < b.hi ? -1 : 1;
  if (a.lo != b.lo) return a.lo < b.lo ? -1 : 1;
  return 0;
}

/// Sign of e(a) - e(b) with e = (m + 1) / (n + 2), compared exactly by cross-multiplying
/// (counts are at most 2^53, checked by the decoder, so nothing wraps).
int compare_error(const Candidate& a, const Candidate& b) noexcept {
  return compare(multiply(a.evidence_errors + 1U, b.evidence_samples + 2U),
                 multiply(b.evidence_errors + 1U, a.evidence_samples + 2U));
}

/// The ranking: old enough before too young, then lower relative error, then lower smoothed
/// OOB error, then older, then input order, then tree order.  A strict total order, so the
/// sort's result is unique.
struct RanksBefore {
  const Candidate* candidates;
  std::uint64_t min_age;
  bool operator()(std::uint32_t ia, std::uint32_t ib) const noexcept {
    const Candidate& a = candidates[ia];
    const Candidate& b = candidates[ib];
    const bool a_old = a.age >= min_age;
    const bool b_old = b.age >= min_age;
    if (a_old != b_old) return a_old;
    if (a.relative_error != b.relative_error) return a.relative_error < b.relative_error;
    const int error = compare_error(a, b);
    if (error != 0) return error < 0;
    if (a.age != b.age) return a.age > b.age;
    if (a.input != b.input) return a.input < b.input;
    return a.tree < b.tree;
  }
};

bool same_tree(const Candidate& a, const Candidate& b) noexcept {
  return a.rng_state == b.rng_state && a.rng_increment == b.rng_increment && a.age == b.age &&
         a.oob_samples == b.oob_samples && a.oob_errors == b.oob_errors && a.splits == b.splits &&
         a.replaced == b.replaced && a.nodes == b.nodes && a.leaves == b.leaves;
}

/// Everything but the seed: the seed only seeds init(), the stored generators carry on.
bool same_learning_parameters(const ForestConfig& a, const ForestConfig& b) noexcept {
  ForestConfig b_with_a_seed = b;
  b_with_a_seed.seed = a.seed;
  return a == b_with_a_seed;
}

ForestConfig target_config(const ForestConfig& base, const MergeOptions& o) noexcept {
  ForestConfig c = base;
  if (o.num_trees != 0) c.num_trees = o.num_trees;
  if (o.memory_budget_bytes != 0) c.memory_budget_bytes = o.memory_budget_bytes;
  return c;
}

/// The configs of all inputs, checked against the first; problem set on failure.
Status read_configs(Span<const ConstByteSpan> inputs, ForestConfig* configs, MergeReport& report) noexcept {
  for (std::uint32_t i = 0; i < inputs.size(); ++i) {
    const Status s = Forest::read_checkpoint_config(inputs[i], configs[i]);
    report.problem_input = i;
    if (s != Status::ok) {
      report.problem = MergeProblem::damaged_checkpoint;
      report.input_status = s;
      return s;
    }
    if (configs[i].num_classes != configs[0].num_classes) report.problem = MergeProblem::classes_differ;
    else if (configs[i].num_features != configs[0].num_features) report.problem = MergeProblem::features_differ;
    else if (!same_learning_parameters(configs[0], configs[i])) report.problem = MergeProblem::config_differs;
    if (report.problem != MergeProblem::none) return Status::invalid_argument;
  }
  report.problem_input = 0;
  return Status::ok;
}

/// Arena bytes for `trees` candidates and the two forests.
std::uint64_t scratch_for(std::size_t trees, const ForestConfig& input, const ForestConfig& target) noexcept {
  return Arena::bytes_for<Candidate>(trees) + Arena::bytes_for<std::uint32_t>(trees) +
         Arena::bytes_for<std::uint32_t>(target.num_trees) +
         Arena::bytes_for<std::uint8_t>(Forest::required_bytes(input)) +
         Arena::bytes_for<std::uint8_t>(Forest::required_bytes(target)) + 2U * alignof(std::max_align_t);
}

}  // namespace

namespace detail {

struct ForestMerger {
  static void list_trees(const Forest& f, std::uint32_t input, Candidate* out) noexcept {
    for (std::uint32_t t = 0; t < f.config_.num_trees; ++t) {
      const Tree& tree = f.trees_[t];
      Candidate& c = out[t];
      c = Candidate{};
      c.age = tree.age;
      // A tree never replaced has all its OOB counts to itself; a regrown one only the
      // window since its last check (the lifetime counts include its predecessors').
      c.evidence_samples = tree.replaced == 0U ? tree.oob_samples : tree.window_oob_samples;
      c.evidence_errors = tree.replaced == 0U ? tree.oob_errors : tree.window_oob_errors;
      c.rng_state = tree.rng.state();
      c.rng_increment = tree.rng.increment();
      c.oob_samples = tree.oob_samples;
      c.oob_errors = tree.oob_errors;
      c.splits = tree.splits;
      c.replaced = tree.replaced;
      c.input = input;
      c.tree = t;
      c.nodes = tree.node_count;
      c.leaves = tree.leaf_count;
    }
  }

  static bool same_ranges(const Forest& a, const Forest& b) noexcept {
    for (std::uint32_t f = 0; f < a.config_.num_features; ++f) {
      if (!(a.feature_min_[f] == b.feature_min_[f]) || !(a.feature_max_[f] == b.feature_max_[f])) return false;
    }
    return true;
  }

  static void copy_leaf(const Tree& from, std::uint32_t from_slot, Tree& to, std::uint32_t to_slot,
                        const ForestConfig& c) noexcept {
    const std::size_t k = c.num_classes;
    const std::size_t n = c.num_random_tests;
    to.leaves[to_slot] = from.leaves[from_slot];
    for (std::size_t i = 0; i < k; ++i) to.label_counts[to_slot * k + i] = from.label_counts[from_slot * k + i];
    for (std::uint32_t i = 0; i < n; ++i) store_leaf_test(to, c, to_slot, i, leaf_test(from, c, from_slot, i));
    const std::size_t per_slot = n * 2U * k;  // test counts: [slot][N][side][K]
    for (std::size_t j = 0; j < per_slot; ++j) to.test_counts[to_slot * per_slot + j] = from.test_counts[from_slot * per_slot + j];
  }

  /// Tree t of `from` replaces tree `position` of `to` (the selection made sure it fits).
  static void copy_tree(const Forest& from, std::uint32_t t, Forest& to, std::uint32_t position) noexcept {
    const Tree& src = from.trees_[t];
    Tree& dst = to.trees_[position];
    for (std::uint32_t i = 0; i < dst.node_count; ++i) {
      if (dst.nodes[i].is_leaf != 0U) (void)dst.slots->release(dst.nodes[i].child);
    }
    dst.rng = src.rng;
    dst.oob_samples = src.oob_samples;
    dst.oob_errors = src.oob_errors;
    dst.splits_refused = src.splits_refused;
    dst.splits = src.splits;
    dst.replaced = src.replaced;
    dst.age = src.age;
    dst.window_oob_samples = src.window_oob_samples;
    dst.window_oob_errors = src.window_oob_errors;
    dst.node_count = src.node_count;
    dst.leaf_count = src.leaf_count;
    for (std::uint32_t i = 0; i < src.node_count; ++i) {
      Node node = src.nodes[i];
      if (node.is_leaf != 0U) {
        const std::uint32_t slot = dst.slots->acquire();
        copy_leaf(src, node.child, dst, slot, to.config_);
        node.child = slot;
      }
      dst.nodes[i] = node;
    }
  }

  /// The base's generator, ranges and counters; the counters the decoder ties to the trees
  /// are recomputed from them (docs/design/orf.md, "Fleet merge").
  static void take_forest_state(const Forest& base, std::uint64_t samples_learned, Forest& merged) noexcept {
    merged.rng_ = base.rng_;
    for (std::uint32_t f = 0; f < base.config_.num_features; ++f) {
      merged.feature_min_[f] = base.feature_min_[f];
      merged.feature_max_[f] = base.feature_max_[f];
    }
    merged.stats_ = base.stats_;
    merged.stats_.samples_learned = samples_learned;
  }

  static void total_counters(Forest& merged) noexcept {
    ForestStats& s = merged.stats_;
    s.splits = 0;
    s.splits_refused = 0;
    s.trees_replaced = 0;
    std::uint64_t oob_sum = 0;
    std::uint64_t oob_max = 0;
    for (std::uint32_t t = 0; t < merged.config_.num_trees; ++t) {
      const Tree& tree = merged.trees_[t];
      s.splits += tree.splits;
      s.splits_refused += tree.splits_refused;
      s.trees_replaced += tree.replaced;
      oob_sum += tree.oob_samples;
      oob_max = tree.oob_samples > oob_max ? tree.oob_samples : oob_max;
    }
    // A sample is out of bag for the forest when it is for at least one tree.
    s.oob_samples = s.oob_samples < oob_max ? oob_max : (s.oob_samples > oob_sum ? oob_sum : s.oob_samples);
    s.oob_errors = s.oob_errors > s.oob_samples ? s.oob_samples : s.oob_errors;
    merged.refresh_scaling();
  }
};

}  // namespace detail

using detail::ForestMerger;

const char* to_string(MergeProblem problem) noexcept {
  switch (problem) {
    case MergeProblem::none: return "none";
    case MergeProblem::no_inputs: return "no_inputs";
    case MergeProblem::too_many_inputs: return "too_many_inputs";
    case MergeProblem::damaged_checkpoint: return "damaged_checkpoint";
    case MergeProblem::classes_differ: return "classes_differ";
    case MergeProblem::features_differ: return "features_differ";
    case MergeProblem::config_differs: return "config_differs";
    case MergeProblem::feature_scaling_differs: return "feature_scaling_differs";
    case MergeProblem::target_invalid: return "target_invalid";
    case MergeProblem::scratch_too_small: return "scratch_too_small";
  }
  return "unknown";
}

std::size_t ForestMerge::scratch_bytes(Span<const ConstByteSpan> inputs, const MergeOptions& options) noexcept {
  if (inputs.empty() || inputs.size() > kMaxMergeInputs) return 0;
  ForestConfig configs[kMaxMergeInputs];
  MergeReport report;
  if (read_configs(inputs, configs, report) != Status::ok) return 0;
  const ForestConfig target = target_config(configs[0], options);
  if (target.validate() != Status::ok) return 0;
  // At most kMaxMergeInputs * kMaxTrees candidates: no overflow in size_t.
  const std::uint64_t bytes = scratch_for(static_cast<std::size_t>(configs[0].num_trees) * inputs.size(), configs[0], target);
  return bytes < SIZE_MAX ? static_cast<std::size_t>(bytes) : 0U;
}

namespace {

/// Restores input i into `forest` (storage from `arena`, reset first).
Status restore_input(Forest& forest, Arena& arena, const ForestConfig& config, ConstByteSpan bytes) noexcept {
  arena.reset();
  const Status s = forest.init(config, arena);
  return s == Status::ok ? forest.restore_checkpoint(bytes) : s;
}

/// True when c duplicates a tree already chosen.  A duplicate has c's age and error, so it
/// sits in the block of equal rank keys at the end of the chosen list (rank order).
bool duplicates_chosen(const Candidate* candidates, const std::uint32_t* chosen, std::uint32_t chosen_count,
                       const Candidate& c) noexcept {
  for (std::uint32_t q = chosen_count; q > 0; --q) {
    const Candidate& d = candidates[chosen[q - 1U]];
    if (d.age != c.age || d.relative_error != c.relative_error || compare_error(d, c) != 0) return false;
    if (same_tree(d, c)) return true;
  }
  return false;
}

/// Marks the chosen candidates in rank order (chosen_list: room for target.num_trees);
/// fills the report's counts.
void choose(Candidate* candidates, const std::uint32_t* order, std::uint32_t count, const ForestConfig& target,
            std::uint64_t min_age, std::uint32_t* chosen_list, MergeReport& report) noexcept {
  const ForestPools pools = Forest::pools(target);
  std::uint64_t slots_left = pools.leaf_slots;
  std::uint32_t chosen = 0;
  for (std::uint32_t r = 0; r < count && chosen < target.num_trees; ++r) {
    Candidate& c = candidates[order[r]];
    const std::uint64_t kept_for_the_rest = target.num_trees - chosen - 1U;  // a root slot each
    if (duplicates_chosen(candidates, chosen_list, chosen, c)) {
      ++report.duplicates;
    } else if (c.nodes > pools.nodes_per_tree) {
      ++report.did_not_fit_nodes;
    } else if (c.leaves > slots_left - kept_for_the_rest) {
      ++report.did_not_fit_slots;
    } else {
      c.chosen = true;
      chosen_list[chosen++] = order[r];
      slots_left -= c.leaves;
      ++report.chosen_from[c.input];
      if (c.age < min_age) ++report.below_age_floor;
    }
  }
  report.chosen = chosen;
  report.fresh = target.num_trees - chosen;
}

}  // namespace

Status ForestMerge::merge(Span<const ConstByteSpan> inputs, const MergeOptions& options, Arena& arena,
                          MergeReport& report) noexcept {
  report = MergeReport{};
  report.inputs = static_cast<std::uint32_t>(inputs.size() < kMaxMergeInputs ? inputs.size() : kMaxMergeInputs);
  if (inputs.empty()) {
    report.problem = MergeProblem::no_inputs;
    return Status::empty_input;
  }
  if (inputs.size() > kMaxMergeInputs) {
    report.problem = MergeProblem::too_many_inputs;
    return Status::capacity_exceeded;
  }
  ForestConfig configs[kMaxMergeInputs];
  const Status read = read_configs(inputs, configs, report);
  if (read != Status::ok) return read;
  const ForestConfig target = target_config(configs[0], options);
  if (target.validate() != Status::ok) {
    report.problem = MergeProblem::target_invalid;
    return Status::invalid_config;
  }
  const std::uint32_t per_input = configs[0].num_trees;
  const std::uint32_t count = per_input * report.inputs;
  report.candidates = count;
  Candidate* candidates = arena.allocate<Candidate>(count);
  std::uint32_t* order = arena.allocate<std::uint32_t>(count);
  std::uint32_t* chosen_list = arena.allocate<std::uint32_t>(target.num_trees);
  const std::size_t input_bytes = Forest::required_bytes(configs[0]);
  const std::size_t merged_bytes = Forest::required_bytes(target);
  void* input_block = arena.allocate_bytes(input_bytes, alignof(std::max_align_t));
  void* merged_block = arena.allocate_bytes(merged_bytes, alignof(std::max_align_t));
  if (candidates == nullptr || order == nullptr || chosen_list == nullptr || input_block == nullptr || merged_block == nullptr) {
    report.problem = MergeProblem::scratch_too_small;
    return Status::capacity_exceeded;
  }
  Arena input_arena(input_block, input_bytes);
  Arena merged_arena(merged_block, merged_bytes);

  // Pass 1: validate every input with the decoder, compare the ranges, list the trees.
  std::uint64_t samples_learned = 0;
  for (std::uint32_t i = 0; i < report.inputs; ++i) {
    report.problem_input = i;
    const Status s = restore_input(input_, input_arena, configs[i], inputs[i]);
    if (s != Status::ok) {
      report.problem = MergeProblem::damaged_checkpoint;
      report.input_status = s;
      return s;
    }
    if (i == 0) {  // keep the base forest's ranges in merged_ for the comparison
      merged_arena.reset();
      if (merged_.init(target, merged_arena) != Status::ok) {
        report.problem = MergeProblem::scratch_too_small;
        return Status::capacity_exceeded;
      }
      ForestMerger::take_forest_state(input_, 0, merged_);
    } else if (!ForestMerger::same_ranges(input_, merged_)) {
      report.problem = MergeProblem::feature_scaling_differs;
      return Status::invalid_argument;
    }
    const std::uint64_t learned = input_.stats().samples_learned;
    samples_learned = learned > samples_learned ? learned : samples_learned;
    ForestMerger::list_trees(input_, i, candidates + static_cast<std::size_t>(i) * per_input);
    relate_to_forest(candidates + static_cast<std::size_t>(i) * per_input, per_input, options.ranking);
  }
  report.problem_input = 0;

  for (std::uint32_t r = 0; r < count; ++r) order[r] = r;
  std::sort(order, order + count, RanksBefore{candidates, options.min_age_samples});
  choose(candidates, order, count, target, options.min_age_samples, chosen_list, report);

  // Pass 2: the base's state, then the chosen trees in input order, tree order.
  merged_arena.reset();
  if (merged_.init(target, merged_arena) != Status::ok) {
    report.problem = MergeProblem::scratch_too_small;
    return Status::capacity_exceeded;
  }
  std::uint32_t position = 0;
  for (std::uint32_t i = 0; i < report.inputs; ++i) {
    if (i != 0 && report.chosen_from[i] == 0) continue;
    const Status s = restore_input(input_, input_arena, configs[i], inputs[i]);
    if (s != Status::ok) {  // the bytes changed between the passes
      report.problem = MergeProblem::damaged_checkpoint;
      report.problem_input = i;
      report.input_status = s;
      return s;
    }
    if (i == 0) ForestMerger::take_forest_state(input_, samples_learned, merged_);
    for (std::uint32_t t = 0; t < per_input; ++t) {
      if (candidates[static_cast<std::size_t>(i) * per_input + t].chosen) ForestMerger::copy_tree(input_, t, merged_, position++);
    }
  }
  ForestMerger::total_counters(merged_);
  return Status::ok;
}

}  // namespace otl::orf

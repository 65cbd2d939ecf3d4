#include "otl/orf/forest.hpp"

#include <cmath>

#include "tree.hpp"

namespace otl::orf {

using detail::Tree;
using detail::TreeContext;

namespace {

constexpr std::uint64_t kMaxLeavesPerTree = (kMaxNodesPerTree + 1U) / 2U;

bool fields_valid(const ForestConfig& c) noexcept {
  return c.num_classes >= 2 && c.num_classes <= kMaxClasses && c.num_features >= 1 && c.num_features <= kMaxFeatures &&
         c.num_trees >= 1 && c.num_trees <= kMaxTrees && c.max_depth <= kMaxDepth && c.num_random_tests >= 1 &&
         c.num_random_tests <= kMaxRandomTests && c.num_projection_features >= 1 &&
         c.num_projection_features <= kMaxProjectionFeatures && c.num_projection_features <= c.num_features &&
         c.counter_threshold >= 1 && !std::isnan(c.min_gain) && c.scaling_warmup_samples >= 1 &&
         c.replacement_max_oob_error >= 0.0F && c.replacement_max_oob_error <= 1.0F &&
         (c.score_formula == ScoreFormula::information_gain || c.score_formula == ScoreFormula::reference) &&
         c.replay_capacity_samples <= kMaxReplaySamples && c.replay_updates_per_sample <= kMaxReplayUpdates &&
         (c.replay_capacity_samples == 0) == (c.replay_updates_per_sample == 0) &&
         (c.feature_scaling == FeatureScaling::per_feature || c.feature_scaling == FeatureScaling::common);
}

/// A tree may hold up to twice its fair share of the shared slots (and at most what the
/// compact model's 15-bit node links address).
std::uint64_t leaves_per_tree(const ForestConfig& c, std::uint64_t slots) noexcept {
  const std::uint64_t fair = (slots + c.num_trees - 1U) / c.num_trees;
  return 2U * fair < kMaxLeavesPerTree ? 2U * fair : kMaxLeavesPerTree;
}

/// The pools of `slots` shared leaf slots (each tree's node pool follows from them).
ForestPools pools_for(const ForestConfig& c, std::uint64_t slots) noexcept {
  return ForestPools{static_cast<std::uint32_t>(slots), static_cast<std::uint32_t>(2U * leaves_per_tree(c, slots) - 1U)};
}

/// count objects from arena (a 64-bit count beyond size_t cannot fit: the request saturates).
/// True when granted, which a counting arena always does.
template <class T>
bool take(Arena& arena, T*& out, std::uint64_t count) noexcept {
  out = arena.allocate<T>(count < SIZE_MAX ? static_cast<std::size_t>(count) : SIZE_MAX);
  return out != nullptr || arena.is_counting();
}

/// Tree stream t never collides with the forest's own stream (Pcg32::kDefaultStream).
std::uint64_t tree_stream(std::size_t t) noexcept { return static_cast<std::uint64_t>(t) + 1U; }
/// The replay buffer's stream: beyond every tree's (t + 1 <= kMaxTrees).
constexpr std::uint64_t kReplayStream = std::uint64_t{1} << 32;

}  // namespace

Status ForestConfig::validate() const noexcept {
  return Forest::pools(*this).leaf_slots != 0 ? Status::ok : Status::invalid_config;
}

bool operator==(const ForestConfig& a, const ForestConfig& b) noexcept {
  return a.num_classes == b.num_classes && a.num_features == b.num_features && a.num_trees == b.num_trees &&
         a.max_depth == b.max_depth && a.num_random_tests == b.num_random_tests &&
         a.num_projection_features == b.num_projection_features && a.counter_threshold == b.counter_threshold &&
         a.num_epochs == b.num_epochs && a.memory_budget_bytes == b.memory_budget_bytes &&
         !(a.min_gain < b.min_gain) && !(b.min_gain < a.min_gain) && a.score_formula == b.score_formula &&
         a.feature_scaling == b.feature_scaling && a.scaling_warmup_samples == b.scaling_warmup_samples &&
         a.replacement_interval_samples == b.replacement_interval_samples &&
         !(a.replacement_max_oob_error < b.replacement_max_oob_error) &&
         !(b.replacement_max_oob_error < a.replacement_max_oob_error) &&
         a.replay_capacity_samples == b.replay_capacity_samples &&
         a.replay_updates_per_sample == b.replay_updates_per_sample && a.seed == b.seed;
}

ForestPools Forest::pools(const ForestConfig& c) noexcept {
  if (!fields_valid(c)) return ForestPools{};
  std::uint64_t lo = c.num_trees;  // every tree needs its root's slot
  std::uint64_t hi = c.num_trees * kMaxLeavesPerTree;
  const std::uint64_t fits_in = c.memory_budget_bytes < SIZE_MAX ? c.memory_budget_bytes : SIZE_MAX;
  if (storage_bytes(c, pools_for(c, lo)) > fits_in) return ForestPools{};
  while (lo < hi) {  // the storage grows with the slot count: the largest that fits
    const std::uint64_t mid = lo + (hi - lo + 1U) / 2U;
    if (storage_bytes(c, pools_for(c, mid)) <= fits_in) {
      lo = mid;
    } else {
      hi = mid - 1U;
    }
  }
  return pools_for(c, lo);
}

std::uint64_t Forest::budget_for_leaf_slots(const ForestConfig& c, std::uint32_t leaf_slots) noexcept {
  if (!fields_valid(c) || leaf_slots < c.num_trees || leaf_slots > c.num_trees * kMaxLeavesPerTree) return 0;
  const std::uint64_t bytes = storage_bytes(c, pools_for(c, leaf_slots));
  return bytes != UINT64_MAX ? bytes : 0U;
}

std::uint64_t Forest::storage_bytes(const ForestConfig& c, const ForestPools& p) noexcept {
  Forest probe;
  Arena counter = Arena::counting();
  (void)probe.take_storage(c, p, counter);
  return counter.used() != SIZE_MAX ? counter.used() : UINT64_MAX;
}

std::size_t Forest::required_bytes(const ForestConfig& c) noexcept {
  Forest probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(c, arena); });
}

bool Forest::take_storage(const ForestConfig& config, const ForestPools& p, Arena& arena) noexcept {
  const std::uint64_t f = config.num_features;
  const std::uint64_t slots = p.leaf_slots;
  const std::uint64_t tests = slots * config.num_random_tests;
  const std::uint64_t projected = tests * config.num_projection_features;
  const bool counting = arena.is_counting();
  bool ok = take(arena, trees_, config.num_trees) && take(arena, feature_min_, f) && take(arena, feature_max_, f) &&
            take(arena, offset_, f) && take(arena, scale_, f) && take(arena, draw_lo_, f) && take(arena, draw_hi_, f) &&
            take(arena, visit_scratch_, p.nodes_per_tree) && take(arena, slot_map_, (p.nodes_per_tree + 1U) / 2U);
  for (std::size_t t = 0; ok && t < config.num_trees; ++t) {
    detail::Node* nodes = nullptr;
    ok = take(arena, nodes, p.nodes_per_tree);
    if (!counting && ok) (::new (static_cast<void*>(trees_ + t)) Tree())->nodes = nodes;
  }
  detail::LeafHead* heads = nullptr;
  std::uint32_t* label_counts = nullptr;
  std::uint16_t* test_features = nullptr;
  float* test_weights = nullptr;
  float* test_thresholds = nullptr;
  std::uint32_t* test_counts = nullptr;
  ok = ok && take(arena, heads, slots) && take(arena, label_counts, slots * config.num_classes) &&
       take(arena, test_features, projected) && take(arena, test_weights, projected) &&
       take(arena, test_thresholds, tests) && take(arena, test_counts, tests * 2U * config.num_classes) &&
       slots_.init(arena, static_cast<std::size_t>(slots)) == Status::ok;
  const std::uint64_t replay = config.replay_capacity_samples;
  replay_rows_ = nullptr;
  replay_labels_ = nullptr;
  if (replay > 0) ok = ok && take(arena, replay_rows_, replay * f) && take(arena, replay_labels_, replay);
  if (!ok || counting) return ok;
  for (std::size_t t = 0; t < config.num_trees; ++t) {  // every tree's leaves live in the shared arrays
    Tree& tree = trees_[t];
    tree.slots = &slots_;
    tree.max_nodes = p.nodes_per_tree;
    tree.leaves = heads;
    tree.label_counts = label_counts;
    tree.test_features = test_features;
    tree.test_weights = test_weights;
    tree.test_thresholds = test_thresholds;
    tree.test_counts = test_counts;
  }
  return true;
}

Status Forest::init(const ForestConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  const ForestPools p = pools(config);
  if (p.leaf_slots == 0) return Status::invalid_config;
  const std::size_t used_before = arena.used();
  if (!take_storage(config, p, arena)) return Status::capacity_exceeded;
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  const std::size_t f = config.num_features;
  config_ = config;
  pools_ = p;
  footprint_ = arena.used() - used_before;
  stats_ = ForestStats{};
  rng_.seed_with(config.seed);
  replay_rng_.seed_with(config.seed, kReplayStream);
  replay_count_ = 0;
  replay_next_ = 0;
  for (std::size_t i = 0; i < f; ++i) {
    feature_min_[i] = 0.0F;
    feature_max_[i] = 0.0F;
  }
  refresh_scaling();
  const TreeContext context{&config_, draw_lo_, draw_hi_};
  for (std::size_t t = 0; t < config.num_trees; ++t) {
    trees_[t].rng.seed_with(config.seed, tree_stream(t));
    detail::plant_root(trees_[t], context);
  }
  initialized_ = true;
  return Status::ok;
}

Status Forest::check_sample(Span<const float> features) const noexcept {
  if (!initialized_) return Status::not_initialized;
  if (features.size() != config_.num_features) return Status::invalid_argument;
  for (float v : features) {
    if (!std::isfinite(v)) return Status::non_finite_input;
  }
  return Status::ok;
}

void Forest::learn_range(const float* x, bool first) noexcept {
  bool changed = first;
  for (std::size_t f = 0; f < config_.num_features; ++f) {
    if (first || x[f] < feature_min_[f]) {
      feature_min_[f] = x[f];
      changed = true;
    }
    if (first || x[f] > feature_max_[f]) {
      feature_max_[f] = x[f];
      changed = true;
    }
  }
  if (changed) refresh_scaling();
}

void Forest::refresh_scaling() noexcept {
  const std::size_t f_count = config_.num_features;
  float lo = feature_min_[0];
  float hi = feature_max_[0];
  for (std::size_t f = 1; f < f_count; ++f) {
    lo = feature_min_[f] < lo ? feature_min_[f] : lo;
    hi = feature_max_[f] > hi ? feature_max_[f] : hi;
  }
  const bool common = config_.feature_scaling == FeatureScaling::common;
  // Once frozen, a feature that never varied during the warm-up keeps its raw units
  // (scale 1) rather than 0, so it still counts if it varies later, under a fixed map.
  const float empty_range_scale = stats_.samples_learned >= config_.scaling_warmup_samples ? 1.0F : 0.0F;
  for (std::size_t f = 0; f < f_count; ++f) {
    const float min = common ? lo : feature_min_[f];
    const float max = common ? hi : feature_max_[f];
    offset_[f] = min;
    scale_[f] = max > min ? 1.0F / (max - min) : empty_range_scale;
    // Before any sample, and per feature always, tests see [0, 1]; the common map puts each
    // feature's range at its own place inside [0, 1].
    const bool known = common && stats_.samples_learned > 0 && hi > lo;
    draw_lo_[f] = known ? (feature_min_[f] - min) * scale_[f] : 0.0F;
    draw_hi_[f] = known ? (feature_max_[f] - min) * scale_[f] : 1.0F;
  }
}

void Forest::scale(const float* x, float* scaled) const noexcept {
  for (std::size_t f = 0; f < config_.num_features; ++f) scaled[f] = (x[f] - offset_[f]) * scale_[f];
}

void Forest::account_oob(const float* oob_votes, std::uint32_t label) noexcept {
  ++stats_.oob_samples;
  if (detail::first_argmax(oob_votes, config_.num_classes) != label) ++stats_.oob_errors;
}

Status Forest::update(Span<const float> features, std::uint32_t label) noexcept {
  const Status sample_status = check_sample(features);
  if (sample_status == Status::not_initialized) return sample_status;
  if (sample_status == Status::invalid_argument) ++stats_.rejected_bad_size;
  if (sample_status == Status::non_finite_input) ++stats_.rejected_non_finite;
  if (sample_status != Status::ok) return sample_status;
  if (label >= config_.num_classes) {
    ++stats_.rejected_bad_label;
    return Status::invalid_argument;
  }
  const bool first = stats_.samples_learned == 0;
  ++stats_.samples_learned;
  // The ranges (and so the scaling) are learned during the warm-up only, then frozen: no
  // later extreme moves an existing split's raw-space boundary.
  if (stats_.samples_learned <= config_.scaling_warmup_samples) learn_range(features.data(), first);
  if (stats_.samples_learned == config_.scaling_warmup_samples) refresh_scaling();
  float scaled[kMaxFeatures];
  scale(features.data(), scaled);
  learn_scaled(scaled, label, rng_, true);
  if (config_.replay_capacity_samples != 0) keep_and_replay(features.data(), label);
  return Status::ok;
}

void Forest::keep_and_replay(const float* x, std::uint32_t label) noexcept {
  const std::size_t f_count = config_.num_features;
  float* row = replay_rows_ + static_cast<std::size_t>(replay_next_) * f_count;
  for (std::size_t f = 0; f < f_count; ++f) row[f] = x[f];
  replay_labels_[replay_next_] = static_cast<std::uint8_t>(label);
  replay_next_ = replay_next_ + 1U == config_.replay_capacity_samples ? 0U : replay_next_ + 1U;
  if (replay_count_ < config_.replay_capacity_samples) ++replay_count_;
  float scaled[kMaxFeatures];
  for (std::uint32_t r = 0; r < config_.replay_updates_per_sample; ++r) {
    const std::uint32_t pick = replay_rng_.uniform_u32(replay_count_);
    scale(replay_rows_ + static_cast<std::size_t>(pick) * f_count, scaled);
    learn_scaled(scaled, replay_labels_[pick], replay_rng_, false);
    ++stats_.replays;
  }
}

void Forest::learn_scaled(const float* scaled, std::uint32_t label, Pcg32& draws, bool fresh) noexcept {
  const TreeContext context{&config_, draw_lo_, draw_hi_};
  float oob_votes[kMaxClasses] = {};
  bool any_oob = false;
  const bool windowed = config_.replacement_interval_samples != 0;
  // Trees in chunks: the chunk's Poisson draws (in tree order, the forest stream's only
  // use here), then its leaves found in lockstep batches, then the visits.
  constexpr std::size_t kChunk = 4 * detail::kLeafBatch;
  for (std::size_t start = 0; start < config_.num_trees; start += kChunk) {
    const std::size_t count = config_.num_trees - start < kChunk ? config_.num_trees - start : kChunk;
    std::uint32_t visits[kChunk];
    std::uint32_t leaves[kChunk];
    for (std::size_t i = 0; i < count; ++i) visits[i] = draws.poisson(1.0);
    for (std::size_t i = 0; i < count; i += detail::kLeafBatch) {
      const std::size_t batch = count - i < detail::kLeafBatch ? count - i : detail::kLeafBatch;
      detail::find_leaves(trees_ + start + i, batch, config_.num_projection_features, scaled, leaves + i);
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (visits[i] != 0) detail::prefetch_leaf(trees_[start + i], config_, leaves[i]);
    }
    for (std::size_t i = 0; i < count; ++i) {
      Tree& tree = trees_[start + i];
      if (visits[i] == 0 && fresh) {
        detail::add_leaf_vote(tree, leaves[i], config_.num_classes, oob_votes);
        const bool wrong = detail::leaf_label(tree, leaves[i], config_.num_classes) != label;
        ++tree.oob_samples;
        if (wrong) ++tree.oob_errors;
        if (windowed) {
          ++tree.window_oob_samples;
          if (wrong) ++tree.window_oob_errors;
        }
        any_oob = true;
      }
      for (std::uint32_t v = 0; v < visits[i]; ++v) {  // repeat visits walk on from the leaf reached
        const detail::UpdateOutcome outcome = detail::update_tree(tree, context, scaled, label, leaves[i]);
        if (outcome == detail::UpdateOutcome::split) ++stats_.splits;
        if (outcome == detail::UpdateOutcome::refused_pool_full) ++stats_.splits_refused;  // learned all the same
      }
      if (fresh) age_and_replace(tree);
    }
  }
  if (any_oob) account_oob(oob_votes, label);  // skipped when no tree is out of bag (Q20)
}

void Forest::age_and_replace(Tree& tree) noexcept {
  ++tree.age;
  const std::uint32_t interval = config_.replacement_interval_samples;
  if (interval == 0 || tree.age % interval != 0U) return;
  // Temporal knowledge weighting: the tree's OOB error over the interval just ended.
  const bool worse = tree.window_oob_samples > 0 &&
                     static_cast<double>(tree.window_oob_errors) >
                         static_cast<double>(config_.replacement_max_oob_error) * tree.window_oob_samples;
  tree.window_oob_samples = 0;
  tree.window_oob_errors = 0;
  if (!worse) return;
  const TreeContext context{&config_, draw_lo_, draw_hi_};
  detail::replant(tree, context);
  tree.age = 0;
  ++tree.replaced;
  ++stats_.trees_replaced;
}

Status Forest::train(Span<const float> rows, Span<const std::uint32_t> labels, Span<std::uint32_t> order_scratch,
                     std::uint32_t epochs) noexcept {
  if (!initialized_) return Status::not_initialized;
  const std::size_t n = labels.size();
  if (rows.size() != n * config_.num_features || order_scratch.size() < n) return Status::invalid_argument;
  if (n == 0) return Status::empty_input;
  Status result = Status::ok;
  for (std::uint32_t e = 0; e < epochs; ++e) {
    for (std::size_t i = 0; i < n; ++i) order_scratch[i] = static_cast<std::uint32_t>(i);
    for (std::size_t i = n - 1; i > 0; --i) {  // Fisher-Yates
      const std::size_t j = rng_.uniform_u32(static_cast<std::uint32_t>(i + 1));
      const std::uint32_t tmp = order_scratch[i];
      order_scratch[i] = order_scratch[j];
      order_scratch[j] = tmp;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = order_scratch[i];
      const Status s = update(rows.subspan(row * config_.num_features, config_.num_features), labels[row]);
      if (s != Status::ok) result = s;
    }
  }
  return result;
}

Status Forest::predict(Span<const float> features, Span<float> distribution, std::uint32_t& label) const noexcept {
  const Status s = check_sample(features);
  if (s != Status::ok) return s;
  if (distribution.size() < config_.num_classes) return Status::invalid_argument;
  float scaled[kMaxFeatures];
  scale(features.data(), scaled);
  float votes[kMaxClasses] = {};
  for (std::size_t t = 0; t < config_.num_trees; t += detail::kLeafBatch) {
    const std::size_t count = config_.num_trees - t < detail::kLeafBatch ? config_.num_trees - t : detail::kLeafBatch;
    std::uint32_t leaves[detail::kLeafBatch];
    detail::find_leaves(trees_ + t, count, config_.num_projection_features, scaled, leaves);
    for (std::size_t g = 0; g < count; ++g) detail::add_leaf_vote(trees_[t + g], leaves[g], config_.num_classes, votes);
  }
  const float trees = static_cast<float>(config_.num_trees);
  for (std::size_t k = 0; k < config_.num_classes; ++k) distribution[k] = votes[k] / trees;
  label = detail::first_argmax(votes, config_.num_classes);
  return Status::ok;
}

TreeInfo Forest::tree_info(std::size_t t) const noexcept {
  if (!initialized_ || t >= config_.num_trees) return TreeInfo{};
  const Tree& tree = trees_[t];
  return TreeInfo{tree.node_count, tree.leaf_count, detail::tree_depth(tree), tree.oob_samples, tree.oob_errors,
                  tree.splits_refused, tree.replaced, tree.age};
}

float Forest::feature_min(std::size_t f) const noexcept {
  return initialized_ && f < config_.num_features ? feature_min_[f] : 0.0F;
}
float Forest::feature_max(std::size_t f) const noexcept {
  return initialized_ && f < config_.num_features ? feature_max_[f] : 0.0F;
}

}  // namespace otl::orf

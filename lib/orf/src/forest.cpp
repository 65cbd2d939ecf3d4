#include "otl/orf/forest.hpp"

#include <cmath>

#include "tree.hpp"

namespace otl::orf {

using detail::Tree;
using detail::TreeContext;

Status ForestConfig::validate() const noexcept {
  const bool ok = num_classes >= 2 && num_classes <= kMaxClasses && num_features >= 1 &&
                  num_features <= kMaxFeatures && num_trees >= 1 && num_trees <= kMaxTrees &&
                  max_depth <= kMaxDepth && num_random_tests >= 1 && num_random_tests <= kMaxRandomTests &&
                  num_projection_features >= 1 && num_projection_features <= kMaxProjectionFeatures &&
                  num_projection_features <= num_features && counter_threshold >= 1 && max_nodes_per_tree >= 1 &&
                  max_nodes_per_tree <= kMaxNodesPerTree && !std::isnan(min_gain) &&
                  (score_formula == ScoreFormula::information_gain || score_formula == ScoreFormula::reference) &&
                  (feature_scaling == FeatureScaling::per_feature || feature_scaling == FeatureScaling::common);
  return ok ? Status::ok : Status::invalid_config;
}

bool operator==(const ForestConfig& a, const ForestConfig& b) noexcept {
  return a.num_classes == b.num_classes && a.num_features == b.num_features && a.num_trees == b.num_trees &&
         a.max_depth == b.max_depth && a.num_random_tests == b.num_random_tests &&
         a.num_projection_features == b.num_projection_features && a.counter_threshold == b.counter_threshold &&
         a.num_epochs == b.num_epochs && a.max_nodes_per_tree == b.max_nodes_per_tree &&
         !(a.min_gain < b.min_gain) && !(b.min_gain < a.min_gain) && a.score_formula == b.score_formula &&
         a.feature_scaling == b.feature_scaling && a.seed == b.seed;
}

namespace {

struct TreeSizes {
  std::size_t nodes;
  std::size_t leaves;
  std::size_t label_counts;
  std::size_t tests;
  std::size_t projected;  ///< tests x P: features and weights
  std::size_t test_counts;
};

TreeSizes tree_sizes(const ForestConfig& c) noexcept {
  const std::size_t leaves = detail::leaf_capacity(c);
  return TreeSizes{c.max_nodes_per_tree, leaves, leaves * c.num_classes, leaves * c.num_random_tests,
                   leaves * c.num_random_tests * c.num_projection_features,
                   leaves * c.num_random_tests * 2U * c.num_classes};
}

template <class T>
bool take(Arena& arena, T*& out, std::size_t count) noexcept {
  out = arena.allocate<T>(count);
  return out != nullptr;
}

/// Tree stream t never collides with the forest's own stream (Pcg32::kDefaultStream).
std::uint64_t tree_stream(std::size_t t) noexcept { return static_cast<std::uint64_t>(t) + 1U; }

}  // namespace

std::size_t Forest::required_bytes(const ForestConfig& c) noexcept {
  if (c.validate() != Status::ok) return 0;
  const TreeSizes s = tree_sizes(c);
  const std::size_t per_tree = Arena::bytes_for<detail::Node>(s.nodes) + Arena::bytes_for<detail::LeafHead>(s.leaves) +
                               Arena::bytes_for<std::uint32_t>(s.label_counts) +
                               Arena::bytes_for<std::uint16_t>(s.projected) +
                               Arena::bytes_for<float>(s.projected) + Arena::bytes_for<float>(s.tests) +
                               Arena::bytes_for<std::uint32_t>(s.test_counts);
  return Arena::bytes_for<Tree>(c.num_trees) + c.num_trees * per_tree + 6U * Arena::bytes_for<float>(c.num_features) +
         Arena::bytes_for<std::uint8_t>(c.max_nodes_per_tree);
}

Status Forest::init(const ForestConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  const std::size_t used_before = arena.used();
  const std::size_t f = config.num_features;
  bool ok = take(arena, trees_, config.num_trees) && take(arena, feature_min_, f) && take(arena, feature_max_, f) &&
            take(arena, offset_, f) && take(arena, scale_, f) && take(arena, draw_lo_, f) && take(arena, draw_hi_, f) &&
            take(arena, visit_scratch_, config.max_nodes_per_tree);
  const TreeSizes s = tree_sizes(config);
  for (std::size_t t = 0; ok && t < config.num_trees; ++t) {
    Tree* tree = ::new (static_cast<void*>(trees_ + t)) Tree();
    ok = take(arena, tree->nodes, s.nodes) && take(arena, tree->leaves, s.leaves) &&
         take(arena, tree->label_counts, s.label_counts) && take(arena, tree->test_features, s.projected) &&
         take(arena, tree->test_weights, s.projected) && take(arena, tree->test_thresholds, s.tests) &&
         take(arena, tree->test_counts, s.test_counts);
  }
  if (!ok) return Status::capacity_exceeded;
  config_ = config;
  footprint_ = arena.used() - used_before;
  stats_ = ForestStats{};
  rng_.seed_with(config.seed);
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
  for (std::size_t f = 0; f < f_count; ++f) {
    const float min = common ? lo : feature_min_[f];
    const float max = common ? hi : feature_max_[f];
    offset_[f] = min;
    scale_[f] = max > min ? 1.0F / (max - min) : 0.0F;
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
  learn_range(features.data(), first);
  float scaled[kMaxFeatures];
  scale(features.data(), scaled);

  const TreeContext context{&config_, draw_lo_, draw_hi_};
  float oob_votes[kMaxClasses] = {};
  bool any_oob = false;
  bool refused = false;
  // Trees in chunks: the chunk's Poisson draws (in tree order, the forest stream's only
  // use here), then its leaves found in lockstep batches, then the visits.
  constexpr std::size_t kChunk = 4 * detail::kLeafBatch;
  for (std::size_t start = 0; start < config_.num_trees; start += kChunk) {
    const std::size_t count = config_.num_trees - start < kChunk ? config_.num_trees - start : kChunk;
    std::uint32_t visits[kChunk];
    std::uint32_t leaves[kChunk];
    for (std::size_t i = 0; i < count; ++i) visits[i] = rng_.poisson(1.0);
    for (std::size_t i = 0; i < count; i += detail::kLeafBatch) {
      const std::size_t batch = count - i < detail::kLeafBatch ? count - i : detail::kLeafBatch;
      detail::find_leaves(trees_ + start + i, batch, config_.num_projection_features, scaled, leaves + i);
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (visits[i] != 0) detail::prefetch_leaf(trees_[start + i], config_, leaves[i]);
    }
    for (std::size_t i = 0; i < count; ++i) {
      Tree& tree = trees_[start + i];
      if (visits[i] == 0) {
        detail::add_leaf_vote(tree, leaves[i], config_.num_classes, oob_votes);
        ++tree.oob_samples;
        if (detail::leaf_label(tree, leaves[i], config_.num_classes) != label) ++tree.oob_errors;
        any_oob = true;
      }
      for (std::uint32_t v = 0; v < visits[i]; ++v) {  // repeat visits walk on from the leaf reached
        const detail::UpdateOutcome outcome = detail::update_tree(tree, context, scaled, label, leaves[i]);
        if (outcome == detail::UpdateOutcome::split) ++stats_.splits;
        if (outcome == detail::UpdateOutcome::refused_pool_full) {
          ++stats_.splits_refused_pool_full;
          refused = true;
        }
      }
    }
  }
  if (any_oob) account_oob(oob_votes, label);  // skipped when no tree is out of bag (Q20)
  return refused ? Status::capacity_exceeded : Status::ok;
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
                  tree.splits_refused_pool_full};
}

float Forest::feature_min(std::size_t f) const noexcept {
  return initialized_ && f < config_.num_features ? feature_min_[f] : 0.0F;
}
float Forest::feature_max(std::size_t f) const noexcept {
  return initialized_ && f < config_.num_features ? feature_max_[f] : 0.0F;
}

}  // namespace otl::orf

#pragma once
// Configuration of the Online Random Forest (Saffari et al. 2009 as used by Yang et al.
// 2021; docs/design/orf.md).  Defaults are the paper's / the released EOTL config.

#include <cstddef>
#include <cstdint>

#include "otl/core/status.hpp"

namespace otl::orf {

/// How a leaf ranks its random tests.
enum class ScoreFormula : std::uint8_t {
  /// Information gain H0 - H1 in bits (default).
  information_gain = 0,
  /// The released code's score 2(H0 - H1) / (H0 * Hs + 1e-10) whose split entropy Hs
  /// keeps only the true-side term (Q17 of docs/design/reference-code.md).
  reference = 1,
};

/// What the random tests see.
enum class FeatureScaling : std::uint8_t {
  /// Each feature mapped to [0, 1] by its own running min/max (default: point counts and
  /// metres get the same say in a projection).
  per_feature = 0,
  /// Every feature mapped by one affine map from the running min/max over all features:
  /// relative scales stay as in the raw data (what the released code's raw tests see).
  common = 1,
};

struct ForestConfig {
  /// K, number of classes (labels 0..K-1); car, pedestrian, cyclist.
  std::uint32_t num_classes = 3;
  /// F, feature dimension (the paper's descriptor: 61).
  std::uint32_t num_features = 61;
  /// T, number of trees.
  std::uint32_t num_trees = 100;
  /// Nodes at this depth never split (root depth 0).
  std::uint32_t max_depth = 50;
  /// N, random tests per leaf.
  std::uint32_t num_random_tests = 30;
  /// Distinct features combined by one test.
  std::uint32_t num_projection_features = 2;
  /// A leaf may split once it has been visited this many times (Poisson repeats count).
  std::uint32_t counter_threshold = 50;
  /// Epochs of Forest::train() over a batch (update() is always one pass).
  std::uint32_t num_epochs = 20;
  /// Arena bytes the forest may take (Forest::required_bytes() <= this).  The pools are
  /// derived from it (docs/design/orf.md, "Memory"): one forest-wide pool of leaf slots (a
  /// growing leaf's statistics and random tests) and per tree a node pool for up to twice
  /// its fair share of the slots.  32 MiB keeps the capacity of the former fixed pools
  /// (511 nodes per tree at T = 100).  A full pool refuses splits (counted), never learning.
  std::uint64_t memory_budget_bytes = std::uint64_t{32} << 20;
  /// A split needs best score > min_gain (the paper's beta, in bits of information gain):
  /// 0 = a split must separate something (a test with an empty side scores exactly 0).
  float min_gain = 0.0F;
  ScoreFormula score_formula = ScoreFormula::information_gain;
  FeatureScaling feature_scaling = FeatureScaling::per_feature;
  /// Feature scaling is learned from the first this-many accepted samples and then frozen,
  /// so no later extreme moves an existing split or pending test (docs/design/orf.md).
  std::uint32_t scaling_warmup_samples = 50;
  /// Tree replacement (Saffari et al. 2009, temporal knowledge weighting): every
  /// replacement_interval_samples samples of a tree's age its out-of-bag error over that
  /// interval is compared with replacement_max_oob_error; a worse tree is discarded and
  /// regrown in place (its slots and nodes return to the pools).  0 = never replace.
  std::uint32_t replacement_interval_samples = 1000;
  /// Largest OOB error rate (0..1) a tree may have over an interval and be kept.
  float replacement_max_oob_error = 0.5F;
  /// Replay buffer (issue 15 item 8; docs/design/orf.md, "Replay buffer"): the last
  /// replay_capacity_samples learned samples are kept on board (raw features + label, taken
  /// from the memory budget), and after each new sample update() learns
  /// replay_updates_per_sample of them again, drawn uniformly from the buffer with a seeded
  /// stream of their own: the paper's repeated training of each batch, spread evenly over the
  /// stream.  0 and 0 = off (default: a pure online pass, 1 + R times cheaper per sample).
  std::uint32_t replay_capacity_samples = 0;
  std::uint32_t replay_updates_per_sample = 0;
  /// Seed of every random choice (bagging, shuffles, tests).
  std::uint64_t seed = 2021;

  /// invalid_config when a field is out of range (see orf_limits.hpp for the caps).
  Status validate() const noexcept;
};

bool operator==(const ForestConfig& a, const ForestConfig& b) noexcept;
inline bool operator!=(const ForestConfig& a, const ForestConfig& b) noexcept { return !(a == b); }

}  // namespace otl::orf

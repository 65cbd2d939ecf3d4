#pragma once
// Configuration of the Online Random Forest (Saffari et al. 2009 as used by Yang et al.
// 2021; algorithms.md §10).  Defaults are the paper's / the released EOTL config.

#include <cstdint>
#include <limits>

#include "otl/core/status.hpp"

namespace otl::orf {

/// How a leaf ranks its random tests.
enum class ScoreFormula : std::uint8_t {
  /// Information gain H0 - H1 in bits (default).
  information_gain = 0,
  /// The released code's score 2(H0 - H1) / (H0 * Hs + 1e-10) whose split entropy Hs
  /// keeps only the true-side term (algorithms.md §10.4, quirk Q17).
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
  /// Node pool per tree (leaves + split nodes); a full pool stops splitting, counted.
  std::uint32_t max_nodes_per_tree = 511;
  /// A split needs best score > min_gain (the paper's beta); -inf = off, as in the code.
  float min_gain = -std::numeric_limits<float>::infinity();
  ScoreFormula score_formula = ScoreFormula::information_gain;
  FeatureScaling feature_scaling = FeatureScaling::per_feature;
  /// Seed of every random choice (bagging, shuffles, tests).
  std::uint64_t seed = 2021;

  /// invalid_config when a field is out of range (see orf_limits.hpp for the caps).
  Status validate() const noexcept;
};

bool operator==(const ForestConfig& a, const ForestConfig& b) noexcept;
inline bool operator!=(const ForestConfig& a, const ForestConfig& b) noexcept { return !(a == b); }

}  // namespace otl::orf

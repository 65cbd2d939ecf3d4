#pragma once
// Split quality of a random test from its per-side class counts (docs/design/orf.md, Split rule).
// Logarithms come from otl::det_log (bit-identical on every platform), so which test wins
// a split never depends on the C library.

#include <cstdint>

#include "otl/orf/forest_config.hpp"
#include "otl/orf/orf_limits.hpp"

namespace otl::orf::detail {

constexpr std::uint32_t kMaxClassesForScore = static_cast<std::uint32_t>(kMaxClasses);

/// Entropy in bits of the class counts[0..num_classes); 0 for an empty set.
double entropy_bits(const std::uint32_t* counts, std::uint32_t num_classes) noexcept;

/// Score of a test whose left (false) side saw left[k] and right (true) side right[k]
/// samples of class k.  information_gain: H0 - H1; reference: the released code's
/// 2 (H0 - H1) / (H0 Hs + 1e-10) with Hs = -(t/n) log2(t/n) only.  0 when a side is empty.
double split_score(ScoreFormula formula, const std::uint32_t* left, const std::uint32_t* right,
                   std::uint32_t num_classes) noexcept;

/// H0 of the last class counts scored, so the tests of one leaf (which all see the leaf's
/// same counts) compute it once; recomputed whenever the counts differ.
struct ParentEntropy {
  std::uint32_t counts[kMaxClassesForScore] = {};
  double bits = 0.0;
  bool valid = false;
};
/// split_score() reusing (and updating) a cached H0.
double split_score(ScoreFormula formula, const std::uint32_t* left, const std::uint32_t* right,
                   std::uint32_t num_classes, ParentEntropy& parent) noexcept;

}  // namespace otl::orf::detail

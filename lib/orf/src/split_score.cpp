#include "split_score.hpp"

#include "otl/core/det_math.hpp"

namespace otl::orf::detail {
namespace {

constexpr double kInvLn2 = 1.44269504088896338700e+00;

double log2_det(double x) noexcept { return det_log(x) * kInvLn2; }

/// -p log2 p, 0 for p = 0.
double plogp(double p) noexcept { return p > 0.0 ? -p * log2_det(p) : 0.0; }

std::uint64_t total(const std::uint32_t* counts, std::uint32_t num_classes) noexcept {
  std::uint64_t n = 0;
  for (std::uint32_t k = 0; k < num_classes; ++k) n += counts[k];
  return n;
}

}  // namespace

double entropy_bits(const std::uint32_t* counts, std::uint32_t num_classes) noexcept {
  const std::uint64_t n = total(counts, num_classes);
  if (n == 0) return 0.0;
  double h = 0.0;
  for (std::uint32_t k = 0; k < num_classes; ++k) h += plogp(static_cast<double>(counts[k]) / static_cast<double>(n));
  return h;
}

double split_score(ScoreFormula formula, const std::uint32_t* left, const std::uint32_t* right,
                   std::uint32_t num_classes) noexcept {
  ParentEntropy parent;
  return split_score(formula, left, right, num_classes, parent);
}

double split_score(ScoreFormula formula, const std::uint32_t* left, const std::uint32_t* right,
                   std::uint32_t num_classes, ParentEntropy& parent) noexcept {
  const std::uint64_t f = total(left, num_classes);
  const std::uint64_t t = total(right, num_classes);
  const std::uint64_t n = f + t;
  if (f == 0 || t == 0) return 0.0;  // a test that separates nothing gains nothing (exactly, not by rounding)
  bool same = parent.valid;
  for (std::uint32_t k = 0; k < num_classes; ++k) {
    const std::uint32_t both = left[k] + right[k];
    same = same && parent.counts[k] == both;
    parent.counts[k] = both;
  }
  if (!same) {
    parent.bits = entropy_bits(parent.counts, num_classes);
    parent.valid = true;
  }
  const double dn = static_cast<double>(n);
  const double h0 = parent.bits;
  const double h1 = (static_cast<double>(t) * entropy_bits(right, num_classes) +
                     static_cast<double>(f) * entropy_bits(left, num_classes)) / dn;
  const double gain = h0 - h1;
  if (formula == ScoreFormula::information_gain) return gain;
  const double split_entropy = plogp(static_cast<double>(t) / dn);  // the false-side term is missing (Q17)
  return 2.0 * gain / (h0 * split_entropy + 1e-10);
}

}  // namespace otl::orf::detail

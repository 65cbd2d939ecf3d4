#pragma once
// Deterministic elementary functions: the same bits on every platform, because they use
// only IEEE-754 + - * / (correctly rounded) with -ffp-contract=off.  The C library's
// exp/log differ in the last bit between glibc versions and picolibc; anything that feeds
// a seeded random sequence or a replayed decision uses these instead.  Accuracy: a few
// ulp in double over the documented ranges, which is far more than the callers need.

namespace otl {

/// e^x for x in [-700, 700]; 0 below, +inf above.
double det_exp(double x) noexcept;
/// Natural logarithm for finite x > 0; -inf for 0, NaN for negative or NaN input.
double det_log(double x) noexcept;

}  // namespace otl

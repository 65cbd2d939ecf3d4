#pragma once
// Deterministic elementary functions: the same bits on every platform, because they use
// only IEEE-754 + - * / (correctly rounded) with -ffp-contract=off.  The C library's
// exp/log differ in the last bit between glibc versions and picolibc, its atan2f between
// x86-64 and aarch64 (and atan2 on armhf); anything that feeds a seeded random sequence, a
// replayed decision or a digest compared across targets uses these instead.  Accuracy: a few
// ulp in double over the documented ranges, which is far more than the callers need.

namespace otl {

/// e^x for x in [-700, 700]; 0 below, +inf above.
double det_exp(double x) noexcept;
/// Natural logarithm for finite x > 0; -inf for 0, NaN for negative or NaN input.
double det_log(double x) noexcept;
/// sin x and cos x, a few ulp for |x| < 1e5; NaN for non-finite x.
double det_sin(double x) noexcept;
double det_cos(double x) noexcept;
/// atan x in (-pi/2, pi/2).
double det_atan(double x) noexcept;
/// atan2(y, x) in (-pi, pi]; 0 for (0, 0) of either sign (libm would give +-0 or +-pi).
double det_atan2(double y, double x) noexcept;
/// det_atan2 rounded to float, for the float geometry of boxes (cluster yaw).
float det_atan2f(float y, float x) noexcept;

}  // namespace otl

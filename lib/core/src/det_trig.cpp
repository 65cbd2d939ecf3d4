#include "otl/core/det_math.hpp"

#include <cmath>

// Deterministic trigonometry (det_math.hpp): Cody-Waite reduction and Taylor kernels, only
// IEEE + - * / and floor, so every target gives the same bits.
namespace otl {
namespace {

constexpr double kPi = 3.14159265358979323846;

// pi/2 split for Cody-Waite reduction: k * kPio2Hi is exact for |k| < 2^20.
constexpr double kPio2Hi = 1.57079632673412561417e+00;
constexpr double kPio2Lo = 6.07710050650619224932e-11;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;

/// sin(r) for |r| <= pi/4: Taylor series to r^23 (truncation < 1e-22).
double sin_kernel(double r) noexcept {
  const double r2 = r * r;
  double sum = 1.0;
  for (int n = 23; n >= 3; n -= 2) sum = 1.0 - sum * r2 / static_cast<double>(n * (n - 1));
  return r * sum;
}

/// cos(r) for |r| <= pi/4: Taylor series to r^24.
double cos_kernel(double r) noexcept {
  const double r2 = r * r;
  double sum = 1.0;
  for (int n = 24; n >= 2; n -= 2) sum = 1.0 - sum * r2 / static_cast<double>(n * (n - 1));
  return sum;
}

/// Quadrant k (x = k pi/2 + r) and the remainder r.
int reduce(double x, double& r) noexcept {
  const double k = std::floor(x * kTwoOverPi + 0.5);
  r = (x - k * kPio2Hi) - k * kPio2Lo;
  const long long q = static_cast<long long>(k);
  return static_cast<int>(((q % 4) + 4) % 4);
}

}  // namespace

double det_sin(double x) noexcept {
  if (!std::isfinite(x)) return x - x;
  double r = 0.0;
  switch (reduce(x, r)) {
    case 0: return sin_kernel(r);
    case 1: return cos_kernel(r);
    case 2: return -sin_kernel(r);
    default: return -cos_kernel(r);
  }
}

double det_cos(double x) noexcept {
  if (!std::isfinite(x)) return x - x;
  double r = 0.0;
  switch (reduce(x, r)) {
    case 0: return cos_kernel(r);
    case 1: return -sin_kernel(r);
    case 2: return -cos_kernel(r);
    default: return sin_kernel(r);
  }
}

double det_atan(double x) noexcept {
  if (std::isnan(x)) return x;
  const bool negative = x < 0.0;
  double a = negative ? -x : x;
  double offset = 0.0;
  if (a > 1.0) {  // atan a = pi/2 - atan(1/a)
    a = 1.0 / a;
    offset = kPi / 2.0;
  }
  double shift = 0.0;
  constexpr double kTanPi12 = 0.26794919243112270647;
  constexpr double kInvSqrt3 = 0.57735026918962576451;
  if (a > kTanPi12) {  // atan a = pi/6 + atan((a - 1/sqrt3) / (1 + a/sqrt3))
    a = (a - kInvSqrt3) / (1.0 + a * kInvSqrt3);
    shift = kPi / 6.0;
  }
  // |a| <= tan(pi/12): the alternating series converges below 1e-19 by the a^41 term.
  const double a2 = a * a;
  double series = 0.0;
  for (int n = 41; n >= 3; n -= 2) series = (1.0 / static_cast<double>(n) - series) * a2;
  double result = shift + a * (1.0 - series);
  if (offset != 0.0) result = offset - result;
  return negative ? -result : result;
}

double det_atan2(double y, double x) noexcept {
  if (std::isnan(x) || std::isnan(y)) return x + y;
  if (x == 0.0) {
    if (y > 0.0) return kPi / 2.0;
    if (y < 0.0) return -kPi / 2.0;
    return 0.0;
  }
  const double base = det_atan(y / x);
  if (x > 0.0) return base;
  return y >= 0.0 ? base + kPi : base - kPi;
}

float det_atan2f(float y, float x) noexcept {
  return static_cast<float>(det_atan2(static_cast<double>(y), static_cast<double>(x)));
}

}  // namespace otl

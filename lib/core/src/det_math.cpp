#include "otl/core/det_math.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace otl {
namespace {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11 (Cody-Waite reduction).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;

/// 2^k for k in [-1022, 1023], built from its bit pattern (exact).
double pow2(int k) noexcept {
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double out = 0.0;
  std::memcpy(&out, &bits, sizeof out);
  return out;
}

}  // namespace

double det_exp(double x) noexcept {
  if (std::isnan(x)) return x;
  if (x > 700.0) return std::numeric_limits<double>::infinity();
  if (x < -700.0) return 0.0;
  // x = k ln2 + r with |r| <= ln2 / 2; floor is exact in IEEE arithmetic.
  const int k = static_cast<int>(std::floor(x * kInvLn2 + 0.5));
  const double kd = static_cast<double>(k);
  const double r = (x - kd * kLn2Hi) - kd * kLn2Lo;
  // Taylor series of e^r to degree 14, Horner form: the truncation error is < 1e-18.
  static constexpr double kInverse[15] = {0.0,       1.0,        1.0 / 2,  1.0 / 3,  1.0 / 4,
                                          1.0 / 5,   1.0 / 6,    1.0 / 7,  1.0 / 8,  1.0 / 9,
                                          1.0 / 10,  1.0 / 11,   1.0 / 12, 1.0 / 13, 1.0 / 14};
  double sum = 1.0;
  for (int n = 14; n >= 1; --n) sum = 1.0 + sum * r * kInverse[n];
  return sum * pow2(k);
}

double det_log(double x) noexcept {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)); frexp and ldexp-by-2 are exact.
  int e = 0;
  double m = std::frexp(x, &e);  // m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  // log m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172: the series below converges to
  // < 1e-19 after the s^23 term.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double series = 0.0;
  for (int n = 23; n >= 3; n -= 2) series = (series + 1.0 / static_cast<double>(n)) * s2;
  const double log_m = 2.0 * s * (1.0 + series);
  const double ed = static_cast<double>(e);
  return ed * kLn2Hi + (log_m + ed * kLn2Lo);
}

}  // namespace otl

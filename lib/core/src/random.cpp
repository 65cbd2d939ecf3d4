#include "otl/core/random.hpp"

#include <cmath>

#include "otl/core/det_math.hpp"

namespace otl {

void Pcg32::seed_with(std::uint64_t seed, std::uint64_t stream) noexcept {
  state_ = 0;
  increment_ = (stream << 1U) | 1U;
  (void)next_u32();
  state_ += seed;
  (void)next_u32();
  has_spare_normal_ = false;
}

void Pcg32::set_state(std::uint64_t state, std::uint64_t increment) noexcept {
  state_ = state;
  increment_ = increment | 1U;
  has_spare_normal_ = false;
}

std::uint32_t Pcg32::next_u32() noexcept {
  const std::uint64_t old = state_;
  state_ = old * 6364136223846793005ULL + increment_;
  const auto xorshifted = static_cast<std::uint32_t>(((old >> 18U) ^ old) >> 27U);
  const auto rotation = static_cast<std::uint32_t>(old >> 59U);
  return (xorshifted >> rotation) | (xorshifted << ((32U - rotation) & 31U));
}

std::uint32_t Pcg32::uniform_u32(std::uint32_t bound) noexcept {
  if (bound == 0) return 0;
  // Reject the lowest (2^32 mod bound) values so that every residue is equally likely.
  const std::uint32_t threshold = (0U - bound) % bound;
  for (;;) {
    const std::uint32_t r = next_u32();
    if (r >= threshold) return r % bound;
  }
}

std::int32_t Pcg32::uniform_int(std::int32_t lo, std::int32_t hi) noexcept {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1U;
  const std::uint32_t offset = span > UINT32_MAX ? next_u32() : uniform_u32(static_cast<std::uint32_t>(span));
  return static_cast<std::int32_t>(static_cast<std::int64_t>(lo) + offset);
}

float Pcg32::uniform_float() noexcept {
  return static_cast<float>(next_u32() >> 8U) * (1.0F / 16777216.0F);
}

float Pcg32::uniform_float(float lo, float hi) noexcept {
  const float u = uniform_float();
  const float v = lo + (hi - lo) * u;
  return v < hi ? v : lo;  // rounding can reach hi for wide ranges; keep [lo, hi)
}

double Pcg32::uniform_double() noexcept {
  // 27 + 26 random bits; u32 -> double converts in hardware on every FPU target, where a
  // u64 -> double conversion would pull in a soft-float helper on Cortex-M.  Exact.
  const std::uint32_t hi = next_u32() >> 5U;
  const std::uint32_t lo = next_u32() >> 6U;
  return (static_cast<double>(hi) * 67108864.0 + static_cast<double>(lo)) * (1.0 / 9007199254740992.0);
}

std::uint32_t Pcg32::poisson(double lambda) noexcept {
  if (!(lambda > 0.0) || lambda > kMaxPoissonLambda) return 0;
  // Inversion: walk the CDF p_k = p_{k-1} * lambda / k until it passes u.
  const double u = uniform_double();
  if (lambda != poisson_lambda_) {  // callers draw with one lambda over and over (bagging)
    poisson_lambda_ = lambda;
    poisson_exp_ = det_exp(-lambda);
  }
  double p = poisson_exp_;
  double cdf = p;
  std::uint32_t k = 0;
  constexpr std::uint32_t kLimit = 1000;  // rounding can leave cdf just below u near 1
  while (u > cdf && k < kLimit) {
    ++k;
    p *= lambda / static_cast<double>(k);
    cdf += p;
  }
  return k;
}

double Pcg32::normal() noexcept {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {
    u = 2.0 * uniform_double() - 1.0;
    v = 2.0 * uniform_double() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * det_log(s) / s);
  spare_normal_ = v * f;
  has_spare_normal_ = true;
  return u * f;
}

}  // namespace otl

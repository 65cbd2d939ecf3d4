#pragma once
// Seeded pseudo-random numbers with a documented, platform-independent sequence.
//
// Generator: PCG32 (O'Neill 2014, "PCG-XSH-RR 64/32"): a 64-bit LCG
//   state' = state * 6364136223846793005 + (stream << 1 | 1)
// whose output is the xorshift-high, random-rotate permutation of the old state.
// Seeding follows the reference pcg32_srandom_r: state = 0, step, state += seed, step.
// Every derived distribution uses only integer arithmetic, IEEE float/double + - * / and
// sqrt (correctly rounded everywhere) and otl's own exp/log (det_math.hpp), never the C
// library, so x86-64, aarch64, armhf and Cortex-M produce the same numbers bit for bit.

#include <cstdint>

namespace otl {

class Pcg32 {
 public:
  static constexpr std::uint64_t kDefaultStream = 0xda3e39cb94b95bdbULL;

  explicit Pcg32(std::uint64_t seed, std::uint64_t stream = kDefaultStream) noexcept { seed_with(seed, stream); }

  void seed_with(std::uint64_t seed, std::uint64_t stream = kDefaultStream) noexcept;

  /// Next 32 random bits.
  std::uint32_t next_u32() noexcept;

  /// Uniform integer in [0, bound), without modulo bias; 0 when bound is 0.
  std::uint32_t uniform_u32(std::uint32_t bound) noexcept;
  /// Uniform integer in [lo, hi] (inclusive); lo when hi < lo.
  std::int32_t uniform_int(std::int32_t lo, std::int32_t hi) noexcept;
  /// Uniform float in [0, 1) with 24 random bits.
  float uniform_float() noexcept;
  /// Uniform float in [lo, hi).
  float uniform_float(float lo, float hi) noexcept;
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform_double() noexcept;
  /// Poisson(lambda) by inversion; lambda in (0, kMaxPoissonLambda], else 0.
  std::uint32_t poisson(double lambda) noexcept;
  /// Standard normal N(0, 1), Marsaglia's polar method.
  double normal() noexcept;

  static constexpr double kMaxPoissonLambda = 64.0;

  /// Raw state, for checkpoints: restore with set_state() to continue the same sequence.
  std::uint64_t state() const noexcept { return state_; }
  std::uint64_t increment() const noexcept { return increment_; }
  void set_state(std::uint64_t state, std::uint64_t increment) noexcept;

 private:
  std::uint64_t state_ = 0;
  std::uint64_t increment_ = 1;
  double poisson_lambda_ = 0.0;  // e^-lambda of the last Poisson draw, cached
  double poisson_exp_ = 1.0;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace otl

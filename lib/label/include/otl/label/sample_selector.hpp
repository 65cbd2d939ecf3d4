#pragma once
// SampleSelector: class balance before learning (algorithms.md §9; issue 9 "Class balance").
//
// keep(c) decides with a seeded Pcg32 whether a training sample of class c goes to the
// learner:
//   Balance::none      always (every known class).
//   Balance::fixed     with probability keep_probability[c]; the reference preset (ITSC
//                      commit 260d43c) is {car 1/16, pedestrian 1/2, cyclist 1}.
//   Balance::adaptive  (default) with probability
//                        q_c = min(1, (adaptive_warmup + adaptive_ratio * n_min) / (n_c + 1)),
//                      n_c = samples of class c learned so far (count_learned()), n_min = the
//                      smallest n over the classes offered at least once so far.
//                      A class is never throttled below the warm-up, and only against classes
//                      that have actually appeared, so a class that has not been seen yet does
//                      not hold the others back, and a class that appears late is kept at q = 1
//                      while the others wait for it: learned counts stay within about
//                      adaptive_ratio * n_min + adaptive_warmup of each other.
// kUnknownClass (or any id outside 0..kClassCount-1) is never kept and counted apart.
// Deterministic: same seed and same call sequence -> same decisions on every platform
// (integer PCG32 + float arithmetic only).  state()/restore() let a checkpoint resume the
// exact sequence.

#include <cstddef>
#include <cstdint>

#include "otl/core/random.hpp"
#include "otl/core/status.hpp"
#include "otl/label/classes.hpp"

namespace otl::label {

enum class Balance : std::uint8_t { none, fixed, adaptive };

struct SampleSelectorConfig {
  Balance balance = Balance::adaptive;
  /// Balance::fixed: keep probability per class, [0, 1].
  float keep_probability[kClassCount] = {1.0F, 1.0F, 1.0F};
  /// Balance::adaptive: samples of a class always kept on top of the balance, >= 1, finite.
  float adaptive_warmup = 20.0F;
  /// Balance::adaptive: allowed ratio of a class's count to the rarest seen class's, >= 1 (1 = equal).
  float adaptive_ratio = 1.0F;
  std::uint64_t seed = 2021;

  /// invalid_config for a field outside its range.
  Status validate() const noexcept;
  /// Balance::fixed with the reference's {1/16, 1/2, 1} (ITSC commit 260d43c).
  static SampleSelectorConfig reference_preset() noexcept;
};

/// Everything that defines the selector's future decisions (for checkpoints).
struct SampleSelectorState {
  std::uint64_t rng_state = 0;
  std::uint64_t rng_increment = 0;
  std::uint64_t offered[kClassCount] = {0, 0, 0};
  std::uint64_t kept[kClassCount] = {0, 0, 0};
  std::uint64_t learned[kClassCount] = {0, 0, 0};
  std::uint64_t offered_unknown = 0;
};

class SampleSelector {
 public:
  SampleSelector() noexcept = default;

  /// invalid_config when config fails validate() (the selector then stays uninitialised and
  /// keep() returns false).
  Status init(const SampleSelectorConfig& config) noexcept;

  /// Whether to learn one sample of class_id; counts it as offered (and kept).
  bool keep(std::int32_t class_id) noexcept;
  /// The learner consumed one sample of class_id (the adaptive scheme balances these).
  void count_learned(std::int32_t class_id) noexcept;
  /// The probability keep(class_id) would use now (0 for an unknown class).
  float keep_probability(std::int32_t class_id) const noexcept;

  std::uint64_t offered(std::int32_t class_id) const noexcept;
  std::uint64_t kept(std::int32_t class_id) const noexcept;
  std::uint64_t learned(std::int32_t class_id) const noexcept;
  std::uint64_t offered_unknown() const noexcept { return state_.offered_unknown; }

  /// Snapshot of the RNG and the counters; restore() continues exactly from it.
  SampleSelectorState state() const noexcept;
  void restore(const SampleSelectorState& state) noexcept;

  const SampleSelectorConfig& config() const noexcept { return config_; }
  bool initialized() const noexcept { return initialized_; }

 private:
  SampleSelectorConfig config_{};
  SampleSelectorState state_{};
  Pcg32 rng_{2021};
  bool initialized_ = false;
};

}  // namespace otl::label

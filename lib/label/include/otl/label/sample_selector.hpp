#pragma once
// SampleSelector: class balance before learning (docs/design/label.md; issue 9 "Class balance").
//
// keep(c) decides with a seeded Pcg32 whether a training sample of class c goes to the
// learner:
//   Balance::none      always (every known class).
//   Balance::fixed     with probability keep_probability[c]; the reference preset (ITSC
//                      commit 260d43c) is {car 1/16, pedestrian 1/2, cyclist 1}.
//   Balance::adaptive  (default) with probability
//                        q_c = min(1, (adaptive_warmup + adaptive_ratio * n_min) / (n_c + 1)
//                                     * o_min / o_c),
//                      n_c = samples of class c learned so far (count_learned()), o_c = samples
//                      of class c offered so far, n_min and o_min = the smallest n and o over
//                      the classes offered at least once.  o_min / o_c matches the classes'
//                      arrival rates (for a 16:2:1 stream it tends to the reference's 1/16,
//                      1/2, 1); the first factor is a feedback on the learned counts: a class
//                      ahead of the rarest one by more than the warm-up is slowed further, one
//                      behind is sped up.  In a stationary stream dn_c/dn_min = (W + r n_min) /
//                      n_c, so with adaptive_ratio r = 1 the learned counts settle at about
//                      n_c ~ n_min + W (a larger r allows n_c ~ sqrt(r) n_min).  Only classes
//                      that have actually appeared enter the minima, so a class not seen yet
//                      holds nobody back (with one class only, q = 1 for all its samples); the
//                      rarest class is always kept (q >= 1).
//                      The counts are totals since init(), so a class that appears late would
//                      throttle the others until it caught up with their history (after 500
//                      cars the first cyclist made q_car ~ 1e-4): q_c is therefore never below
//                      adaptive_floor[c], by default the reference's fixed rates {1/16, 1/2,
//                      1}, so the adaptive scheme only ever learns a class faster than the
//                      paper's fixed balance, and no class can stall.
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
  /// Balance::adaptive: the keep probability of each class never falls below this, [0, 1]
  /// (the reference's fixed rates: car 1/16, pedestrian 1/2, cyclist 1).
  float adaptive_floor[kClassCount] = {1.0F / 16.0F, 0.5F, 1.0F};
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

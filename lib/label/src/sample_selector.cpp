#include "otl/label/sample_selector.hpp"

#include <cmath>

namespace otl::label {
namespace {

std::size_t index_of(std::int32_t class_id) noexcept { return static_cast<std::size_t>(class_id); }

}  // namespace

Status SampleSelectorConfig::validate() const noexcept {
  if (balance != Balance::none && balance != Balance::fixed && balance != Balance::adaptive) {
    return Status::invalid_config;
  }
  for (float p : keep_probability) {
    if (!std::isfinite(p) || p < 0.0F || p > 1.0F) return Status::invalid_config;
  }
  for (float p : adaptive_floor) {
    if (!std::isfinite(p) || p < 0.0F || p > 1.0F) return Status::invalid_config;
  }
  if (!std::isfinite(adaptive_warmup) || adaptive_warmup < 1.0F) return Status::invalid_config;
  if (!std::isfinite(adaptive_ratio) || adaptive_ratio < 1.0F) return Status::invalid_config;
  return Status::ok;
}

SampleSelectorConfig SampleSelectorConfig::reference_preset() noexcept {
  SampleSelectorConfig config;
  config.balance = Balance::fixed;
  config.keep_probability[kCarClass] = 1.0F / 16.0F;
  config.keep_probability[kPedestrianClass] = 0.5F;
  config.keep_probability[kCyclistClass] = 1.0F;
  return config;
}

Status SampleSelector::init(const SampleSelectorConfig& config) noexcept {
  initialized_ = false;
  const Status valid = config.validate();
  if (valid != Status::ok) return valid;
  config_ = config;
  state_ = SampleSelectorState{};
  rng_.seed_with(config.seed);
  initialized_ = true;
  return Status::ok;
}

float SampleSelector::keep_probability(std::int32_t class_id) const noexcept {
  if (!initialized_ || !is_known_class(class_id)) return 0.0F;
  switch (config_.balance) {
    case Balance::none:
      return 1.0F;
    case Balance::fixed:
      return config_.keep_probability[index_of(class_id)];
    case Balance::adaptive:
      break;
  }
  // n_min and o_min over the classes offered so far (the asking class counts as offered).
  const std::size_t asking = index_of(class_id);
  std::uint64_t n_min = state_.learned[asking];
  std::uint64_t o_min = state_.offered[asking];
  for (std::size_t c = 0; c < kClassCount; ++c) {
    if (state_.offered[c] == 0) continue;
    if (state_.learned[c] < n_min) n_min = state_.learned[c];
    if (state_.offered[c] < o_min) o_min = state_.offered[c];
  }
  if (o_min == 0) return 1.0F;  // nothing offered yet (keep_probability() asked before any keep())
  const float allowed = config_.adaptive_warmup + config_.adaptive_ratio * static_cast<float>(n_min);
  const float rate_match = static_cast<float>(o_min) / static_cast<float>(state_.offered[asking]);
  const float balanced = allowed / (static_cast<float>(state_.learned[asking]) + 1.0F) * rate_match;
  const float floor = config_.adaptive_floor[asking];
  const float q = balanced > floor ? balanced : floor;  // never slower than the fixed balance: no stall
  return q < 1.0F ? q : 1.0F;
}

bool SampleSelector::keep(std::int32_t class_id) noexcept {
  if (!initialized_) return false;
  if (!is_known_class(class_id)) {
    ++state_.offered_unknown;
    return false;
  }
  const std::size_t c = index_of(class_id);
  ++state_.offered[c];
  const float q = keep_probability(class_id);
  // q = 1 and q = 0 consume no random number, so the preset's cyclists do not shift the stream.
  const bool kept = q >= 1.0F || (q > 0.0F && rng_.uniform_float() < q);
  if (kept) ++state_.kept[c];
  return kept;
}

void SampleSelector::count_learned(std::int32_t class_id) noexcept {
  if (is_known_class(class_id)) ++state_.learned[index_of(class_id)];
}

std::uint64_t SampleSelector::offered(std::int32_t class_id) const noexcept {
  return is_known_class(class_id) ? state_.offered[index_of(class_id)] : 0;
}
std::uint64_t SampleSelector::kept(std::int32_t class_id) const noexcept {
  return is_known_class(class_id) ? state_.kept[index_of(class_id)] : 0;
}
std::uint64_t SampleSelector::learned(std::int32_t class_id) const noexcept {
  return is_known_class(class_id) ? state_.learned[index_of(class_id)] : 0;
}

SampleSelectorState SampleSelector::state() const noexcept {
  SampleSelectorState out = state_;
  out.rng_state = rng_.state();
  out.rng_increment = rng_.increment();
  return out;
}

void SampleSelector::restore(const SampleSelectorState& state) noexcept {
  state_ = state;
  rng_.set_state(state.rng_state, state.rng_increment);
}

}  // namespace otl::label

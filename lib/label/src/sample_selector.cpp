#include "otl/label/sample_selector.hpp"

namespace otl::label {

// First-commit stub: the real implementation follows.
Status SampleSelectorConfig::validate() const noexcept { return Status::ok; }
SampleSelectorConfig SampleSelectorConfig::reference_preset() noexcept { return SampleSelectorConfig{}; }
Status SampleSelector::init(const SampleSelectorConfig& config) noexcept {
  config_ = config;
  return Status::ok;
}
bool SampleSelector::keep(std::int32_t) noexcept { return false; }
void SampleSelector::count_learned(std::int32_t) noexcept {}
float SampleSelector::keep_probability(std::int32_t) const noexcept { return 0.0F; }
std::uint64_t SampleSelector::offered(std::int32_t) const noexcept { return 0; }
std::uint64_t SampleSelector::kept(std::int32_t) const noexcept { return 0; }
std::uint64_t SampleSelector::learned(std::int32_t) const noexcept { return 0; }
SampleSelectorState SampleSelector::state() const noexcept { return state_; }
void SampleSelector::restore(const SampleSelectorState& state) noexcept { state_ = state; }

}  // namespace otl::label

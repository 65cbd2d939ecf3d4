#include "otl/label/discriminator.hpp"

namespace otl::label {

// First-commit stub: the real implementation follows.
Status DiscriminatorConfig::validate() const noexcept { return Status::ok; }
std::size_t Discriminator::required_bytes(const DiscriminatorConfig&) noexcept { return 0; }
Status Discriminator::init(const DiscriminatorConfig& config, Arena&) noexcept {
  config_ = config;
  return Status::ok;
}
void Discriminator::reset() noexcept {}
Status Discriminator::observe(std::uint32_t, std::uint32_t, std::uint32_t, const Annotation&, Span<const float>,
                              SampleBatch&) noexcept {
  return Status::not_initialized;
}
void Discriminator::retire_absent(Span<const std::uint32_t>) noexcept {}
void Discriminator::retire(std::uint32_t) noexcept {}
float Discriminator::probability(std::uint32_t, std::int32_t) const noexcept { return 0.0F; }
float Discriminator::log_odds(std::uint32_t, std::int32_t) const noexcept { return 0.0F; }
std::int32_t Discriminator::track_class(std::uint32_t) const noexcept { return kUnknownClass; }
std::size_t Discriminator::pending(std::uint32_t) const noexcept { return 0; }

}  // namespace otl::label

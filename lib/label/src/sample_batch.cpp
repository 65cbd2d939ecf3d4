#include "otl/label/discriminator.hpp"

namespace otl::label {

// First-commit stub: the real implementation follows.
std::size_t SampleBatch::required_bytes(std::uint32_t, std::uint32_t) noexcept { return 0; }
Status SampleBatch::init(Arena&, std::uint32_t, std::uint32_t) noexcept { return Status::not_initialized; }
void SampleBatch::clear() noexcept {}
Status SampleBatch::push(const SampleInfo&, Span<const float>) noexcept { return Status::not_initialized; }
Span<const float> SampleBatch::features(std::size_t) const noexcept { return {}; }

}  // namespace otl::label

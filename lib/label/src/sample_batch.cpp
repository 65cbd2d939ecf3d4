#include <algorithm>

#include "otl/label/discriminator.hpp"

namespace otl::label {

std::size_t SampleBatch::required_bytes(std::uint32_t capacity, std::uint32_t feature_count) noexcept {
  SampleBatch probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, capacity, feature_count); });
}

Status SampleBatch::init(Arena& arena, std::uint32_t capacity, std::uint32_t feature_count) noexcept {
  feature_count_ = 0;
  if (capacity == 0 || feature_count == 0) return Status::invalid_argument;
  if (infos_.init(arena, capacity) != Status::ok ||
      features_.init(arena, std::size_t{capacity} * std::size_t{feature_count}) != Status::ok) {
    return Status::capacity_exceeded;
  }
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (features_.resize(features_.capacity()) != Status::ok) return Status::capacity_exceeded;
  feature_count_ = feature_count;
  return Status::ok;
}

void SampleBatch::clear() noexcept {
  infos_.clear();
  infos_.reset_dropped();
}

Status SampleBatch::push(const SampleInfo& info, Span<const float> features) noexcept {
  if (!initialized() || features.size() != feature_count_) return Status::invalid_argument;
  const std::size_t row = infos_.size();
  if (infos_.push_back(info) != Status::ok) return Status::capacity_exceeded;
  std::copy(features.begin(), features.end(), features_.data() + row * feature_count_);
  return Status::ok;
}

Span<const float> SampleBatch::features(std::size_t i) const noexcept {
  if (i >= infos_.size()) return {};
  return Span<const float>(features_.data() + i * feature_count_, feature_count_);
}

}  // namespace otl::label

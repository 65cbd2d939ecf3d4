#include "otl/core/arena.hpp"

#include <cstdint>

namespace otl {

void* Arena::allocate_bytes(std::size_t bytes, std::size_t alignment) noexcept {
  if (alignment == 0 || (alignment & (alignment - 1)) != 0 || alignment > kBufferAlignment) return nullptr;
  if (counting_) {
    count_request(bytes, alignment);
    return nullptr;
  }
  const std::uintptr_t base = reinterpret_cast<std::uintptr_t>(base_);  // NOLINT: alignment arithmetic
  const std::uintptr_t current = base + used_;
  const std::uintptr_t aligned = (current + (alignment - 1)) & ~(static_cast<std::uintptr_t>(alignment) - 1);
  const std::size_t padding = static_cast<std::size_t>(aligned - current);
  if (base_ == nullptr || padding > remaining() || bytes > remaining() - padding) {
    const std::size_t want = bytes + padding;
    failed_bytes_ = (want < bytes || failed_bytes_ > SIZE_MAX - want) ? SIZE_MAX : failed_bytes_ + want;
    return nullptr;
  }
  used_ += padding + bytes;
  return base_ + (used_ - bytes);
}

void Arena::count_request(std::size_t bytes, std::size_t alignment) noexcept {
  // Each phase p is a buffer starting at p * kMallocAlignment modulo kBufferAlignment: the
  // padding this request needs there, then the bytes; used() is the largest take.
  used_ = 0;
  for (std::size_t p = 0; p < kPhases; ++p) {
    std::size_t& end = phase_end_[p];
    const std::size_t padding = (alignment - end % alignment) % alignment;
    end = (end > SIZE_MAX - padding || bytes > SIZE_MAX - padding - end) ? SIZE_MAX : end + padding + bytes;
    const std::size_t taken = end == SIZE_MAX ? SIZE_MAX : end - p * kMallocAlignment;
    used_ = taken > used_ ? taken : used_;
  }
}

}  // namespace otl

#include "otl/core/arena.hpp"

#include <cstdint>

namespace otl {

void* Arena::allocate_bytes(std::size_t bytes, std::size_t alignment) noexcept {
  if (alignment == 0 || (alignment & (alignment - 1)) != 0 || alignment > kBufferAlignment) return nullptr;
  if (counting_) {  // the padding a kBufferAlignment-aligned base would need here
    const std::size_t padding = (alignment - used_ % alignment) % alignment;
    used_ = (used_ > SIZE_MAX - padding || bytes > SIZE_MAX - padding - used_) ? SIZE_MAX : used_ + padding + bytes;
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

}  // namespace otl

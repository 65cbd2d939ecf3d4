#include "otl/core/index_pool.hpp"

namespace otl {

void IndexPoolRef::rebind(Index* next, std::size_t capacity) noexcept {
  next_ = next;
  capacity_ = next != nullptr ? capacity : 0;
  reset();
}

void IndexPoolRef::reset() noexcept {
  for (std::size_t i = 0; i < capacity_; ++i) {
    next_[i] = (i + 1 < capacity_) ? static_cast<Index>(i + 1) : kInvalid;
  }
  free_head_ = capacity_ > 0 ? 0 : kInvalid;
  used_ = 0;
}

IndexPoolRef::Index IndexPoolRef::acquire() noexcept {
  if (free_head_ == kInvalid) {
    ++refused_;
    return kInvalid;
  }
  const Index index = free_head_;
  free_head_ = next_[index];
  next_[index] = kInUse;
  ++used_;
  return index;
}

Status IndexPoolRef::release(Index index) noexcept {
  if (!in_use(index)) return Status::invalid_argument;
  next_[index] = free_head_;
  free_head_ = index;
  --used_;
  return Status::ok;
}

bool IndexPoolRef::in_use(Index index) const noexcept {
  return index < capacity_ && next_[index] == kInUse;
}

Status BoundedIndexPool::init(Arena& arena, std::size_t capacity) noexcept {
  if (capacity >= kInvalid - 1) return Status::invalid_argument;
  Index* next = arena.allocate<Index>(capacity);
  if (next == nullptr && capacity > 0) {
    rebind(nullptr, 0);
    return arena.is_counting() ? Status::ok : Status::capacity_exceeded;
  }
  rebind(next, capacity);
  return Status::ok;
}

}  // namespace otl

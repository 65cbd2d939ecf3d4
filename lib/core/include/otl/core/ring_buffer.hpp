#pragma once
// Fixed-capacity FIFO ring buffers on a capacity-erased base (RingBufferRef<T>), like the
// vectors in static_vector.hpp.  push() refuses when full (Status::capacity_exceeded,
// counted in dropped()); push_overwrite() drops the oldest element instead (counted in
// overwritten()), for histories where the newest data matters most.

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

#include "otl/core/arena.hpp"
#include "otl/core/assert.hpp"
#include "otl/core/status.hpp"

namespace otl {

template <class T>
class RingBufferRef {
  static_assert(std::is_default_constructible<T>::value && std::is_copy_assignable<T>::value,
                "ring buffer elements are default-constructed slots that get assigned");

 public:
  RingBufferRef(const RingBufferRef&) = delete;
  RingBufferRef& operator=(const RingBufferRef&) = delete;

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == capacity_; }
  std::size_t dropped() const noexcept { return dropped_; }
  std::size_t overwritten() const noexcept { return overwritten_; }

  /// Appends value at the back; refuses when full.
  Status push(const T& value) noexcept {
    if (size_ == capacity_) {
      ++dropped_;
      return Status::capacity_exceeded;
    }
    slots_[wrap(head_ + size_)] = value;
    ++size_;
    return Status::ok;
  }

  /// Appends value at the back; when full the oldest element is dropped to make room.
  /// Returns Status::ok or Status::capacity_exceeded (value stored, oldest lost).
  Status push_overwrite(const T& value) noexcept {
    if (capacity_ == 0) {
      ++dropped_;
      return Status::capacity_exceeded;
    }
    if (size_ < capacity_) return push(value);
    slots_[head_] = value;
    head_ = wrap(head_ + 1);
    ++overwritten_;
    return Status::capacity_exceeded;
  }

  /// Removes the oldest element into out; Status::empty_input when there is none.
  Status pop(T& out) noexcept {
    if (size_ == 0) return Status::empty_input;
    out = std::move(slots_[head_]);
    head_ = wrap(head_ + 1);
    --size_;
    return Status::ok;
  }

  /// i = 0 is the oldest element.
  const T& operator[](std::size_t i) const noexcept {
    OTL_ASSERT(i < size_);
    return slots_[wrap(head_ + i)];
  }
  T& operator[](std::size_t i) noexcept {
    OTL_ASSERT(i < size_);
    return slots_[wrap(head_ + i)];
  }
  const T& front() const noexcept { return (*this)[0]; }
  const T& back() const noexcept { return (*this)[size_ - 1]; }

  void clear() noexcept {
    head_ = 0;
    size_ = 0;
  }

 protected:
  RingBufferRef() noexcept = default;
  RingBufferRef(T* slots, std::size_t capacity) noexcept : slots_(slots), capacity_(capacity) {}
  ~RingBufferRef() = default;
  void rebind(T* slots, std::size_t capacity) noexcept {
    slots_ = slots;
    capacity_ = capacity;
    clear();
  }

 private:
  std::size_t wrap(std::size_t i) const noexcept { return i >= capacity_ ? i - capacity_ : i; }

  T* slots_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
  std::size_t overwritten_ = 0;
};

template <class T, std::size_t N>
class StaticRingBuffer : public RingBufferRef<T> {
  static_assert(N > 0, "StaticRingBuffer needs a capacity of at least one element");

 public:
  StaticRingBuffer() noexcept : RingBufferRef<T>(slots_, N) {}
  StaticRingBuffer(const StaticRingBuffer&) = delete;
  StaticRingBuffer& operator=(const StaticRingBuffer&) = delete;

 private:
  T slots_[N]{};
};

template <class T>
class BoundedRingBuffer : public RingBufferRef<T> {
 public:
  BoundedRingBuffer() noexcept = default;
  ~BoundedRingBuffer() { destroy(); }

  /// Takes capacity default-constructed slots from arena (none, and ok, from a counting arena).
  Status init(Arena& arena, std::size_t capacity) noexcept {
    destroy();
    T* slots = arena.allocate<T>(capacity);
    if (slots == nullptr && capacity > 0) return arena.is_counting() ? Status::ok : Status::capacity_exceeded;
    for (std::size_t i = 0; i < capacity; ++i) ::new (static_cast<void*>(slots + i)) T();
    owned_ = slots;
    owned_count_ = capacity;
    this->rebind(slots, capacity);
    return Status::ok;
  }

 private:
  void destroy() noexcept {
    for (std::size_t i = 0; i < owned_count_; ++i) owned_[i].~T();
    owned_ = nullptr;
    owned_count_ = 0;
    this->rebind(nullptr, 0);
  }
  T* owned_ = nullptr;
  std::size_t owned_count_ = 0;
};

}  // namespace otl

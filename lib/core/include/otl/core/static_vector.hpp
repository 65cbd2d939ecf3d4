#pragma once
// Fixed-capacity vectors.
//
//   VectorRef<T>        the capacity-erased interface: algorithms take VectorRef<T>& and work
//                       with any capacity (ETL's ivector pattern), with no template explosion.
//   StaticVector<T, N>  inline storage for N elements.
//   BoundedVector<T>    storage handed over at init() (from an Arena or a caller array), so
//                       its capacity comes from a runtime config but is fixed afterwards.
//
// Pushing past capacity never grows and never writes out of bounds: it returns
// Status::capacity_exceeded and counts the element in dropped().

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

#include "otl/core/arena.hpp"
#include "otl/core/assert.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"

namespace otl {

template <class T>
class VectorRef {
 public:
  using value_type = T;

  VectorRef(const VectorRef&) = delete;
  VectorRef& operator=(const VectorRef&) = delete;

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == capacity_; }
  /// Elements refused because the vector was full, since construction or reset_dropped().
  std::size_t dropped() const noexcept { return dropped_; }
  void reset_dropped() noexcept { dropped_ = 0; }

  T* data() noexcept { return data_; }
  const T* data() const noexcept { return data_; }
  T* begin() noexcept { return data_; }
  T* end() noexcept { return data_ + size_; }
  const T* begin() const noexcept { return data_; }
  const T* end() const noexcept { return data_ + size_; }
  Span<T> span() noexcept { return Span<T>(data_, size_); }
  Span<const T> span() const noexcept { return Span<const T>(data_, size_); }

  T& operator[](std::size_t i) noexcept {
    OTL_ASSERT(i < size_);
    return data_[i];
  }
  const T& operator[](std::size_t i) const noexcept {
    OTL_ASSERT(i < size_);
    return data_[i];
  }
  T& back() noexcept {
    OTL_ASSERT(size_ > 0);
    return data_[size_ - 1];
  }

  Status push_back(const T& value) noexcept { return emplace_back(value); }
  Status push_back(T&& value) noexcept { return emplace_back(std::move(value)); }

  template <class... Args>
  Status emplace_back(Args&&... args) noexcept {
    if (size_ == capacity_) {
      ++dropped_;
      return Status::capacity_exceeded;
    }
    ::new (static_cast<void*>(data_ + size_)) T(std::forward<Args>(args)...);
    ++size_;
    return Status::ok;
  }

  void pop_back() noexcept {
    OTL_ASSERT(size_ > 0);
    if (size_ == 0) return;
    --size_;
    data_[size_].~T();
  }

  /// Removes element i by moving the last element into its place (O(1), order not kept).
  void swap_remove(std::size_t i) noexcept {
    OTL_ASSERT(i < size_);
    if (i >= size_) return;
    if (i + 1 != size_) data_[i] = std::move(data_[size_ - 1]);
    pop_back();
  }

  void clear() noexcept {
    while (size_ > 0) pop_back();
  }

  /// Grows to count default-constructed elements or shrinks; capacity_exceeded (and the
  /// vector filled to capacity) when count does not fit.
  Status resize(std::size_t count) noexcept {
    while (size_ > count) pop_back();
    while (size_ < count) {
      if (size_ == capacity_) {
        dropped_ += count - size_;
        return Status::capacity_exceeded;
      }
      ::new (static_cast<void*>(data_ + size_)) T();
      ++size_;
    }
    return Status::ok;
  }

  /// Replaces the content with the elements of other; keeps what fits.
  Status assign(Span<const T> other) noexcept {
    clear();
    Status status = Status::ok;
    for (const T& v : other) {
      if (push_back(v) != Status::ok) status = Status::capacity_exceeded;
    }
    return status;
  }

 protected:
  VectorRef() noexcept = default;
  VectorRef(T* data, std::size_t capacity) noexcept : data_(data), capacity_(capacity) {}
  ~VectorRef() = default;

  void rebind(T* data, std::size_t capacity) noexcept {
    data_ = data;
    capacity_ = capacity;
    size_ = 0;
  }

 private:
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

template <class T, std::size_t N>
class StaticVector : public VectorRef<T> {
  static_assert(N > 0, "StaticVector needs a capacity of at least one element");

 public:
  StaticVector() noexcept : VectorRef<T>(storage_ptr(), N) {}
  ~StaticVector() { this->clear(); }

  StaticVector(const StaticVector& other) noexcept : VectorRef<T>(storage_ptr(), N) {
    this->assign(other.span());
  }
  StaticVector& operator=(const StaticVector& other) noexcept {
    if (this != &other) this->assign(other.span());
    return *this;
  }

  static constexpr std::size_t static_capacity() noexcept { return N; }

 private:
  T* storage_ptr() noexcept { return std::launder(reinterpret_cast<T*>(storage_)); }  // NOLINT
  alignas(T) unsigned char storage_[sizeof(T) * N];
};

template <class T>
class BoundedVector : public VectorRef<T> {
 public:
  BoundedVector() noexcept = default;
  ~BoundedVector() { this->clear(); }

  /// Takes capacity elements of storage from arena; Status::capacity_exceeded (and a
  /// zero-capacity vector) when the arena has not enough room left.  From a counting arena:
  /// ok and a zero-capacity vector.
  Status init(Arena& arena, std::size_t capacity) noexcept {
    this->clear();
    T* storage = arena.allocate<T>(capacity);
    if (storage == nullptr && capacity > 0) {
      this->rebind(nullptr, 0);
      return arena.is_counting() ? Status::ok : Status::capacity_exceeded;
    }
    this->rebind(storage, capacity);
    return Status::ok;
  }

  /// Uses caller-owned, uninitialised storage for capacity elements.
  Status init(T* storage, std::size_t capacity) noexcept {
    this->clear();
    if (storage == nullptr && capacity > 0) return Status::invalid_argument;
    this->rebind(storage, capacity);
    return Status::ok;
  }
};

}  // namespace otl

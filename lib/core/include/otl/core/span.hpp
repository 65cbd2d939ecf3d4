#pragma once
// Span<T>: a non-owning view over caller-owned contiguous memory (C++17 has no std::span).
// The ECU owns its buffers; otl algorithms read and write through views.

#include <cstddef>
#include <cstdint>

#include "otl/core/assert.hpp"

namespace otl {

template <class T>
class Span {
 public:
  constexpr Span() noexcept = default;
  constexpr Span(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
  template <std::size_t N>
  constexpr Span(T (&array)[N]) noexcept : data_(array), size_(N) {}  // NOLINT: implicit like std::span
  /// A Span<const T> from a Span<T>.
  template <class U, class = decltype(static_cast<T*>(static_cast<U*>(nullptr)))>
  constexpr Span(Span<U> other) noexcept : data_(other.data()), size_(other.size()) {}  // NOLINT

  constexpr T* data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr T* begin() const noexcept { return data_; }
  constexpr T* end() const noexcept { return data_ + size_; }

  T& operator[](std::size_t i) const noexcept {
    OTL_ASSERT(i < size_);
    return data_[i];
  }

  /// The elements [offset, offset + count), clamped to the view.
  Span subspan(std::size_t offset, std::size_t count) const noexcept {
    if (offset > size_) offset = size_;
    if (count > size_ - offset) count = size_ - offset;
    return Span(data_ + offset, count);
  }
  Span first(std::size_t count) const noexcept { return subspan(0, count); }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

using ByteSpan = Span<std::uint8_t>;
using ConstByteSpan = Span<const std::uint8_t>;

}  // namespace otl

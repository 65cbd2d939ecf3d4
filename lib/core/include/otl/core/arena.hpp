#pragma once
// Arena: bump allocation over one caller-owned byte buffer.
//
// lib/ never calls malloc or operator new.  A module whose capacities come from a config
// takes its storage from an Arena at init(); the integrator sizes the buffer once (each
// such module states its need as required_bytes(config)) and owns it: a static array on
// the ECU, a std::vector on the host.  Nothing is ever freed piecemeal; reset() releases
// everything at once.

#include <cstddef>
#include <cstdint>
#include <new>

namespace otl {

class Arena {
 public:
  Arena() noexcept = default;
  Arena(void* buffer, std::size_t bytes) noexcept
      : base_(static_cast<unsigned char*>(buffer)), capacity_(buffer != nullptr ? bytes : 0) {}

  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  /// Uninitialised room for count objects of type T, aligned for T; nullptr when it does
  /// not fit (the shortfall is added to failed_bytes()).
  template <class T>
  T* allocate(std::size_t count) noexcept {
    if (count > (SIZE_MAX / sizeof(T))) {
      failed_bytes_ = SIZE_MAX;
      return nullptr;
    }
    return static_cast<T*>(allocate_bytes(count * sizeof(T), alignof(T)));
  }

  /// Uninitialised bytes with the given power-of-two alignment, or nullptr.
  void* allocate_bytes(std::size_t bytes, std::size_t alignment) noexcept;

  /// Bytes handed out so far, alignment padding included.
  std::size_t used() const noexcept { return used_; }
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t remaining() const noexcept { return capacity_ - used_; }
  /// Bytes that were asked for but did not fit (0 when every request succeeded).
  std::size_t failed_bytes() const noexcept { return failed_bytes_; }
  /// Forgets every allocation; objects living in the arena must be dead by then.
  void reset() noexcept {
    used_ = 0;
    failed_bytes_ = 0;
  }

  /// Worst-case bytes to reserve for count objects of T taken from an arena (payload plus
  /// the padding its alignment can cost); modules add these up in required_bytes().
  template <class T>
  static constexpr std::size_t bytes_for(std::size_t count) noexcept {
    return count * sizeof(T) + alignof(T) - 1;
  }

 private:
  unsigned char* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t failed_bytes_ = 0;
};

}  // namespace otl

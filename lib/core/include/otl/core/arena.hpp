#pragma once
// Arena: bump allocation over one caller-owned byte buffer.
//
// lib/ never calls malloc or operator new.  A module whose capacities come from a config
// takes its storage from an Arena at init(); the integrator sizes the buffer once (each
// such module states its need as required_bytes(config)) and owns it: a static array on
// the ECU, a std::vector on the host.  Nothing is ever freed piecemeal; reset() releases
// everything at once.
//
// required_bytes() is not written by hand: it runs the module's own init() against a
// counting arena (Arena::counting(), bytes_taken_by()), which hands out no memory and
// only adds up what each request would take.  init() takes all its storage first and
// returns Status::ok right there when arena.is_counting() (docs/conventions.md, "Memory").
// The count holds for any buffer aligned like malloc's (alignof(std::max_align_t): malloc,
// operator new, std::vector storage) or more (alignas(otl::Arena::kBufferAlignment) for a
// static array): such a buffer of exactly required_bytes() bytes holds the module, and one
// byte less does not at the worst such address (where malloc's alignment is below the 16
// bytes lib/ asks for, the count is the larger of the phases it may have).  A buffer at an
// arbitrary address needs up to kBufferAlignment - 1 bytes more.

#include <cstddef>
#include <cstdint>
#include <new>

#include "otl/core/status.hpp"

namespace otl {

class Arena {
 public:
  /// The largest alignment lib/ asks an arena for (Eigen's fixed-size vectors).
  static constexpr std::size_t kBufferAlignment = 16;
  /// What malloc guarantees; a counting arena follows every phase of it modulo kBufferAlignment.
  static constexpr std::size_t kMallocAlignment =
      alignof(std::max_align_t) < kBufferAlignment ? alignof(std::max_align_t) : kBufferAlignment;
  static constexpr std::size_t kPhases = kBufferAlignment / kMallocAlignment;

  Arena() noexcept = default;
  Arena(void* buffer, std::size_t bytes) noexcept
      : base_(static_cast<unsigned char*>(buffer)), capacity_(buffer != nullptr ? bytes : 0) {}

  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  /// An arena without a buffer that grants every request in its count and returns nullptr:
  /// used() is then the most the same requests take from a malloc-aligned buffer (SIZE_MAX
  /// once the sum overflows).
  static Arena counting() noexcept { return Arena(Counting{}); }
  bool is_counting() const noexcept { return counting_; }

  /// Uninitialised room for count objects of type T, aligned for T; nullptr when it does
  /// not fit (the shortfall is added to failed_bytes()) and always from a counting arena.
  template <class T>
  T* allocate(std::size_t count) noexcept {
    static_assert(alignof(T) <= kBufferAlignment, "required_bytes() would depend on the buffer's address");
    if (count > (SIZE_MAX / sizeof(T))) {
      if (counting_) count_request(SIZE_MAX, 1);
      failed_bytes_ = counting_ ? failed_bytes_ : SIZE_MAX;
      return nullptr;
    }
    return static_cast<T*>(allocate_bytes(count * sizeof(T), alignof(T)));
  }

  /// Uninitialised bytes with the given power-of-two alignment (<= kBufferAlignment), or nullptr.
  void* allocate_bytes(std::size_t bytes, std::size_t alignment) noexcept;

  /// Bytes handed out (or, counting, granted) so far, alignment padding included.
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

  /// Worst-case bytes for count objects of T at any position in an arena (payload plus the
  /// padding its alignment can cost): for a caller's own arrays placed in an arena beside
  /// modules.  Modules never add these up; their required_bytes() counts their init().
  template <class T>
  static constexpr std::size_t bytes_for(std::size_t count) noexcept {
    return count * sizeof(T) + alignof(T) - 1;
  }

 private:
  struct Counting {};
  explicit Arena(Counting) noexcept : capacity_(SIZE_MAX), counting_(true) {
    for (std::size_t p = 0; p < kPhases; ++p) phase_end_[p] = p * kMallocAlignment;
  }
  void count_request(std::size_t bytes, std::size_t alignment) noexcept;

  unsigned char* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t failed_bytes_ = 0;
  bool counting_ = false;
  std::size_t phase_end_[kPhases] = {};  // counting: the end address from each possible start phase
};

/// The arena bytes init(arena) takes: init run against Arena::counting().  Every module's
/// required_bytes() is this around its own init(); 0 when init fails (an invalid config),
/// SIZE_MAX when the count overflows size_t.
template <class Init>
std::size_t bytes_taken_by(Init&& init) noexcept {
  Arena counter = Arena::counting();
  return init(counter) == Status::ok ? counter.used() : 0;
}

}  // namespace otl

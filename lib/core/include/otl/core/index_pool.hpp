#pragma once
// IndexPool: hands out and takes back slot indices 0..capacity-1 in O(1), over a free
// list kept in caller-provided (or inline) storage.  Objects themselves live in arrays
// the owner indexes (ORF nodes, track slots): indices survive serialization, pointers do not.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/assert.hpp"
#include "otl/core/status.hpp"

namespace otl {

class IndexPoolRef {
 public:
  using Index = std::uint32_t;
  static constexpr Index kInvalid = UINT32_MAX;

  IndexPoolRef(const IndexPoolRef&) = delete;
  IndexPoolRef& operator=(const IndexPoolRef&) = delete;

  /// A free index, or kInvalid when every index is in use (counted in refused()).
  Index acquire() noexcept;
  /// Returns index to the pool; Status::invalid_argument for an index that is out of
  /// range or not in use (a double release is caught, never corrupts the free list).
  Status release(Index index) noexcept;
  bool in_use(Index index) const noexcept;
  /// Makes every index free again (lowest indices are handed out first).
  void reset() noexcept;

  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t used() const noexcept { return used_; }
  std::size_t available() const noexcept { return capacity_ - used_; }
  std::size_t refused() const noexcept { return refused_; }

 protected:
  IndexPoolRef() noexcept = default;
  IndexPoolRef(Index* next, std::size_t capacity) noexcept { rebind(next, capacity); }
  ~IndexPoolRef() = default;
  void rebind(Index* next, std::size_t capacity) noexcept;

 private:
  // next_[i] is the following free index for a free slot, kInUse for a used slot.
  static constexpr Index kInUse = UINT32_MAX - 1;
  Index* next_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  std::size_t refused_ = 0;
  Index free_head_ = kInvalid;
};

template <std::size_t N>
class StaticIndexPool : public IndexPoolRef {
  static_assert(N > 0 && N < UINT32_MAX - 1, "index pool capacity out of range");

 public:
  StaticIndexPool() noexcept : IndexPoolRef(next_, N) {}

 private:
  Index next_[N];
};

class BoundedIndexPool : public IndexPoolRef {
 public:
  BoundedIndexPool() noexcept = default;
  /// Takes the free-list storage for capacity indices from arena.
  Status init(Arena& arena, std::size_t capacity) noexcept;
};

}  // namespace otl

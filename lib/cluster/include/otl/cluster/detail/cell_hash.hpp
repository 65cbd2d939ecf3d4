#pragma once
// Open-addressing hash from a 64-bit cell key to a dense entry id (0, 1, 2, ... in insertion
// order), over arena storage.  Each slot holds key, id and the generation (frame) that
// wrote it, so a probe touches one cache line and clear() is O(1): slots of older
// generations read as empty (the table is wiped only when the 32-bit generation wraps).
// Load factor <= 1/2, linear probing, Fibonacci hashing.  Internal to otl::cluster.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster::detail {

class CellHash {
 public:
  static constexpr std::uint32_t kNotFound = 0xFFFFFFFFU;

  static std::size_t required_bytes(std::size_t max_entries) noexcept;
  Status init(Arena& arena, std::size_t max_entries) noexcept;

  /// Empties the table and uses only as many slots as expected_entries needs (a power of
  /// two, at least 2 x expected, at most what init() reserved): a frame smaller than the
  /// capacity then touches less memory.
  void clear_for(std::size_t expected_entries) noexcept;
  std::uint32_t size() const noexcept { return size_; }
  std::uint32_t max_entries() const noexcept { return max_entries_; }

  /// True when the slots in use are half full and init() reserved more: clear_and_grow()
  /// and re-inserting keeps the load <= 1/2 with a table sized for the entries a frame
  /// actually has (which stays in cache) rather than for its worst case.
  bool should_grow() const noexcept { return 2 * size_ >= mask_ + 1 && mask_ + 1 < full_slots_; }
  /// Empties the table and doubles the slots in use; the caller re-inserts its entries.
  void clear_and_grow() noexcept { start_generation(2 * (static_cast<std::size_t>(mask_) + 1)); }

  /// Id of key; inserts it with id size() when absent; kNotFound when full.
  std::uint32_t find_or_insert(std::uint64_t key) noexcept { return find_or_insert(key, size_); }
  /// Id of key; inserts it with the caller's id when absent; kNotFound when full.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t id_if_absent) noexcept;
  /// Id of key, or kNotFound.
  std::uint32_t find(std::uint64_t key) const noexcept;

 private:
  struct Slot {
    std::uint64_t key;
    std::uint32_t id;
    std::uint32_t generation;
  };
  static std::size_t slot_count(std::size_t max_entries) noexcept;
  /// Empties the table (new generation) and uses `slots` slots (a power of two).
  void start_generation(std::size_t slots) noexcept;
  std::uint32_t home_slot(std::uint64_t key) const noexcept {
    return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }

  Slot* slots_ = nullptr;
  std::uint32_t mask_ = 0;
  std::uint32_t shift_ = 0;
  std::uint32_t full_slots_ = 0;
  std::uint32_t generation_ = 0;
  std::uint32_t size_ = 0;
  std::uint32_t max_entries_ = 0;
};

}  // namespace otl::cluster::detail

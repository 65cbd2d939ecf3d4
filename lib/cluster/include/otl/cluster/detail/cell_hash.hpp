#pragma once
// Open-addressing hash from a 64-bit cell key to a dense entry id (0, 1, 2, ... in insertion
// order), over arena storage.  clear() is O(1): a slot is occupied only if the entry it
// names exists this frame and points back to it (the "sparse set" trick), so nothing is
// wiped between frames.  Load factor <= 1/2, linear probing.  Internal to otl::cluster.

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

  void clear() noexcept { size_ = 0; }
  /// Empties the table and uses only as many slots as expected_entries needs (a power of
  /// two, at least 2 x expected, at most what init() reserved): a frame smaller than the
  /// capacity then touches less memory.  Stale slots stay harmless (sparse-set check).
  void clear_for(std::size_t expected_entries) noexcept;
  std::uint32_t size() const noexcept { return size_; }
  std::uint32_t max_entries() const noexcept { return max_entries_; }

  /// Id of key; inserts it with id size() when absent; kNotFound when full.
  std::uint32_t find_or_insert(std::uint64_t key) noexcept;
  /// Id of key, or kNotFound.
  std::uint32_t find(std::uint64_t key) const noexcept;

 private:
  static std::size_t slot_count(std::size_t max_entries) noexcept;
  std::uint32_t home_slot(std::uint64_t key) const noexcept;
  bool occupied(std::uint32_t slot) const noexcept {
    const std::uint32_t e = slot_entry_[slot];
    return e < size_ && entry_slot_[e] == slot;
  }

  std::uint32_t* slot_entry_ = nullptr;
  std::uint64_t* entry_key_ = nullptr;
  std::uint32_t* entry_slot_ = nullptr;
  std::uint32_t mask_ = 0;
  std::uint32_t shift_ = 0;
  std::uint32_t full_mask_ = 0;
  std::uint32_t size_ = 0;
  std::uint32_t max_entries_ = 0;
};

}  // namespace otl::cluster::detail

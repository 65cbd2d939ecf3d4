#include "otl/cluster/detail/cell_hash.hpp"

namespace otl::cluster::detail {

std::size_t CellHash::slot_count(std::size_t max_entries) noexcept {
  std::size_t slots = 2;
  while (slots < 2 * max_entries) slots *= 2;
  return slots;
}

std::size_t CellHash::required_bytes(std::size_t max_entries) noexcept {
  return Arena::bytes_for<std::uint32_t>(slot_count(max_entries)) +
         Arena::bytes_for<std::uint64_t>(max_entries) + Arena::bytes_for<std::uint32_t>(max_entries);
}

Status CellHash::init(Arena& arena, std::size_t max_entries) noexcept {
  if (max_entries == 0 || max_entries >= kNotFound / 4) return Status::invalid_argument;
  const std::size_t slots = slot_count(max_entries);
  slot_entry_ = arena.allocate<std::uint32_t>(slots);
  entry_key_ = arena.allocate<std::uint64_t>(max_entries);
  entry_slot_ = arena.allocate<std::uint32_t>(max_entries);
  if (slot_entry_ == nullptr || entry_key_ == nullptr || entry_slot_ == nullptr) return Status::capacity_exceeded;
  for (std::size_t s = 0; s < slots; ++s) slot_entry_[s] = kNotFound;  // defined contents, once
  full_mask_ = static_cast<std::uint32_t>(slots - 1);
  max_entries_ = static_cast<std::uint32_t>(max_entries);
  clear_for(max_entries);
  return Status::ok;
}

void CellHash::clear_for(std::size_t expected_entries) noexcept {
  size_ = 0;
  const std::size_t slots = slot_count(expected_entries < max_entries_ ? expected_entries : max_entries_);
  mask_ = static_cast<std::uint32_t>(slots - 1) & full_mask_;
  shift_ = 64;
  for (std::size_t s = std::size_t{mask_} + 1; s > 1; s /= 2) --shift_;
}

std::uint32_t CellHash::home_slot(std::uint64_t key) const noexcept {
  // Fibonacci hashing: the high bits of key * 2^64/phi spread neighbouring cells apart.
  return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_) & mask_;
}

std::uint32_t CellHash::find_or_insert(std::uint64_t key) noexcept {
  std::uint32_t slot = home_slot(key);
  while (occupied(slot)) {
    const std::uint32_t e = slot_entry_[slot];
    if (entry_key_[e] == key) return e;
    slot = (slot + 1) & mask_;
  }
  if (size_ == max_entries_) return kNotFound;
  const std::uint32_t id = size_++;
  slot_entry_[slot] = id;
  entry_key_[id] = key;
  entry_slot_[id] = slot;
  return id;
}

std::uint32_t CellHash::find(std::uint64_t key) const noexcept {
  std::uint32_t slot = home_slot(key);
  while (occupied(slot)) {
    const std::uint32_t e = slot_entry_[slot];
    if (entry_key_[e] == key) return e;
    slot = (slot + 1) & mask_;
  }
  return kNotFound;
}

}  // namespace otl::cluster::detail

#include "otl/cluster/detail/cell_hash.hpp"

namespace otl::cluster::detail {

std::size_t CellHash::slot_count(std::size_t max_entries) noexcept {
  std::size_t slots = 2;
  while (slots < 2 * max_entries) slots *= 2;
  return slots;
}

std::size_t CellHash::required_bytes(std::size_t max_entries) noexcept {
  CellHash probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, max_entries); });
}

Status CellHash::init(Arena& arena, std::size_t max_entries) noexcept {
  if (max_entries == 0 || max_entries >= kNotFound / 4) return Status::invalid_argument;
  const std::size_t slots = slot_count(max_entries);
  slots_ = arena.allocate<Slot>(slots);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (slots_ == nullptr) return Status::capacity_exceeded;
  for (std::size_t s = 0; s < slots; ++s) slots_[s] = Slot{0, 0, 0};  // generation 0: empty
  full_slots_ = static_cast<std::uint32_t>(slots);
  max_entries_ = static_cast<std::uint32_t>(max_entries);
  generation_ = 0;
  clear_for(max_entries);
  return Status::ok;
}

void CellHash::clear_for(std::size_t expected_entries) noexcept {
  start_generation(slot_count(expected_entries < max_entries_ ? expected_entries : max_entries_));
}

void CellHash::start_generation(std::size_t slots) noexcept {
  size_ = 0;
  if (++generation_ == 0) {  // wrapped after 2^32 generations: wipe once
    for (std::uint32_t s = 0; s < full_slots_; ++s) slots_[s].generation = 0;
    generation_ = 1;
  }
  if (slots > full_slots_) slots = full_slots_;
  mask_ = static_cast<std::uint32_t>(slots - 1);
  shift_ = 64;
  for (std::size_t s = slots; s > 1; s /= 2) --shift_;
}

std::uint32_t CellHash::find_or_insert(std::uint64_t key, std::uint32_t id_if_absent) noexcept {
  std::uint32_t s = home_slot(key);
  while (slots_[s].generation == generation_) {
    if (slots_[s].key == key) return slots_[s].id;
    s = (s + 1) & mask_;
  }
  if (size_ == max_entries_) return kNotFound;
  slots_[s] = Slot{key, id_if_absent, generation_};
  ++size_;
  return id_if_absent;
}

std::uint32_t CellHash::find(std::uint64_t key) const noexcept {
  std::uint32_t s = home_slot(key);
  while (slots_[s].generation == generation_) {
    if (slots_[s].key == key) return slots_[s].id;
    s = (s + 1) & mask_;
  }
  return kNotFound;
}

}  // namespace otl::cluster::detail

#include "otl/cluster/detail/voxel_grid.hpp"

#include <cstring>

namespace otl::cluster::detail {
namespace {

constexpr std::uint64_t kVoxelMask = (std::uint64_t{1} << 21) - 1;
constexpr std::uint32_t kWindowBits = 6;  // 4 x 4 x 4 voxels per tile
// Clears the two low bits of each 21-bit axis field: the key of the voxel's tile.
constexpr std::uint64_t kTileMask = ~((std::uint64_t{3} << 42) | (std::uint64_t{3} << 21) | std::uint64_t{3});

/// std::floor(f) as an int32 for |f| < 2^31: truncation, minus one below a negative
/// non-integer (above 2^24 every float is an integer and the conversion back is exact).
/// Without SSE4.1 the compiler expands std::floor into ~15 instructions per call.
std::int32_t floor_to_int(float f) noexcept {
  const auto t = static_cast<std::int32_t>(f);
  return t - (f < static_cast<float>(t) ? 1 : 0);
}

constexpr std::uint32_t kKeyChunk = 64;

/// Voxel keys of points[0, n), n <= kKeyChunk, 21 bits per axis: PreprocessConfig::validate()
/// bounds |coordinate| / leaf by 1e6 < 2^20, so two points have the same key iff they
/// have the same integer indices floor(p / leaf).  Written as flat loops over the chunk's
/// floats (intensity lanes scaled by 0) so the compiler vectorises the floors.
void voxel_keys(const PointXYZI* points, std::uint32_t n, float inv_leaf, std::uint64_t* keys) noexcept {
  float f[4 * kKeyChunk];
  std::memcpy(f, points, n * sizeof(PointXYZI));
  std::int32_t index[4 * kKeyChunk];
  for (std::uint32_t j = 0; j < 4 * n; ++j) index[j] = floor_to_int(f[j] * ((j & 3U) == 3U ? 0.0F : inv_leaf));
  const auto bits = [](std::int32_t i) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) & kVoxelMask; };
  for (std::uint32_t k = 0; k < n; ++k) {
    keys[k] = (bits(index[4 * k]) << 42) | (bits(index[4 * k + 1]) << 21) | bits(index[4 * k + 2]);
  }
}

/// Position of the voxel in its tile: two low bits of each axis.
std::uint32_t offset_in_tile(std::uint64_t key) noexcept {
  return static_cast<std::uint32_t>(((key >> 42) & 3U) << 4 | ((key >> 21) & 3U) << 2 | (key & 3U));
}

}  // namespace

std::size_t VoxelGrid::slot_count(std::size_t entries) noexcept {
  std::size_t slots = std::size_t{1} << kWindowBits;
  while (slots < entries) slots *= 2;
  return slots;
}

std::size_t VoxelGrid::required_bytes(std::size_t max_voxels) noexcept {
  VoxelGrid probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, max_voxels); });
}

Status VoxelGrid::init(Arena& arena, std::size_t max_voxels) noexcept {
  const std::size_t max_points = max_voxels;
  const std::size_t slots = slot_count(2 * max_points);
  slots_ = arena.allocate<std::uint32_t>(slots);
  voxel_key_ = arena.allocate<std::uint64_t>(max_points);
  voxel_ref_ = arena.allocate<PointXYZI>(max_points);
  voxel_sum_ = arena.allocate<Vec4f>(max_points);
  voxel_count_ = arena.allocate<std::uint32_t>(max_points);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (slots_ == nullptr || voxel_key_ == nullptr || voxel_ref_ == nullptr || voxel_sum_ == nullptr ||
      voxel_count_ == nullptr) {
    return Status::capacity_exceeded;
  }
  full_slots_ = static_cast<std::uint32_t>(slots);
  max_voxels_ = static_cast<std::uint32_t>(max_voxels);
  return Status::ok;
}

void VoxelGrid::use_slots(std::size_t slots) noexcept {
  if (slots > full_slots_) slots = full_slots_;
  for (std::size_t s = 0; s < slots; ++s) slots_[s] = kEmpty;  // 4 bytes a slot: cheaper than a miss
  mask_ = static_cast<std::uint32_t>(slots - 1);
  window_shift_ = 64;
  for (std::size_t s = slots >> kWindowBits; s > 1; s /= 2) --window_shift_;
}

std::uint32_t VoxelGrid::home_slot(std::uint64_t key) const noexcept {
  // window_shift_ == 64 (a single window) must not shift by 64.
  const std::uint64_t tile_hash = (key & kTileMask) * 0x9E3779B97F4A7C15ULL;
  const std::uint64_t window = window_shift_ < 64 ? tile_hash >> window_shift_ : 0;
  return static_cast<std::uint32_t>(window << kWindowBits) | offset_in_tile(key);
}

void VoxelGrid::insert_slot(std::uint64_t key, std::uint32_t id) noexcept {
  std::uint32_t s = home_slot(key);
  while (slots_[s] != kEmpty) s = (s + 1) & mask_;
  slots_[s] = id;
}

void VoxelGrid::grow(std::uint32_t voxels) noexcept {
  use_slots(2 * (static_cast<std::size_t>(mask_) + 1));
  for (std::uint32_t v = 0; v < voxels; ++v) insert_slot(voxel_key_[v], v);
}

std::uint32_t VoxelGrid::find_or_insert(std::uint64_t key) noexcept {
  std::uint32_t s = home_slot(key);
  std::uint32_t probe = 0;
  for (std::uint32_t id = slots_[s]; id != kEmpty; id = slots_[s]) {
    if (voxel_key_[id] == key) return id;
    s = (s + 1) & mask_;
    ++probe;
  }
  max_probe_ = probe > max_probe_ ? probe : max_probe_;
  if (voxels_ == max_voxels_) return kEmpty;
  const std::uint32_t id = voxels_;
  voxel_key_[id] = key;
  slots_[s] = id;
  // Keep the load <= 1/2, growing at most to the 2 slots per point reserved at init().
  if (2 * (id + 1) > mask_ + 1 && mask_ + 1 < full_slots_) grow(id + 1);
  return id;
}

void VoxelGrid::begin(std::size_t expected_points, float leaf_m) noexcept {
  voxels_ = 0;
  refused_ = 0;
  max_probe_ = 0;
  points_ = 0;
  inv_leaf_ = 1.0F / leaf_m;
  use_slots(slot_count(expected_points));
}

void VoxelGrid::add(const PointXYZI* points, std::uint32_t n, std::uint32_t* voxel_of) noexcept {
  for (std::uint32_t at = 0; at < n; at += kKeyChunk) {
    const std::uint32_t count = n - at < kKeyChunk ? n - at : kKeyChunk;
    std::uint64_t keys[kKeyChunk];
    voxel_keys(points + at, count, inv_leaf_, keys);
    accumulate(points + at, keys, count, voxel_of + at);
  }
}

void VoxelGrid::accumulate(const PointXYZI* points, const std::uint64_t* keys, std::uint32_t n,
                           std::uint32_t* voxel_of) noexcept {
  std::uint64_t last_key = last_key_;
  std::uint32_t v = last_voxel_;
  for (std::uint32_t k = 0; k < n; ++k) {
    const PointXYZI& p = points[k];
    const std::uint64_t key = keys[k];
    if (points_ + k == 0 || key != last_key) {  // consecutive scan points often share a voxel
      last_key = key;
      v = find_or_insert(key);
      if (v == voxels_) {
        voxel_ref_[v] = p;
        voxel_sum_[v] = Vec4f::Zero();  // its own p - r is zero
        voxel_count_[v] = 1;
        voxel_of[k] = v;
        ++voxels_;
        continue;
      }
    }
    if (v == kEmpty) {  // a new voxel beyond max_voxels (later points of it too)
      voxel_of[k] = kEmpty;
      ++refused_;
      continue;
    }
    const PointXYZI& r = voxel_ref_[v];
    voxel_sum_[v] += Vec4f(p.x - r.x, p.y - r.y, p.z - r.z, p.intensity - r.intensity);
    ++voxel_count_[v];
    voxel_of[k] = v;
  }
  points_ += n;
  last_key_ = last_key;
  last_voxel_ = v;
}

void VoxelGrid::finish(PointXYZI* out) const noexcept {
  for (std::uint32_t v = 0; v < voxels_; ++v) {
    const float inv = 1.0F / static_cast<float>(voxel_count_[v]);
    const PointXYZI& r = voxel_ref_[v];
    const Vec4f& s = voxel_sum_[v];
    out[v] = PointXYZI{r.x + s.x() * inv, r.y + s.y() * inv, r.z + s.z() * inv, r.intensity + s.w() * inv};
  }
}

std::uint32_t VoxelGrid::apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* voxel_of) noexcept {
  begin(points.size(), leaf_m);
  add(points.data(), static_cast<std::uint32_t>(points.size()), voxel_of);
  // In place: voxel v's first point is point v or a later one, so out[v] overwrites only
  // points already visited; the means come from the voxel arrays, not from points.
  finish(points.data());
  points.resize(voxels_);
  return voxels_;
}

}  // namespace otl::cluster::detail

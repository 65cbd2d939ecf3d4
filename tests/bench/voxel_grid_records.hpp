#pragma once
// A variant of otl::cluster::detail::VoxelGrid tried for issue 21 and not kept (measured
// slower, see docs/benchmarks.md, "Preprocessing"): the same table and home slots, but each
// voxel's key, first point, sum and count in one 48-byte record (one cache line or two per
// visit instead of four arrays) and the home slots of the next 64 points prefetched while
// the current 64 are probed.  Kept in the bench only, so that otl_bench_preprocess can
// time it beside the library's table in the same run and check that they agree.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "otl/core/arena.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"

namespace otl::bench::tried {
namespace voxel_detail {


inline constexpr std::uint64_t kVoxelMask = (std::uint64_t{1} << 21) - 1;
inline constexpr std::uint32_t kWindowBits = 6;  // 4 x 4 x 4 voxels per tile
// Clears the two low bits of each 21-bit axis field: the key of the voxel's tile.
inline constexpr std::uint64_t kTileMask = ~((std::uint64_t{3} << 42) | (std::uint64_t{3} << 21) | std::uint64_t{3});

/// std::floor(f) as an int32 for |f| < 2^31: truncation, minus one below a negative
/// non-integer (above 2^24 every float is an integer and the conversion back is exact).
/// Without SSE4.1 the compiler expands std::floor into ~15 instructions per call.
inline std::int32_t floor_to_int(float f) noexcept {
  const auto t = static_cast<std::int32_t>(f);
  return t - (f < static_cast<float>(t) ? 1 : 0);
}

inline constexpr std::uint32_t kKeyChunk = 64;

inline void prefetch(const void* address) noexcept {
#if defined(__GNUC__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}

/// Voxel keys of points[0, n), n <= kKeyChunk, 21 bits per axis: PreprocessConfig::validate()
/// bounds |coordinate| / leaf by 1e6 < 2^20, so two points have the same key iff they
/// have the same integer indices floor(p / leaf).  Written as flat loops over the chunk's
/// floats (intensity lanes scaled by 0) so the compiler vectorises the floors.
inline void voxel_keys(const PointXYZI* points, std::uint32_t n, float inv_leaf, std::uint64_t* keys) noexcept {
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
inline std::uint32_t offset_in_tile(std::uint64_t key) noexcept {
  return static_cast<std::uint32_t>(((key >> 42) & 3U) << 4 | ((key >> 21) & 3U) << 2 | (key & 3U));
}

}  // namespace voxel_detail
using namespace voxel_detail;

class RecordVoxelGrid {
 public:
  /// max_voxels: the most voxels one apply() keeps (its input may hold more points).
  static std::size_t required_bytes(std::size_t max_voxels) noexcept;
  Status init(Arena& arena, std::size_t max_voxels) noexcept;

  /// Replaces points by their voxel means; voxel_of[k] = the index of point k's voxel in the
  /// result, or 0xFFFFFFFF for a point whose voxel would have been beyond max_voxels (dropped,
  /// counted in last_refused()).  Returns the voxel count.
  std::uint32_t apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* voxel_of) noexcept;
  /// Points the last apply() dropped because every voxel slot was taken.
  std::uint32_t last_refused() const noexcept { return refused_; }

  /// Longest probe sequence of the last apply() and the slots it ended with (tests).
  std::uint32_t last_max_probe() const noexcept { return max_probe_; }
  std::uint32_t slots_in_use() const noexcept { return mask_ + 1; }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFU;
  /// Everything a point's visit reads and writes in one 48-byte record (was four arrays:
  /// four cache misses per revisited voxel instead of one or two).
  struct alignas(16) Voxel {
    Vec4f sum;        // sum of (p - first) over the voxel's points, in input order
    PointXYZI first;  // the voxel's first point
    std::uint64_t key;
    std::uint32_t count;
    std::uint32_t unused;
  };
  static std::size_t slot_count(std::size_t entries) noexcept;
  /// Empties slots [0, slots) and uses them (a power of two).
  void use_slots(std::size_t slots) noexcept;
  std::uint32_t home_slot(std::uint64_t key) const noexcept;
  /// Voxel id of key, inserting it (id = voxels so far) when absent; kEmpty when absent and
  /// max_voxels are taken.
  std::uint32_t find_or_insert(std::uint64_t key) noexcept;
  void insert_slot(std::uint64_t key, std::uint32_t id) noexcept;
  /// Doubles the slots in use and re-inserts voxels [0, voxels).
  void grow(std::uint32_t voxels) noexcept;
  void accumulate(const PointXYZI* points, std::uint32_t n, float inv_leaf, std::uint32_t* voxel_of) noexcept;
  /// Keys of points [begin, begin + chunk) into keys, their home slots prefetched.
  void prefetch_chunk(const PointXYZI* points, std::uint32_t begin, std::uint32_t n, float inv_leaf,
                      std::uint64_t* keys) const noexcept;

  std::uint32_t* slots_ = nullptr;  // voxel id or kEmpty
  std::uint32_t full_slots_ = 0;
  std::uint32_t mask_ = 0;
  std::uint32_t window_shift_ = 0;
  Voxel* voxel_ = nullptr;
  std::uint32_t voxels_ = 0;
  std::uint32_t max_voxels_ = 0;
  std::uint32_t refused_ = 0;
  std::uint32_t max_probe_ = 0;
};


inline std::size_t RecordVoxelGrid::slot_count(std::size_t entries) noexcept {
  std::size_t slots = std::size_t{1} << kWindowBits;
  while (slots < entries) slots *= 2;
  return slots;
}

inline std::size_t RecordVoxelGrid::required_bytes(std::size_t max_voxels) noexcept {
  RecordVoxelGrid probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, max_voxels); });
}

inline Status RecordVoxelGrid::init(Arena& arena, std::size_t max_voxels) noexcept {
  const std::size_t max_points = max_voxels;
  const std::size_t slots = slot_count(2 * max_points);
  slots_ = arena.allocate<std::uint32_t>(slots);
  voxel_ = arena.allocate<Voxel>(max_points);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (slots_ == nullptr || voxel_ == nullptr) return Status::capacity_exceeded;
  full_slots_ = static_cast<std::uint32_t>(slots);
  max_voxels_ = static_cast<std::uint32_t>(max_voxels);
  return Status::ok;
}

inline void RecordVoxelGrid::use_slots(std::size_t slots) noexcept {
  if (slots > full_slots_) slots = full_slots_;
  for (std::size_t s = 0; s < slots; ++s) slots_[s] = kEmpty;  // 4 bytes a slot: cheaper than a miss
  mask_ = static_cast<std::uint32_t>(slots - 1);
  window_shift_ = 64;
  for (std::size_t s = slots >> kWindowBits; s > 1; s /= 2) --window_shift_;
}

inline std::uint32_t RecordVoxelGrid::home_slot(std::uint64_t key) const noexcept {
  // window_shift_ == 64 (a single window) must not shift by 64.
  const std::uint64_t tile_hash = (key & kTileMask) * 0x9E3779B97F4A7C15ULL;
  const std::uint64_t window = window_shift_ < 64 ? tile_hash >> window_shift_ : 0;
  return static_cast<std::uint32_t>(window << kWindowBits) | offset_in_tile(key);
}

inline void RecordVoxelGrid::insert_slot(std::uint64_t key, std::uint32_t id) noexcept {
  std::uint32_t s = home_slot(key);
  while (slots_[s] != kEmpty) s = (s + 1) & mask_;
  slots_[s] = id;
}

inline void RecordVoxelGrid::grow(std::uint32_t voxels) noexcept {
  use_slots(2 * (static_cast<std::size_t>(mask_) + 1));
  for (std::uint32_t v = 0; v < voxels; ++v) insert_slot(voxel_[v].key, v);
}

inline std::uint32_t RecordVoxelGrid::find_or_insert(std::uint64_t key) noexcept {
  std::uint32_t s = home_slot(key);
  std::uint32_t probe = 0;
  for (std::uint32_t id = slots_[s]; id != kEmpty; id = slots_[s]) {
    if (voxel_[id].key == key) return id;
    s = (s + 1) & mask_;
    ++probe;
  }
  max_probe_ = probe > max_probe_ ? probe : max_probe_;
  if (voxels_ == max_voxels_) return kEmpty;
  const std::uint32_t id = voxels_;
  voxel_[id].key = key;
  slots_[s] = id;
  // Keep the load <= 1/2, growing at most to the 2 slots per point reserved at init().
  if (2 * (id + 1) > mask_ + 1 && mask_ + 1 < full_slots_) grow(id + 1);
  return id;
}

inline void RecordVoxelGrid::accumulate(const PointXYZI* points, std::uint32_t n, float inv_leaf,
                           std::uint32_t* voxel_of) noexcept {
  std::uint64_t last_key = 0;
  std::uint32_t v = 0;
  // Keys of the chunk being visited and of the next one, whose home slots are prefetched
  // while this chunk's probes run (a hint only: a growth in between just wastes it).
  std::uint64_t keys[2][kKeyChunk];
  voxel_keys(points, n < kKeyChunk ? n : kKeyChunk, inv_leaf, keys[0]);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t at = k % kKeyChunk;
    const std::uint64_t* chunk = keys[(k / kKeyChunk) & 1U];
    if (at == 0) prefetch_chunk(points, k + kKeyChunk, n, inv_leaf, keys[((k / kKeyChunk) + 1) & 1U]);
    const PointXYZI& p = points[k];
    const std::uint64_t key = chunk[at];
    if (k == 0 || key != last_key) {  // consecutive scan points often share a voxel
      last_key = key;
      v = find_or_insert(key);
      if (v == voxels_) {
        Voxel& fresh = voxel_[v];
        fresh.first = p;
        fresh.sum = Vec4f::Zero();  // its own p - first is zero
        fresh.count = 1;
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
    Voxel& voxel = voxel_[v];
    const PointXYZI& r = voxel.first;
    voxel.sum += Vec4f(p.x - r.x, p.y - r.y, p.z - r.z, p.intensity - r.intensity);
    ++voxel.count;
    voxel_of[k] = v;
  }
}

inline void RecordVoxelGrid::prefetch_chunk(const PointXYZI* points, std::uint32_t begin, std::uint32_t n, float inv_leaf,
                               std::uint64_t* keys) const noexcept {
  if (begin >= n) return;
  const std::uint32_t count = n - begin < kKeyChunk ? n - begin : kKeyChunk;
  voxel_keys(points + begin, count, inv_leaf, keys);
  for (std::uint32_t j = 0; j < count; ++j) prefetch(&slots_[home_slot(keys[j])]);
}

inline std::uint32_t RecordVoxelGrid::apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* voxel_of) noexcept {
  voxels_ = 0;
  refused_ = 0;
  max_probe_ = 0;
  use_slots(slot_count(points.size()));
  accumulate(points.data(), static_cast<std::uint32_t>(points.size()), 1.0F / leaf_m, voxel_of);
  PointXYZI* out = points.data();
  for (std::uint32_t v = 0; v < voxels_; ++v) {
    const float inv = 1.0F / static_cast<float>(voxel_[v].count);
    const PointXYZI& r = voxel_[v].first;
    const Vec4f& s = voxel_[v].sum;
    out[v] = PointXYZI{r.x + s.x() * inv, r.y + s.y() * inv, r.z + s.z() * inv, r.intensity + s.w() * inv};
  }
  points.resize(voxels_);
  return voxels_;
}

}  // namespace otl::bench::tried

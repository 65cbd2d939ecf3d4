#pragma once
// Voxel-grid downsampling for the Preprocessor: one point per occupied cubic voxel
// floor(p / leaf), the mean of x, y, z and intensity, voxels in order of their first point,
// sums relative to that first point and accumulated in input order.
//
// Why its own table: a table with hashed (scattered) home slots and 16-byte slots, sized
// for a 120 k-point sweep, misses the cache on nearly every probe (4 MiB; this was 2/3 of
// the preprocessing time).  Here a slot is a 4-byte voxel id (the key lives with the
// voxel), the table is sized for the voxels the frame has (it starts at one slot per
// point, load <= 1/2 when at most half the points open a voxel, and doubles and re-inserts
// when that does not hold, up to 2 slots per point), and the home slot keeps space
// together: the voxel's 4 x 4 x 4 tile picks a 64-slot window by hash, the voxel's
// position in the tile the slot in it.  A scan visits neighbouring voxels one after the
// other, so consecutive probes touch the same few cache lines.  Linear probing; a
// one-entry cache for runs of points in the same voxel.  All storage from the arena at
// init(); never full (at most one voxel per point).  Internal to otl::cluster.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster::detail {

class VoxelGrid {
 public:
  /// max_voxels: the most voxels one apply() keeps (its input may hold more points).
  static std::size_t required_bytes(std::size_t max_voxels) noexcept;
  Status init(Arena& arena, std::size_t max_voxels) noexcept;

  /// Replaces points by their voxel means; voxel_of[k] = the index of point k's voxel in the
  /// result, or 0xFFFFFFFF for a point whose voxel would have been beyond max_voxels (dropped,
  /// counted in last_refused()).  Returns the voxel count.
  std::uint32_t apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* voxel_of) noexcept;

  /// The same in pieces, for a caller that streams the points (the Preprocessor filters the
  /// input chunk by chunk straight into the grid: no copy of the filtered cloud): begin()
  /// (the table sized for expected_points, a hint), add() the points in order in any number
  /// of pieces, voxel_of[k] for piece point k, then finish() writes voxels() means to out.
  void begin(std::size_t expected_points, float leaf_m) noexcept;
  void add(const PointXYZI* points, std::uint32_t n, std::uint32_t* voxel_of) noexcept;
  void finish(PointXYZI* out) const noexcept;
  std::uint32_t voxels() const noexcept { return voxels_; }
  /// Points the last apply() dropped because every voxel slot was taken.
  std::uint32_t last_refused() const noexcept { return refused_; }

  /// Longest probe sequence of the last apply() and the slots it ended with (tests).
  std::uint32_t last_max_probe() const noexcept { return max_probe_; }
  std::uint32_t slots_in_use() const noexcept { return mask_ + 1; }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFU;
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
  void accumulate(const PointXYZI* points, const std::uint64_t* keys, std::uint32_t n, std::uint32_t* voxel_of) noexcept;

  std::uint32_t* slots_ = nullptr;  // voxel id or kEmpty
  std::uint32_t full_slots_ = 0;
  std::uint32_t mask_ = 0;
  std::uint32_t window_shift_ = 0;
  std::uint64_t* voxel_key_ = nullptr;
  PointXYZI* voxel_ref_ = nullptr;  // per voxel: its first point
  Vec4f* voxel_sum_ = nullptr;      // per voxel: sum of (p - first point)
  std::uint32_t* voxel_count_ = nullptr;
  std::uint32_t voxels_ = 0;
  std::uint32_t max_voxels_ = 0;
  std::uint32_t refused_ = 0;
  std::uint32_t max_probe_ = 0;
  // Streaming state between add() calls.
  std::uint32_t points_ = 0;  // points added since begin()
  std::uint64_t last_key_ = 0;
  std::uint32_t last_voxel_ = 0;
  float inv_leaf_ = 0.0F;
};

}  // namespace otl::cluster::detail

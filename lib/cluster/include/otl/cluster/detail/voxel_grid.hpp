#pragma once
// Voxel-grid downsampling for the Preprocessor: one point per occupied cubic voxel
// floor(p / leaf), the mean of x, y, z and intensity, voxels in order of their first point,
// sums relative to that first point and accumulated in input order (so the output is the
// same bits as a single hash table pass over the points would give).
//
// Why buckets: one table sized for a whole 120 k-point sweep (4 MiB of slots) misses the
// cache on nearly every probe.  The points are first partitioned (stable counting sort) by
// a hash of their voxel key into buckets of ~2 k points; every voxel lies in exactly one
// bucket, and each bucket is voxelised with a table sized for it, which stays in L1/L2.
// All storage comes from the arena at init(); the work is O(n) per frame whatever the
// key distribution (a bucket holding every point just uses a table sized for n).
// Internal to otl::cluster.

#include <cstddef>
#include <cstdint>

#include "otl/cluster/detail/cell_hash.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster::detail {

class VoxelGrid {
 public:
  static std::size_t required_bytes(std::size_t max_points) noexcept;
  Status init(Arena& arena, std::size_t max_points) noexcept;

  /// Replaces points (at most max_points) by their voxel means; remap[k] = the index of
  /// point k's voxel in the result.  Returns the voxel count.
  std::uint32_t apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* remap) noexcept;

  /// Buckets used for n points: a power of two giving ~kPointsPerBucket points each.
  static std::uint32_t bucket_count(std::size_t n) noexcept;
  static constexpr std::uint32_t kPointsPerBucket = 2048;
  static constexpr std::uint32_t kMaxBuckets = 256;

 private:
  void partition(const PointXYZI* points, std::uint32_t n, float inv_leaf, std::uint32_t buckets) noexcept;
  void accumulate_bucket(std::uint32_t begin, std::uint32_t end, std::uint32_t* voxel_of) noexcept;
  void write_means(VectorRef<PointXYZI>& points, std::uint32_t* voxel_of) noexcept;

  CellHash table_;
  std::uint64_t* key_ = nullptr;         // per point: its voxel key
  struct Entry {  // 32 bytes: one write stream per bucket in the partition pass
    PointXYZI point;
    std::uint64_t key;
    std::uint32_t index;
    std::uint32_t unused;
  };
  Entry* sorted_ = nullptr;  // bucket-major, input order within a bucket
  std::uint32_t bucket_start_[kMaxBuckets + 1] = {};
  PointXYZI* voxel_ref_ = nullptr;       // per voxel: its first point
  Vec4f* voxel_sum_ = nullptr;           // per voxel: sum of (p - first point)
  std::uint32_t* voxel_count_ = nullptr;
  std::uint32_t* voxel_rank_ = nullptr;   // per voxel: output index (first-appearance order)
  std::uint32_t voxels_ = 0;
  std::uint32_t max_points_ = 0;
};

}  // namespace otl::cluster::detail

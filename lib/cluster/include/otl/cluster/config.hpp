#pragma once
// Configuration of the segmentor: preprocessing, Euclidean clustering on the x-y
// projection, volumetric filter.  Plain structs, unit-suffixed fields, defaults from the
// paper (docs/design/cluster.md), validate() before use.

#include <cstddef>
#include <cstdint>

#include "otl/core/limits.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster {

/// How neighbours are found.  Both give the same partition bit for bit.
enum class Method : std::uint8_t {
  grid,    ///< uniform 2D grid with cell hashing: no heap after init(), bounded work (production)
  kdtree,  ///< nanoflann KD-tree (host only, allocates while building; OTL_ENABLE_KDTREE)
};

/// True when this build contains the KD-tree method (CMake option OTL_ENABLE_KDTREE).
bool kdtree_available() noexcept;

constexpr std::size_t kRingCount = 5;

struct ClusterConfig {
  Method method = Method::grid;
  /// Single-tolerance mode: i and j are neighbours iff dx*dx + dy*dy < tol*tol (float).
  float tolerance_m = 0.5F;
  /// Distance rings (reference use_multiple_thres): ring k holds the points with
  /// ring_limits_m[k-1] <= sqrt(x*x + y*y) < ring_limits_m[k]; points are clustered within
  /// their ring with ring_tolerances_m[k], then clusters whose x-y centroids are at most
  /// merge_distance_m apart are merged (connected components, seed included).
  bool use_rings = false;
  float ring_limits_m[kRingCount - 1] = {15.0F, 30.0F, 45.0F, 60.0F};
  float ring_tolerances_m[kRingCount] = {0.5F, 1.1F, 1.6F, 2.1F, 2.6F};
  float merge_distance_m = 1.5F;
  /// Merge passes (the reference runs its merge twice); 0 disables the merge.
  std::uint32_t merge_passes = 2;
  /// Components with fewer / more points are dropped (PCL's behaviour), counted.
  std::uint32_t min_points = 20;
  std::uint32_t max_points = 100000;
  /// Capacities; hitting one keeps what fits and reports capacity_exceeded.
  std::uint32_t max_input_points = static_cast<std::uint32_t>(kMaxPointsPerFrame);
  std::uint32_t max_clusters = 1024;
  /// Points with a coordinate of larger magnitude are not clustered (counted as rejected):
  /// it bounds the grid's cell indices.  max_abs_coordinate_m / tolerance <= 1e5.
  float max_abs_coordinate_m = 1000.0F;

  Status validate() const noexcept;
  /// Smallest tolerance in use (tolerance_m, or the smallest ring tolerance).
  float smallest_tolerance_m() const noexcept;
};

struct PreprocessConfig {
  /// Capacity of the input and output clouds.
  std::uint32_t max_input_points = static_cast<std::uint32_t>(kMaxPointsPerFrame);
  /// Always on: points with a non-finite field, at the origin, or with |coordinate| above
  /// this are dropped first (counted).
  float max_abs_coordinate_m = 1000.0F;
  /// Range crop, strict on both sides: min < sqrt(x*x + y*y) < max.
  bool range_crop = true;
  float min_range_m = 2.0F;
  float max_range_m = 100.0F;
  /// Voxel grid: one point per occupied cubic voxel, the mean of x, y, z and intensity.
  bool voxel_grid = true;
  float voxel_leaf_m = 0.1F;
  /// Capacity of the voxel grid's output (the cloud after it), 0 = max_input_points: the
  /// steps after the grid are sized by it, so a dense sweep (KITTI HDL-64: ~123 k points,
  /// 45-65 k voxels of 0.1 m) fits a smaller budget.  A point whose voxel would be beyond it is
  /// dropped (counted in over_capacity_points).  <= max_input_points; used with voxel_grid.
  std::uint32_t max_voxels = 0;
  /// Height clip, inclusive: z_min <= z <= z_max.
  bool z_clip = true;
  float z_min_m = -2.0F;
  float z_max_m = 0.0F;
  /// RANSAC ground plane: planes whose normal is within ground_max_tilt_rad of z; inliers
  /// are points with |distance| < ground_distance_m; fixed budget, seeded; removed.
  bool remove_ground = true;
  float ground_distance_m = 0.2F;
  float ground_max_tilt_rad = 0.1F;
  std::uint32_t ground_iterations = 100;
  std::uint64_t ground_seed = 2021;
  /// Least-squares refit z = a x + b y + c on the inliers, then re-select inliers.
  bool ground_refine = true;

  Status validate() const noexcept;
  /// Capacity of the cloud after the voxel grid: max_voxels, or max_input_points when 0 or
  /// the grid is off.
  std::uint32_t cloud_capacity() const noexcept {
    return voxel_grid && max_voxels != 0 ? max_voxels : max_input_points;
  }
  /// Paper preset (docs/design/cluster.md, Preprocessing): every step on with the values above.
  static PreprocessConfig paper() noexcept { return PreprocessConfig{}; }
  /// Only the always-on drop of non-finite / zero-range / out-of-range points.
  static PreprocessConfig minimal() noexcept;
};

struct VolumetricConfig {
  /// Keep a cluster iff its oriented box length and width are in [min_side, max_side] and
  /// its height in [min_height, max_height] (paper; the reference uses min_height 0.1).
  float min_side_m = 0.1F;
  float max_side_m = 5.0F;
  float min_height_m = 0.3F;
  float max_height_m = 5.0F;

  Status validate() const noexcept;
};

}  // namespace otl::cluster

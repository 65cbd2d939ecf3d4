#include "otl/cluster/config.hpp"

#include <cmath>

namespace otl::cluster {
namespace {

// Grid cells of tolerance / sqrt(2) must keep indices well inside 28 bits and float
// rounding of x / cell far below one cell (see docs/design/cluster.md, "Exactness").
constexpr float kMaxCoordinateToTolerance = 1.0e5F;
constexpr float kMinTolerance = 1.0e-3F;
constexpr float kMaxTolerance = 100.0F;

bool in_range(float v, float lo, float hi) noexcept { return std::isfinite(v) && v >= lo && v <= hi; }

bool valid_tolerance(float tol) noexcept { return in_range(tol, kMinTolerance, kMaxTolerance); }

bool valid_capacity(std::uint32_t v, std::size_t cap) noexcept { return v >= 1 && v <= cap; }

}  // namespace

float ClusterConfig::smallest_tolerance_m() const noexcept {
  if (!use_rings) return tolerance_m;
  float smallest = ring_tolerances_m[0];
  for (const float t : ring_tolerances_m) smallest = t < smallest ? t : smallest;
  return smallest;
}

Status ClusterConfig::validate() const noexcept {
  if (method == Method::kdtree && !kdtree_available()) return Status::invalid_config;
  if (method != Method::grid && method != Method::kdtree) return Status::invalid_config;
  if (!valid_tolerance(tolerance_m)) return Status::invalid_config;
  for (const float t : ring_tolerances_m) {
    if (!valid_tolerance(t)) return Status::invalid_config;
  }
  float previous = 0.0F;
  for (const float limit : ring_limits_m) {
    if (!std::isfinite(limit) || !(limit > previous)) return Status::invalid_config;
    previous = limit;
  }
  if (!in_range(merge_distance_m, 0.0F, 1.0e3F)) return Status::invalid_config;
  if (min_points < 1 || max_points < min_points) return Status::invalid_config;
  if (!valid_capacity(max_input_points, kMaxPointsPerFrame)) return Status::invalid_config;
  if (!valid_capacity(max_clusters, kMaxClustersPerFrame)) return Status::invalid_config;
  if (!in_range(max_abs_coordinate_m, 1.0F, 1.0e6F)) return Status::invalid_config;
  if (max_abs_coordinate_m / smallest_tolerance_m() > kMaxCoordinateToTolerance) return Status::invalid_config;
  return Status::ok;
}

PreprocessConfig PreprocessConfig::minimal() noexcept {
  PreprocessConfig c;
  c.range_crop = false;
  c.voxel_grid = false;
  c.z_clip = false;
  c.remove_ground = false;
  return c;
}

Status PreprocessConfig::validate() const noexcept {
  if (!valid_capacity(max_input_points, kMaxPointsPerFrame)) return Status::invalid_config;
  if (max_voxels > max_input_points) return Status::invalid_config;
  if (!in_range(max_abs_coordinate_m, 1.0F, 1.0e6F)) return Status::invalid_config;
  if (range_crop && !(in_range(min_range_m, 0.0F, 1.0e6F) && in_range(max_range_m, 0.0F, 1.0e6F) &&
                      min_range_m < max_range_m)) {
    return Status::invalid_config;
  }
  // Voxel indices use 21 bits per axis.
  if (voxel_grid && !(in_range(voxel_leaf_m, 1.0e-3F, 100.0F) && max_abs_coordinate_m / voxel_leaf_m <= 1.0e6F)) {
    return Status::invalid_config;
  }
  if (z_clip && !(std::isfinite(z_min_m) && std::isfinite(z_max_m) && z_min_m <= z_max_m)) return Status::invalid_config;
  if (remove_ground && !(in_range(ground_distance_m, 1.0e-4F, 100.0F) && in_range(ground_max_tilt_rad, 0.0F, 1.5F) &&
                         ground_iterations >= 1 && ground_iterations <= 100000)) {
    return Status::invalid_config;
  }
  return Status::ok;
}

Status VolumetricConfig::validate() const noexcept {
  if (!(in_range(min_side_m, 0.0F, 1.0e3F) && in_range(max_side_m, 0.0F, 1.0e3F) && min_side_m <= max_side_m)) {
    return Status::invalid_config;
  }
  if (!(in_range(min_height_m, 0.0F, 1.0e3F) && in_range(max_height_m, 0.0F, 1.0e3F) &&
        min_height_m <= max_height_m)) {
    return Status::invalid_config;
  }
  return Status::ok;
}

}  // namespace otl::cluster

#pragma once
// Private building blocks of the descriptor: the cluster as a view, its moments, and the
// per-feature writers (each owns one block of the 61 values).

#include <cstddef>
#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/features/feature_config.hpp"
#include "otl/features/symmetric_eigen3.hpp"

namespace otl::features::detail {

/// The points of one cluster: points[indices[i]], indices already checked in range.
struct ClusterView {
  PointView points;
  Span<const std::uint32_t> indices;

  std::size_t size() const noexcept { return indices.size(); }
  const PointXYZI& operator[](std::size_t i) const noexcept { return points.data()[indices.data()[i]]; }
};

/// Adds d dᵀ to a scatter matrix.
inline void add_outer(Sym3& s, float dx, float dy, float dz) noexcept {
  s.xx += dx * dx;
  s.xy += dx * dy;
  s.xz += dx * dz;
  s.yy += dy * dy;
  s.yz += dy * dz;
  s.zz += dz * dz;
}

/// Everything f1, f2, f3, f4 and the f5/f6 ranges need, from two passes over the cluster.
struct ClusterMoments {
  std::size_t count = 0;
  Vec3f centroid = Vec3f::Zero();
  float min_range_m = 0.0F;
  float z_min_m = 0.0F;
  float z_max_m = 0.0F;
  float intensity_min = 0.0F;
  float intensity_max = 0.0F;
  float intensity_mean = 0.0F;
  float intensity_squared_deviation = 0.0F;  ///< Σ (I − mean)²
  Sym3 scatter;                              ///< Σ (p − c)(p − c)ᵀ, sensor frame
};

/// Checks every index and value of the cluster (out_of_bounds, non_finite_input) and, on
/// ok, fills `moments`.  Needs at least one index.
Status compute_moments(PointView points, Span<const std::uint32_t> indices, const Vec3f& sensor_origin,
                       ClusterMoments& moments) noexcept;

/// f3 and f4 (12 values) in the configured convention.
void write_shape_tensors(const ClusterMoments& moments, Convention convention, float* out) noexcept;

/// f5 (20 values): per-slice extents along the slice's first two principal axes.
void write_slice_extents(const ClusterView& cluster, const ClusterMoments& moments, float* out) noexcept;

/// f6 (27 values): histogram (fractions or counts), standard deviation, mean.
void write_intensity_distribution(const ClusterView& cluster, const ClusterMoments& moments,
                                  Convention convention, float* out) noexcept;

}  // namespace otl::features::detail

// f1..f4 support: validation, first and second moments, and the two shape-tensor conventions.
#include <cmath>

#include "cluster_view.hpp"
#include "otl/features/feature_layout.hpp"

namespace otl::features::detail {
namespace {

/// Sums taken relative to the first point (the shifted-data algorithm): the offsets are
/// object-sized, not range-sized, so float sums keep their precision 100 m away.
struct ShiftedSums {
  PointXYZI shift;
  float dx = 0.0F;
  float dy = 0.0F;
  float dz = 0.0F;
  float di = 0.0F;
};

/// Pass 1: checks indices and values, sums offsets, tracks extremes and the minimum range.
Status scan(PointView points, Span<const std::uint32_t> indices, const Vec3f& origin, ClusterMoments& m,
            ShiftedSums& sums) noexcept {
  if (indices.data()[0] >= points.size()) return Status::out_of_bounds;
  sums.shift = points.data()[indices.data()[0]];
  float min_range_sq = INFINITY;
  m.z_min_m = m.z_max_m = sums.shift.z;
  m.intensity_min = m.intensity_max = sums.shift.intensity;
  for (std::uint32_t index : indices) {
    if (index >= points.size()) return Status::out_of_bounds;
    const PointXYZI& p = points.data()[index];
    if (!is_finite(p)) return Status::non_finite_input;
    sums.dx += p.x - sums.shift.x;
    sums.dy += p.y - sums.shift.y;
    sums.dz += p.z - sums.shift.z;
    sums.di += p.intensity - sums.shift.intensity;
    const float rx = p.x - origin.x();
    const float ry = p.y - origin.y();
    const float rz = p.z - origin.z();
    const float range_sq = rx * rx + ry * ry + rz * rz;
    if (range_sq < min_range_sq) min_range_sq = range_sq;
    if (p.z < m.z_min_m) m.z_min_m = p.z;
    if (p.z > m.z_max_m) m.z_max_m = p.z;
    if (p.intensity < m.intensity_min) m.intensity_min = p.intensity;
    if (p.intensity > m.intensity_max) m.intensity_max = p.intensity;
  }
  m.min_range_m = std::sqrt(min_range_sq);
  return Status::ok;
}

/// Pass 2: second moments about the centroid and the mean intensity.
void second_moments(PointView points, Span<const std::uint32_t> indices, ClusterMoments& m) noexcept {
  const Vec3f c = m.centroid;
  for (std::uint32_t index : indices) {
    const PointXYZI& p = points.data()[index];
    add_outer(m.scatter, p.x - c.x(), p.y - c.y(), p.z - c.z());
    const float di = p.intensity - m.intensity_mean;
    m.intensity_squared_deviation += di * di;
  }
}

void write_sym(const Sym3& s, float* out) noexcept {
  out[0] = s.xx;
  out[1] = s.xy;
  out[2] = s.xz;
  out[3] = s.yy;
  out[4] = s.yz;
  out[5] = s.zz;
}

Sym3 scaled(const Sym3& s, float factor) noexcept {
  return Sym3{s.xx * factor, s.xy * factor, s.xz * factor, s.yy * factor, s.yz * factor, s.zz * factor};
}

/// Inertia tensor of unit masses with scatter S: Σ(|q|² I − q qᵀ) = tr(S) I − S.
Sym3 inertia_of_scatter(const Sym3& s) noexcept {
  const float trace = s.trace();
  return Sym3{trace - s.xx, -s.xy, -s.xz, trace - s.yy, -s.yz, trace - s.zz};
}

/// Reference f3: (1/N) Σ (p' − c)(p' − c)ᵀ with p' the PCA-frame points (Σ p' = 0), which
/// is S'/N + c cᵀ with S' the scatter in the PCA frame.
Sym3 reference_covariance(const Sym3& pca_scatter, const Vec3f& c, float inverse_count) noexcept {
  Sym3 out = scaled(pca_scatter, inverse_count);
  add_outer(out, c.x(), c.y(), c.z());
  return out;
}

}  // namespace

Status compute_moments(PointView points, Span<const std::uint32_t> indices, const Vec3f& sensor_origin,
                       ClusterMoments& moments) noexcept {
  ClusterMoments m;
  ShiftedSums sums;
  const Status status = scan(points, indices, sensor_origin, m, sums);
  if (status != Status::ok) return status;
  m.count = indices.size();
  const float inverse_count = 1.0F / static_cast<float>(m.count);
  m.centroid = Vec3f(sums.shift.x + sums.dx * inverse_count, sums.shift.y + sums.dy * inverse_count,
                     sums.shift.z + sums.dz * inverse_count);
  m.intensity_mean = sums.shift.intensity + sums.di * inverse_count;
  second_moments(points, indices, m);
  moments = m;
  return Status::ok;
}

void write_shape_tensors(const ClusterMoments& moments, Convention convention, float* out) noexcept {
  const float inverse_count = 1.0F / static_cast<float>(moments.count);
  if (convention == Convention::paper) {
    write_sym(scaled(moments.scatter, inverse_count), out);
    write_sym(scaled(inertia_of_scatter(moments.scatter), inverse_count), out + kSymmetricValues);
    return;
  }
  const Sym3 pca_scatter = symmetric_eigen3(moments.scatter).rotated;
  write_sym(reference_covariance(pca_scatter, moments.centroid, inverse_count), out);
  write_sym(inertia_of_scatter(pca_scatter), out + kSymmetricValues);
}

}  // namespace otl::features::detail

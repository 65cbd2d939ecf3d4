// Pass 1 (validation and first moments) and f3/f4 in the two conventions.
#include <cmath>
#include <cstring>

#include "cluster_view.hpp"
#include "otl/features/extractor.hpp"

namespace otl::features::detail {
namespace {

/// NaN and Inf have an all-ones exponent; one mask test, no libm call.
bool is_finite_value(float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7F800000U) != 0x7F800000U;
}

bool within_bound(float v) noexcept { return v <= kMaxAbsCoordinateM && v >= -kMaxAbsCoordinateM; }

/// ok, non_finite_input (NaN/Inf anywhere) or invalid_argument (a coordinate beyond the bound).
Status check_point(const PointXYZI& p) noexcept {
  // One combined test on the common path; NaN fails every comparison, so it lands here too.
  if (within_bound(p.x) && within_bound(p.y) && within_bound(p.z) && is_finite_value(p.intensity)) return Status::ok;
  if (!is_finite_value(p.x) || !is_finite_value(p.y) || !is_finite_value(p.z) || !is_finite_value(p.intensity)) {
    return Status::non_finite_input;
  }
  return Status::invalid_argument;
}

float min_of(float a, float b) noexcept { return b < a ? b : a; }
float max_of(float a, float b) noexcept { return b > a ? b : a; }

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

/// Pass 1 proper: count, centroid, ranges, intensity mean, in one loop.  With Validation
/// `checked` every point is checked as it is reached (the first bad one decides the status);
/// with `deferred` only the indices are, and `sums_finite` / the coordinate bounds tell
/// afterwards whether a check could have failed (a NaN or Inf anywhere makes a shifted sum
/// non-finite; a finite coordinate past the bound shows in the x, y, z extremes).
enum class Validation { checked, deferred };

template <Validation kValidation>
Status first_moments_loop(const ClusterView& cluster, const Vec3f& origin, FirstMoments& m, bool& trusted) noexcept {
  // Sums relative to the first point (the shifted-data algorithm): the offsets are
  // object-sized, not range-sized, so float sums keep their precision 100 m away.
  const PointXYZI shift = cluster.points.data()[cluster.indices.data()[0]];
  float dx = 0.0F;
  float dy = 0.0F;
  float dz = 0.0F;
  float di = 0.0F;
  float min_range_sq = INFINITY;
  float x_min = shift.x;
  float x_max = shift.x;
  float y_min = shift.y;
  float y_max = shift.y;
  m.z_min_m = m.z_max_m = shift.z;
  m.intensity_min = m.intensity_max = shift.intensity;
  for (std::uint32_t index : cluster.indices) {
    if (index >= cluster.points.size()) return Status::out_of_bounds;
    const PointXYZI& p = cluster.points.data()[index];
    if (kValidation == Validation::checked) {
      const Status point_status = check_point(p);
      if (point_status != Status::ok) return point_status;
    }
    dx += p.x - shift.x;
    dy += p.y - shift.y;
    dz += p.z - shift.z;
    di += p.intensity - shift.intensity;
    const float rx = p.x - origin.x();
    const float ry = p.y - origin.y();
    const float rz = p.z - origin.z();
    min_range_sq = min_of(min_range_sq, rx * rx + ry * ry + rz * rz);
    if (kValidation == Validation::deferred) {
      x_min = min_of(x_min, p.x);
      x_max = max_of(x_max, p.x);
      y_min = min_of(y_min, p.y);
      y_max = max_of(y_max, p.y);
    }
    m.z_min_m = min_of(m.z_min_m, p.z);
    m.z_max_m = max_of(m.z_max_m, p.z);
    m.intensity_min = min_of(m.intensity_min, p.intensity);
    m.intensity_max = max_of(m.intensity_max, p.intensity);
  }
  m.count = cluster.size();
  const float inverse_count = 1.0F / static_cast<float>(m.count);
  m.centroid = Vec3f(shift.x + dx * inverse_count, shift.y + dy * inverse_count, shift.z + dz * inverse_count);
  m.intensity_mean = shift.intensity + di * inverse_count;
  m.min_range_m = std::sqrt(min_range_sq);
  trusted = kValidation == Validation::checked ||
            (is_finite_value(dx) && is_finite_value(dy) && is_finite_value(dz) && is_finite_value(di) &&
             within_bound(x_min) && within_bound(x_max) && within_bound(y_min) && within_bound(y_max) &&
             within_bound(m.z_min_m) && within_bound(m.z_max_m));
  return Status::ok;
}

}  // namespace

Status compute_first_moments(const ClusterView& cluster, const Vec3f& origin, FirstMoments& moments) noexcept {
  if (cluster.indices.data()[0] >= cluster.points.size()) return Status::out_of_bounds;
  // The common case checks the values once, after the loop; only a cluster that may hold a
  // bad value (or whose intensity sum overflowed) is walked again with every point checked,
  // which returns the first bad point's status or, if there is none, the same moments.
  FirstMoments m;
  bool trusted = false;
  // A bad index stops the fast loop too; the checked walk then decides between it and a
  // bad value at an earlier point.
  if (first_moments_loop<Validation::deferred>(cluster, origin, m, trusted) != Status::ok || !trusted) {
    const Status checked = first_moments_loop<Validation::checked>(cluster, origin, m, trusted);
    if (checked != Status::ok) return checked;
  }
  moments = m;
  return Status::ok;
}

void write_shape_tensors(const FirstMoments& moments, const Sym3& scatter, Convention convention,
                         float* out) noexcept {
  const float inverse_count = 1.0F / static_cast<float>(moments.count);
  if (convention == Convention::paper) {
    write_sym(scaled(scatter, inverse_count), out);
    write_sym(scaled(inertia_of_scatter(scatter), inverse_count), out + kSymmetricValues);
    return;
  }
  const Sym3 pca_scatter = symmetric_eigen3(scatter).rotated;
  write_sym(reference_covariance(pca_scatter, moments.centroid, inverse_count), out);
  write_sym(inertia_of_scatter(pca_scatter), out + kSymmetricValues);
}

}  // namespace otl::features::detail

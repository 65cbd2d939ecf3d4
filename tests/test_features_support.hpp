#pragma once
// Test support of otl::features: a describe() wrapper, point-set helpers, and a
// test-only double-precision oracle of the 61-value descriptor, written from the
// definitions (docs/design/features.md), not from the library's closed forms:
//   - the reference convention projects every point into the PCA frame (Eigen's double
//     SelfAdjointEigenSolver) and sums (p' − c)(p' − c)ᵀ and the inertia of p' literally;
//   - the paper convention sums the sensor-frame definitions literally.
// Slice and bin membership use the specification's float formulas (the reference computes
// them in float, and a double membership would disagree on exact bin edges).

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "otl/core/eigen.hpp"
#include <Eigen/Eigenvalues>

#include "otl/core/geometry.hpp"
#include "otl/features/extractor.hpp"

namespace otl::features::test {

using Features = std::array<float, kFeatureCount>;

struct Described {
  Status status = Status::ok;
  Features f{};
};

/// extract() over all of `cluster` (indices 0..n-1).
inline Described describe(const std::vector<PointXYZI>& cluster, Convention convention,
                          const Vec3f& origin = Vec3f::Zero()) {
  std::vector<std::uint32_t> indices(cluster.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
  FeatureConfig config;
  config.convention = convention;
  Described out;
  out.status = extract(config, PointView(cluster.data(), cluster.size()),
                       Span<const std::uint32_t>(indices.data(), indices.size()), origin,
                       Span<float>(out.f.data(), out.f.size()));
  return out;
}

/// Every point moved by `transform` (intensities kept).
inline std::vector<PointXYZI> transformed(const std::vector<PointXYZI>& cluster, const RigidTransform& transform) {
  std::vector<PointXYZI> out;
  for (const PointXYZI& p : cluster) {
    const Vec3f q = transform.apply(Vec3f(p.x, p.y, p.z));
    out.push_back(PointXYZI{q.x(), q.y(), q.z(), p.intensity});
  }
  return out;
}

/// A rotation by angle_rad about a unit axis, then a translation.
inline RigidTransform rigid(const Vec3f& axis, float angle_rad, const Vec3f& translation) {
  RigidTransform t;
  t.rotation = Eigen::AngleAxisf(angle_rad, axis.normalized()).toRotationMatrix();
  t.translation = translation;
  return t;
}

using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;
using Oracle = std::array<double, kFeatureCount>;

inline Vec3d position_d(const PointXYZI& p) { return Vec3d(p.x, p.y, p.z); }

/// Eigenvectors as columns, eigenvalues decreasing.
struct PcaD {
  Vec3d values;
  Mat3d vectors;
};

inline PcaD pca_d(const std::vector<Vec3d>& q) {
  Mat3d scatter = Mat3d::Zero();
  Vec3d mean = Vec3d::Zero();
  for (const Vec3d& p : q) mean += p;
  mean /= static_cast<double>(q.size());
  for (const Vec3d& p : q) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3d> solver(scatter);
  PcaD out;  // Eigen sorts increasing
  for (int k = 0; k < 3; ++k) {
    out.values(k) = solver.eigenvalues()(2 - k);
    out.vectors.col(k) = solver.eigenvectors().col(2 - k);
  }
  return out;
}

inline void put_sym(const Mat3d& m, double* out) {
  out[0] = m(0, 0);
  out[1] = m(0, 1);
  out[2] = m(0, 2);
  out[3] = m(1, 1);
  out[4] = m(1, 2);
  out[5] = m(2, 2);
}

inline Mat3d inertia_d(const std::vector<Vec3d>& q) {
  Mat3d j = Mat3d::Zero();
  for (const Vec3d& p : q) {
    j(0, 0) += p.y() * p.y() + p.z() * p.z();
    j(1, 1) += p.x() * p.x() + p.z() * p.z();
    j(2, 2) += p.x() * p.x() + p.y() * p.y();
    j(0, 1) -= p.x() * p.y();
    j(0, 2) -= p.x() * p.z();
    j(1, 2) -= p.y() * p.z();
  }
  j(1, 0) = j(0, 1);
  j(2, 0) = j(0, 2);
  j(2, 1) = j(1, 2);
  return j;
}

inline void shape_tensors_d(const std::vector<PointXYZI>& cluster, Convention convention, double* out) {
  const double n = static_cast<double>(cluster.size());
  Vec3d c = Vec3d::Zero();
  for (const PointXYZI& p : cluster) c += position_d(p);
  c /= n;
  std::vector<Vec3d> centred;
  for (const PointXYZI& p : cluster) centred.push_back(position_d(p) - c);
  if (convention == Convention::paper) {
    Mat3d cov = Mat3d::Zero();
    for (const Vec3d& q : centred) cov += q * q.transpose();
    put_sym(cov / n, out);
    put_sym(inertia_d(centred) / n, out + kSymmetricValues);
    return;
  }
  const PcaD pca = pca_d(centred);
  std::vector<Vec3d> projected;
  for (const Vec3d& q : centred) projected.push_back(pca.vectors.transpose() * q);
  Mat3d cov = Mat3d::Zero();
  for (const Vec3d& p : projected) cov += (p - c) * (p - c).transpose();
  put_sym(cov / n, out);
  put_sym(inertia_d(projected), out + kSymmetricValues);
}

/// Slices of the oracle: extents, plus whether each slice's PCA axes are well defined
/// (distinct eigenvalues), since only then are the extents a function of the points.
struct SlicesD {
  std::array<double, 2 * kSliceCount> extents{};
  std::array<bool, kSliceCount> well_conditioned{};
};

inline SlicesD slices_d(const std::vector<PointXYZI>& cluster) {
  SlicesD out;
  out.well_conditioned.fill(true);
  float z_min = cluster[0].z;
  float z_max = cluster[0].z;
  for (const PointXYZI& p : cluster) {
    z_min = std::min(z_min, p.z);
    z_max = std::max(z_max, p.z);
  }
  const float h = (z_max - z_min) / 10.0F;
  if (!(h > 0.0F)) return out;
  std::array<std::vector<Vec3d>, kSliceCount> members;
  for (const PointXYZI& p : cluster) {
    const float k = std::min(9.0F, std::floor((p.z - z_min) / h));
    members[static_cast<std::size_t>(k)].push_back(position_d(p));
  }
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    if (members[k].size() < 3) continue;
    const PcaD pca = pca_d(members[k]);
    const double gap = 1e-3 * pca.values(0) + 1e-9;
    out.well_conditioned[k] = pca.values(0) - pca.values(1) > gap && pca.values(1) - pca.values(2) > gap;
    for (int axis = 0; axis < 2; ++axis) {
      double lo = INFINITY;
      double hi = -INFINITY;
      for (const Vec3d& p : members[k]) {
        const double u = pca.vectors.col(axis).dot(p);
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
      out.extents[2 * k + static_cast<std::size_t>(axis)] = hi - lo;
    }
  }
  return out;
}

inline void intensity_d(const std::vector<PointXYZI>& cluster, Convention convention, double* out) {
  const double n = static_cast<double>(cluster.size());
  float lo = cluster[0].intensity;
  float hi = cluster[0].intensity;
  double mean = 0.0;
  for (const PointXYZI& p : cluster) {
    lo = std::min(lo, p.intensity);
    hi = std::max(hi, p.intensity);
    mean += double{p.intensity};
  }
  mean /= n;
  double variance = 0.0;
  for (const PointXYZI& p : cluster) variance += (double{p.intensity} - mean) * (double{p.intensity} - mean);
  const float width = (hi - lo) / 25.0F;
  for (const PointXYZI& p : cluster) {
    // Constant intensity: the reference's 0/0 clamps to the top bin; the paper uses bin 0.
    const float k = width > 0.0F ? std::min(24.0F, std::floor((p.intensity - lo) / width))
                                 : (convention == Convention::reference ? 24.0F : 0.0F);
    out[static_cast<std::size_t>(k)] += convention == Convention::paper ? 1.0 / n : 1.0;
  }
  out[kHistogramBins] = std::sqrt(variance / n);
  out[kHistogramBins + 1] = mean;
}

inline Oracle oracle_features(const std::vector<PointXYZI>& cluster, Convention convention,
                              const Vec3d& origin = Vec3d::Zero()) {
  Oracle f{};
  f[kIndexNumPoints] = static_cast<double>(cluster.size());
  double min_range = INFINITY;
  for (const PointXYZI& p : cluster) min_range = std::min(min_range, (position_d(p) - origin).norm());
  f[kIndexMinRange] = min_range;
  shape_tensors_d(cluster, convention, f.data() + kIndexCovariance);
  const SlicesD slices = slices_d(cluster);
  std::copy(slices.extents.begin(), slices.extents.end(), f.begin() + kIndexSlices);
  intensity_d(cluster, convention, f.data() + kIndexHistogram);
  return f;
}

}  // namespace otl::features::test

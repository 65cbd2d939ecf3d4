#pragma once
// Private building blocks of the descriptor.  extract() makes three passes over a cluster:
//   1. compute_first_moments: checks every index and value; count, centroid, minimum
//      range, z range, intensity range and mean;
//   2. SliceAccumulator::accumulate: per-slice moments (from which the cluster scatter
//      follows by the parallel-axis theorem), feeding IntensityAccumulator (histogram,
//      deviation) in the same loop;
//   3. SliceAccumulator::accumulate_extents: the slice extents along the slice axes.
// Each part owns one block of the 61 values and writes it.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/features/feature_config.hpp"
#include "otl/features/feature_layout.hpp"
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

/// Results of the first pass.
struct FirstMoments {
  std::size_t count = 0;
  Vec3f centroid = Vec3f::Zero();
  float min_range_m = 0.0F;
  float z_min_m = 0.0F;
  float z_max_m = 0.0F;
  float intensity_min = 0.0F;
  float intensity_max = 0.0F;
  float intensity_mean = 0.0F;
};

/// Pass 1.  out_of_bounds for an index past the points, non_finite_input for a NaN/Inf
/// value; on ok fills `moments`.  Needs at least one index.
Status compute_first_moments(const ClusterView& cluster, const Vec3f& sensor_origin, FirstMoments& moments) noexcept;

/// f3 and f4 (12 values) in either convention, from the scatter S = Σ (p − c)(p − c)ᵀ.
void write_shape_tensors(const FirstMoments& moments, const Sym3& scatter, Convention convention,
                         float* out) noexcept;

/// f6: histogram over [I_min, I_max], standard deviation, mean.
class IntensityAccumulator {
 public:
  explicit IntensityAccumulator(const FirstMoments& moments) noexcept;
  void add(const PointXYZI& p) noexcept {
    const float deviation = p.intensity - moments_.intensity_mean;
    squared_deviation_ += deviation * deviation;
    if (!(bin_width_ > 0.0F)) return;  // constant intensity: binned in write()
    // bin(I) = min(24, floor((I − I_min) / ((I_max − I_min) / 25))), the width first as in
    // the reference, so values on bin edges land where the reference puts them.
    const float k = (p.intensity - moments_.intensity_min) / bin_width_;  // >= 0
    ++counts_[k >= kTopBin ? kHistogramBins - 1 : static_cast<std::size_t>(k)];
  }
  /// 27 values.
  void write(Convention convention, float* out) const noexcept;

 private:
  static constexpr float kTopBin = static_cast<float>(kHistogramBins - 1);

  const FirstMoments& moments_;
  float bin_width_;
  float squared_deviation_ = 0.0F;
  std::uint32_t counts_[kHistogramBins] = {};
};

/// f5: kSliceCount horizontal slices along the sensor z axis; each slice with at least
/// 3 points gets its extents along its first two principal axes.
class SliceAccumulator {
 public:
  explicit SliceAccumulator(const FirstMoments& moments) noexcept;
  /// Pass 2: slice moments, and `intensity` fed in the same loop.
  void accumulate(const ClusterView& cluster, IntensityAccumulator& intensity) noexcept;
  /// The whole cluster's scatter about `centroid`: each slice's own scatter plus
  /// n_k (μ_k − c)(μ_k − c)ᵀ (parallel-axis theorem), so no separate pass is needed.
  Sym3 cluster_scatter(const Vec3f& centroid) const noexcept;
  /// Slice axes; false when no slice has 3 points or the cluster is flat (no pass 3).
  bool find_axes() noexcept;
  /// Pass 3: extents along the axes.
  void accumulate_extents(const ClusterView& cluster) noexcept;
  /// 20 values.
  void write(float* out) const noexcept;

 private:
  static constexpr std::size_t kMinimumSlicePoints = 3;  // a 3D PCA needs 3 points
  static constexpr float kTopSlice = static_cast<float>(kSliceCount - 1);

  /// Moments of one slice, shifted by its first point (offsets stay slice-sized, so the
  /// one-pass scatter loses no more precision than a two-pass one would).
  struct Moments {
    std::uint32_t count = 0;
    float first_x = 0.0F;
    float first_y = 0.0F;
    float first_z = 0.0F;
    float sx = 0.0F;
    float sy = 0.0F;
    float sz = 0.0F;
    Sym3 scatter;  // Σ (p − first)(p − first)ᵀ
  };
  struct Extents {
    float min1 = INFINITY;  // empty until pass 3
    float max1 = -INFINITY;
    float min2 = INFINITY;
    float max2 = -INFINITY;
  };
  /// A slice's centroid and its scatter about it.
  struct Centred {
    Vec3f centroid;
    Sym3 scatter;
  };
  static Centred centred(const Moments& m) noexcept;

  struct Axes {
    Vec3f centroid = Vec3f::Zero();
    Vec3f axis1 = Vec3f::Zero();
    Vec3f axis2 = Vec3f::Zero();
  };

  /// Slice k holds z in [z_min + k h, z_min + (k + 1) h); the top point goes to the top slice.
  /// The definition with its division, of the offset z − z_min (>= 0); the loops evaluate
  /// it only when a point leaves the current slice's exact bounds.
  std::size_t slice_of_offset(float offset) const noexcept {
    const float k = offset / height_m_;
    return k >= kTopSlice ? kSliceCount - 1 : static_cast<std::size_t>(k);
  }
  /// The smallest offset o with slice_of_offset(o) >= k, for 1 <= k < kSliceCount.
  float lowest_offset_in_or_above(std::size_t k) const noexcept;
  bool described(std::size_t k) const noexcept { return moments_[k].count >= kMinimumSlicePoints; }

  float z_min_m_;
  float height_m_;
  bool flat_;  // z_max == z_min: every point in slice 0 (for the moments), f5 all zeros
  /// Exact slice bounds on the offset: slice_of_offset(o) == k iff lower_offset_m_[k] <= o <
  /// lower_offset_m_[k + 1] (slice_of_offset is non-decreasing); [0] = 0, [kSliceCount] = +∞.
  float lower_offset_m_[kSliceCount + 1];
  Moments moments_[kSliceCount];
  Axes axes_[kSliceCount];
  Extents extents_[kSliceCount];
};

}  // namespace otl::features::detail

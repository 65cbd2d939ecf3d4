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

/// f6: histogram over [I_min, I_max], standard deviation, mean.  A value type (the
/// statistics it needs are copied in), so a loop can hold it in a local whose fields stay
/// in registers.
class IntensityAccumulator {
 public:
  explicit IntensityAccumulator(const FirstMoments& moments) noexcept;
  void add(const PointXYZI& p) noexcept {
    const float deviation = p.intensity - mean_;
    squared_deviation_ += deviation * deviation;
    if (!(bin_width_ > 0.0F)) return;  // constant intensity: binned in write()
    // bin(I) = min(24, floor((I − I_min) / ((I_max − I_min) / 25))), the width first as in
    // the reference, so values on bin edges land where the reference puts them.
    const float k = (p.intensity - minimum_) / bin_width_;  // >= 0, or NaN when the width overflowed
    // Clamped before the conversion, written so that NaN fails the test: a range wider than
    // float (reflectances of +-3e38) makes the width +Inf and the top point's k Inf / Inf.
    // Such a cluster's deviation overflows too, so it is refused (numerical_failure); the
    // clamp only keeps the count in the histogram.  (0 <= k < 24 converts through int32:
    // one instruction, unlike a float -> size_t cast.)
    ++counts_[k < kTopBin ? static_cast<std::size_t>(static_cast<std::int32_t>(k)) : kHistogramBins - 1];
  }
  /// 27 values.
  void write(Convention convention, float* out) const noexcept;

 private:
  static constexpr float kTopBin = static_cast<float>(kHistogramBins - 1);

  std::size_t count_;
  float mean_;
  float minimum_;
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
  /// The slices' Moments and Extents, stored one array per field.  The loops keep the
  /// current slice in scalar locals and load / store single fields on a slice change; with
  /// one struct per slice the compiler packs the locals into vector registers to copy the
  /// struct, and then shuffles them on every point.
  struct MomentArrays {
    std::uint32_t count[kSliceCount] = {};
    float first_x[kSliceCount] = {};
    float first_y[kSliceCount] = {};
    float first_z[kSliceCount] = {};
    float sx[kSliceCount] = {};
    float sy[kSliceCount] = {};
    float sz[kSliceCount] = {};
    float xx[kSliceCount] = {};
    float xy[kSliceCount] = {};
    float xz[kSliceCount] = {};
    float yy[kSliceCount] = {};
    float yz[kSliceCount] = {};
    float zz[kSliceCount] = {};

    Moments load(std::size_t k) const noexcept {
      return Moments{count[k], first_x[k], first_y[k], first_z[k], sx[k], sy[k], sz[k],
                     Sym3{xx[k], xy[k], xz[k], yy[k], yz[k], zz[k]}};
    }
    void store(std::size_t k, const Moments& m) noexcept {
      count[k] = m.count;
      first_x[k] = m.first_x;
      first_y[k] = m.first_y;
      first_z[k] = m.first_z;
      sx[k] = m.sx;
      sy[k] = m.sy;
      sz[k] = m.sz;
      xx[k] = m.scatter.xx;
      xy[k] = m.scatter.xy;
      xz[k] = m.scatter.xz;
      yy[k] = m.scatter.yy;
      yz[k] = m.scatter.yz;
      zz[k] = m.scatter.zz;
    }
  };
  struct ExtentArrays {
    float min1[kSliceCount];
    float max1[kSliceCount];
    float min2[kSliceCount];
    float max2[kSliceCount];

    ExtentArrays() noexcept {
      for (std::size_t k = 0; k < kSliceCount; ++k) store(k, Extents{});
    }
    Extents load(std::size_t k) const noexcept { return Extents{min1[k], max1[k], min2[k], max2[k]}; }
    void store(std::size_t k, const Extents& e) noexcept {
      min1[k] = e.min1;
      max1[k] = e.max1;
      min2[k] = e.min2;
      max2[k] = e.max2;
    }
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
    return k >= kTopSlice ? kSliceCount - 1 : static_cast<std::size_t>(static_cast<std::int32_t>(k));
  }
  /// The smallest offset o with slice_of_offset(o) >= k, for 1 <= k < kSliceCount.
  float lowest_offset_in_or_above(std::size_t k) const noexcept;
  bool described(std::size_t k) const noexcept { return moments_.count[k] >= kMinimumSlicePoints; }

  float z_min_m_;
  float height_m_;
  bool flat_;  // z_max == z_min: every point in slice 0 (for the moments), f5 all zeros
  /// Exact slice bounds on the offset: slice_of_offset(o) == k iff lower_offset_m_[k] <= o <
  /// lower_offset_m_[k + 1] (slice_of_offset is non-decreasing); [0] = 0, [kSliceCount] = +∞.
  float lower_offset_m_[kSliceCount + 1];
  MomentArrays moments_;
  Axes axes_[kSliceCount];
  ExtentArrays extents_;
};

}  // namespace otl::features::detail

// f5: the cluster cut into kSliceCount horizontal slices along the sensor z axis; each
// slice with at least 3 points stores its extents along its first two principal axes.
//
// Consecutive points of a cluster usually share a slice (a scan ring is one height), so
// both loops keep the current slice's sums in locals and store them only when a point
// leaves the slice: accumulating through the slice array would chain every point's
// additions through store-to-load forwarding.  Whether a point is still in the current
// slice is two comparisons of its offset z − z_min with the slice's exact bounds; the
// definition's division runs only when the slice changes (about one point in ten on
// KITTI clusters).
#include <cstring>

#include "cluster_view.hpp"

namespace otl::features::detail {
namespace {

/// The next float above / below a positive finite `v` (one step of its bit pattern).
float next_up(float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  ++bits;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
float next_down(float v) noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  --bits;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

SliceAccumulator::SliceAccumulator(const FirstMoments& moments) noexcept
    : z_min_m_(moments.z_min_m),
      height_m_((moments.z_max_m - moments.z_min_m) / static_cast<float>(kSliceCount)),
      flat_(!(height_m_ > 0.0F)) {
  // A flat cluster still needs its moments (f3, f4): with height 1, (z − z_min)/1 is 0 or a
  // value that underflowed the slice height, so every point lands in slice 0.
  if (flat_) height_m_ = 1.0F;
  lower_offset_m_[0] = 0.0F;
  for (std::size_t k = 1; k < kSliceCount; ++k) lower_offset_m_[k] = lowest_offset_in_or_above(k);
  lower_offset_m_[kSliceCount] = INFINITY;
}

float SliceAccumulator::lowest_offset_in_or_above(std::size_t k) const noexcept {
  // slice_of_offset is non-decreasing in the offset, and k h is within a few float steps of
  // the bound, so walking from there finds the smallest offset of slice k or above exactly.
  const auto reaches = [&](float offset) { return slice_of_offset(offset) >= k; };
  float offset = static_cast<float>(k) * height_m_;  // > 0
  if (reaches(offset)) {
    while (reaches(next_down(offset))) offset = next_down(offset);  // stops above 0: slice 0
    return offset;
  }
  do {
    offset = next_up(offset);
  } while (!reaches(offset));
  return offset;
}

void SliceAccumulator::accumulate(const ClusterView& cluster, IntensityAccumulator& intensity_out) noexcept {
  IntensityAccumulator intensity = intensity_out;  // a local: not aliased by the slice stores
  const PointXYZI& start = cluster[0];
  std::size_t current = slice_of_offset(start.z - z_min_m_);
  Moments run = moments_.load(current);
  run.first_x = start.x;
  run.first_y = start.y;
  run.first_z = start.z;
  float lower = lower_offset_m_[current];
  float upper = lower_offset_m_[current + 1];
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    intensity.add(p);
    const float offset = p.z - z_min_m_;
    if (offset < lower || offset >= upper) {
      moments_.store(current, run);
      current = slice_of_offset(offset);
      run = moments_.load(current);
      if (run.count == 0) {
        run.first_x = p.x;
        run.first_y = p.y;
        run.first_z = p.z;
      }
      lower = lower_offset_m_[current];
      upper = lower_offset_m_[current + 1];
    }
    ++run.count;
    const float dx = p.x - run.first_x;
    const float dy = p.y - run.first_y;
    const float dz = p.z - run.first_z;
    run.sx += dx;
    run.sy += dy;
    run.sz += dz;
    add_outer(run.scatter, dx, dy, dz);
  }
  moments_.store(current, run);
  intensity_out = intensity;
}

SliceAccumulator::Centred SliceAccumulator::centred(const Moments& m) noexcept {
  // Σ (p − mean)(p − mean)ᵀ = Σ d dᵀ − n d̄ d̄ᵀ with d = p − first.
  const float n = static_cast<float>(m.count);
  const float mx = m.sx / n;
  const float my = m.sy / n;
  const float mz = m.sz / n;
  return Centred{Vec3f(m.first_x + mx, m.first_y + my, m.first_z + mz),
                 Sym3{m.scatter.xx - n * mx * mx, m.scatter.xy - n * mx * my, m.scatter.xz - n * mx * mz,
                      m.scatter.yy - n * my * my, m.scatter.yz - n * my * mz, m.scatter.zz - n * mz * mz}};
}

Sym3 SliceAccumulator::cluster_scatter(const Vec3f& c) const noexcept {
  Sym3 total;
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const Moments m = moments_.load(k);
    if (m.count == 0) continue;
    const Centred slice = centred(m);
    const Vec3f offset = slice.centroid - c;
    const float n = static_cast<float>(m.count);
    total.xx += slice.scatter.xx + n * offset.x() * offset.x();
    total.xy += slice.scatter.xy + n * offset.x() * offset.y();
    total.xz += slice.scatter.xz + n * offset.x() * offset.z();
    total.yy += slice.scatter.yy + n * offset.y() * offset.y();
    total.yz += slice.scatter.yz + n * offset.y() * offset.z();
    total.zz += slice.scatter.zz + n * offset.z() * offset.z();
  }
  return total;
}

bool SliceAccumulator::find_axes() noexcept {
  if (flat_) return false;
  std::size_t slice[kSliceCount];
  Centred centred_slice[kSliceCount];
  Sym3 scatter[kSliceCount];
  std::size_t n = 0;
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    if (!described(k)) continue;
    slice[n] = k;
    centred_slice[n] = centred(moments_.load(k));
    scatter[n] = centred_slice[n].scatter;
    ++n;
  }
  SymmetricEigen3 eigen[kSliceCount];
  symmetric_eigen3_batch(scatter, n, eigen);
  for (std::size_t i = 0; i < n; ++i) {
    axes_[slice[i]] = Axes{centred_slice[i].centroid, eigen[i].vectors.col(0), eigen[i].vectors.col(1)};
  }
  return n > 0;
}

void SliceAccumulator::accumulate_extents(const ClusterView& cluster) noexcept {
  // Slices below 3 points are projected too (their axes are zero); write() ignores them.
  std::size_t current = slice_of_offset(cluster[0].z - z_min_m_);
  Extents run = extents_.load(current);
  Axes a = axes_[current];
  float lower = lower_offset_m_[current];
  float upper = lower_offset_m_[current + 1];
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    const float offset = p.z - z_min_m_;
    if (offset < lower || offset >= upper) {
      extents_.store(current, run);
      current = slice_of_offset(offset);
      run = extents_.load(current);
      a = axes_[current];
      lower = lower_offset_m_[current];
      upper = lower_offset_m_[current + 1];
    }
    const float dx = p.x - a.centroid.x();
    const float dy = p.y - a.centroid.y();
    const float dz = p.z - a.centroid.z();
    const float u = a.axis1.x() * dx + a.axis1.y() * dy + a.axis1.z() * dz;
    const float v = a.axis2.x() * dx + a.axis2.y() * dy + a.axis2.z() * dz;
    run.min1 = u < run.min1 ? u : run.min1;
    run.max1 = u > run.max1 ? u : run.max1;
    run.min2 = v < run.min2 ? v : run.min2;
    run.max2 = v > run.max2 ? v : run.max2;
  }
  extents_.store(current, run);
}

void SliceAccumulator::write(float* out) const noexcept {
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const bool shown = !flat_ && described(k);
    out[2 * k] = shown ? extents_.max1[k] - extents_.min1[k] : 0.0F;
    out[2 * k + 1] = shown ? extents_.max2[k] - extents_.min2[k] : 0.0F;
  }
}

}  // namespace otl::features::detail

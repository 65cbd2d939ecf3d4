// f5: the cluster cut into kSliceCount horizontal slices along the sensor z axis; each
// slice with at least 3 points stores its extents along its first two principal axes.
//
// Consecutive points of a cluster usually share a slice (a scan ring is one height), so
// both loops keep the current slice's sums in locals and store them only when the slice
// changes: accumulating through the slice array would chain every point's additions
// through store-to-load forwarding.
#include "cluster_view.hpp"

namespace otl::features::detail {

SliceAccumulator::SliceAccumulator(const FirstMoments& moments) noexcept
    : z_min_m_(moments.z_min_m),
      height_m_((moments.z_max_m - moments.z_min_m) / static_cast<float>(kSliceCount)),
      flat_(!(height_m_ > 0.0F)) {
  // A flat cluster still needs its moments (f3, f4): with height 1, (z − z_min)/1 is 0 or a
  // value that underflowed the slice height, so every point lands in slice 0.
  if (flat_) height_m_ = 1.0F;
}

template <class Run, class AddPoint>
void SliceAccumulator::for_each_point(const ClusterView& cluster, Run* runs, AddPoint add_point) const noexcept {
  std::size_t current = slice_of(cluster[0].z);
  Run run = runs[current];
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    const std::size_t k = slice_of(p.z);
    if (k != current) {
      runs[current] = run;
      current = k;
      run = runs[k];
    }
    add_point(run, p, k);
  }
  runs[current] = run;
}

void SliceAccumulator::accumulate(const ClusterView& cluster) noexcept {
  for_each_point(cluster, moments_, [](Moments& run, const PointXYZI& p, std::size_t) {
    if (run.count++ == 0) run.first = p;
    const float dx = p.x - run.first.x;
    const float dy = p.y - run.first.y;
    const float dz = p.z - run.first.z;
    run.sx += dx;
    run.sy += dy;
    run.sz += dz;
    add_outer(run.scatter, dx, dy, dz);
  });
}

SliceAccumulator::Centred SliceAccumulator::centred(const Moments& m) noexcept {
  // Σ (p − mean)(p − mean)ᵀ = Σ d dᵀ − n d̄ d̄ᵀ with d = p − first.
  const float n = static_cast<float>(m.count);
  const float mx = m.sx / n;
  const float my = m.sy / n;
  const float mz = m.sz / n;
  return Centred{Vec3f(m.first.x + mx, m.first.y + my, m.first.z + mz),
                 Sym3{m.scatter.xx - n * mx * mx, m.scatter.xy - n * mx * my, m.scatter.xz - n * mx * mz,
                      m.scatter.yy - n * my * my, m.scatter.yz - n * my * mz, m.scatter.zz - n * mz * mz}};
}

Sym3 SliceAccumulator::cluster_scatter(const Vec3f& c) const noexcept {
  Sym3 total;
  for (const Moments& m : moments_) {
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
  bool any = false;
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    if (!described(k)) continue;
    any = true;
    const Centred slice = centred(moments_[k]);
    const SymmetricEigen3 eigen = symmetric_eigen3(slice.scatter);
    axes_[k] = Axes{slice.centroid, eigen.vectors.col(0), eigen.vectors.col(1)};
  }
  return any;
}

void SliceAccumulator::accumulate_extents(const ClusterView& cluster) noexcept {
  // Slices below 3 points are projected too (their axes are zero); write() ignores them.
  for_each_point(cluster, extents_, [this](Extents& run, const PointXYZI& p, std::size_t k) {
    const Axes& a = axes_[k];
    const float dx = p.x - a.centroid.x();
    const float dy = p.y - a.centroid.y();
    const float dz = p.z - a.centroid.z();
    const float u = a.axis1.x() * dx + a.axis1.y() * dy + a.axis1.z() * dz;
    const float v = a.axis2.x() * dx + a.axis2.y() * dy + a.axis2.z() * dz;
    run.min1 = u < run.min1 ? u : run.min1;
    run.max1 = u > run.max1 ? u : run.max1;
    run.min2 = v < run.min2 ? v : run.min2;
    run.max2 = v > run.max2 ? v : run.max2;
  });
}

void SliceAccumulator::write(float* out) const noexcept {
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const bool shown = !flat_ && described(k);
    out[2 * k] = shown ? extents_[k].max1 - extents_[k].min1 : 0.0F;
    out[2 * k + 1] = shown ? extents_[k].max2 - extents_[k].min2 : 0.0F;
  }
}

}  // namespace otl::features::detail

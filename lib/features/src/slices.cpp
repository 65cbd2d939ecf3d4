// f5: the cluster cut into kSliceCount horizontal slices along the sensor z axis; each
// slice with at least 3 points stores its extents along its first two principal axes.
#include "cluster_view.hpp"
#include "otl/features/feature_layout.hpp"

namespace otl::features::detail {
namespace {

constexpr std::size_t kMinimumSlicePoints = 3;  // a 3D PCA needs 3 points
constexpr int kTopSlice = static_cast<int>(kSliceCount) - 1;

/// Slice k holds z in [z_min + k h, z_min + (k + 1) h); the top point goes to the top slice.
struct Slicing {
  float z_min_m;
  float height_m;

  int slice_of(float z) const noexcept {
    const float k = (z - z_min_m) / height_m;  // >= 0 since z >= z_min
    return k >= static_cast<float>(kTopSlice) ? kTopSlice : static_cast<int>(k);
  }
};

struct Slice {
  std::size_t count = 0;
  Vec3f offset_sum = Vec3f::Zero();  // Σ (p − cluster centroid)
  Vec3f centroid = Vec3f::Zero();
  Sym3 scatter;
  Vec3f axis1 = Vec3f::Zero();
  Vec3f axis2 = Vec3f::Zero();
  float min1 = 0.0F;
  float max1 = 0.0F;
  float min2 = 0.0F;
  float max2 = 0.0F;

  bool described() const noexcept { return count >= kMinimumSlicePoints; }
};

Vec3f position(const PointXYZI& p) noexcept { return Vec3f(p.x, p.y, p.z); }

float dot(const Vec3f& a, const Vec3f& b) noexcept { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }

void find_centroids(const ClusterView& cluster, const Slicing& slicing, const Vec3f& cluster_centroid,
                    Slice* slices) noexcept {
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    Slice& slice = slices[slicing.slice_of(p.z)];
    ++slice.count;
    slice.offset_sum += position(p) - cluster_centroid;
  }
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    Slice& slice = slices[k];
    if (slice.count == 0) continue;
    const float inverse_count = 1.0F / static_cast<float>(slice.count);
    slice.centroid = cluster_centroid + slice.offset_sum * inverse_count;
  }
}

void find_axes(const ClusterView& cluster, const Slicing& slicing, Slice* slices) noexcept {
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    Slice& slice = slices[slicing.slice_of(p.z)];
    if (!slice.described()) continue;
    add_outer(slice.scatter, p.x - slice.centroid.x(), p.y - slice.centroid.y(), p.z - slice.centroid.z());
  }
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    Slice& slice = slices[k];
    if (!slice.described()) continue;
    const SymmetricEigen3 eigen = symmetric_eigen3(slice.scatter);
    slice.axis1 = eigen.vectors.col(0);
    slice.axis2 = eigen.vectors.col(1);
  }
}

void find_extents(const ClusterView& cluster, const Slicing& slicing, Slice* slices) noexcept {
  bool seen[kSliceCount] = {};
  for (std::size_t i = 0; i < cluster.size(); ++i) {
    const PointXYZI& p = cluster[i];
    const int k = slicing.slice_of(p.z);
    Slice& slice = slices[k];
    if (!slice.described()) continue;
    const Vec3f d = position(p) - slice.centroid;
    const float u = dot(slice.axis1, d);
    const float v = dot(slice.axis2, d);
    if (!seen[k]) {
      seen[k] = true;
      slice.min1 = slice.max1 = u;
      slice.min2 = slice.max2 = v;
      continue;
    }
    if (u < slice.min1) slice.min1 = u;
    if (u > slice.max1) slice.max1 = u;
    if (v < slice.min2) slice.min2 = v;
    if (v > slice.max2) slice.max2 = v;
  }
}

}  // namespace

void write_slice_extents(const ClusterView& cluster, const ClusterMoments& moments, float* out) noexcept {
  for (std::size_t i = 0; i < 2 * kSliceCount; ++i) out[i] = 0.0F;
  const Slicing slicing{moments.z_min_m, (moments.z_max_m - moments.z_min_m) / static_cast<float>(kSliceCount)};
  if (!(slicing.height_m > 0.0F)) return;  // flat cluster: every slice is empty but one
  Slice slices[kSliceCount];
  find_centroids(cluster, slicing, moments.centroid, slices);
  find_axes(cluster, slicing, slices);
  find_extents(cluster, slicing, slices);
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    if (!slices[k].described()) continue;
    out[2 * k] = slices[k].max1 - slices[k].min1;
    out[2 * k + 1] = slices[k].max2 - slices[k].min2;
  }
}

}  // namespace otl::features::detail

#pragma once
// Geometry of one cluster: centroid, axis-aligned box, minimum-area x-y rectangle (convex
// hull + rotating calipers, the reference's OpenCV convexHull + minAreaRect).  Internal.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "otl/cluster/cluster_set.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster::detail {

/// x, y, z, intensity of p as one vector: one load, and min / max / sums over points become
/// single vector instructions (SSE, NEON).
inline Eigen::Array4f lanes_of(const PointXYZI& p) noexcept {
  Eigen::Array4f v;
  std::memcpy(v.data(), &p, sizeof p);
  return v;
}

/// Caller-owned working memory of describe_cluster() for clusters of up to count points.
struct GeometryScratch {
  static std::size_t points_for(std::size_t count) noexcept;
  static std::size_t keys_for(std::size_t count) noexcept;
  Vec2f* points = nullptr;        // points_for(count) elements
  std::uint64_t* keys = nullptr;  // keys_for(count) elements
};

/// Fills c's centroid, min, max, box and height from points[indices[k]] (count >= 1).
void describe_cluster(PointView points, Span<const std::uint32_t> indices, const GeometryScratch& scratch,
                      Cluster& c) noexcept;

}  // namespace otl::cluster::detail

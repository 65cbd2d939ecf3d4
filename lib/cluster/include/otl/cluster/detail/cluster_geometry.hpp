#pragma once
// Geometry of one cluster: centroid, axis-aligned box, minimum-area x-y rectangle (convex
// hull + rotating calipers, the reference's OpenCV convexHull + minAreaRect).  Internal.

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster::detail {

/// Scratch Vec2f elements describe_cluster() needs for a cluster of count points.
std::size_t geometry_scratch_size(std::size_t count) noexcept;

/// Fills c's centroid, min, max, box and height from points[indices[k]] (count >= 1).
/// scratch holds geometry_scratch_size(indices.size()) elements.
void describe_cluster(PointView points, Span<const std::uint32_t> indices, Vec2f* scratch, Cluster& c) noexcept;

}  // namespace otl::cluster::detail

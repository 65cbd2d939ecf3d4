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

/// Minimum-area rectangle of the n points in xy (reordered in place); hull receives the
/// convex hull (room for 2n + 2 points), chunks is prefilter scratch (room for n / 4 + 4).
/// Ties keep the first hull edge.  yaw in [-pi/2, pi/2).
void min_area_rectangle(Vec2f* xy, std::size_t n, Vec2f* hull, Vec2f* chunks, Vec2f& center, float& length,
                        float& width, float& yaw_rad) noexcept;

}  // namespace otl::cluster::detail

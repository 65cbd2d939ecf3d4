#pragma once
// KITTI velodyne .bin sweeps: packed little-endian float32 records (x, y, z, reflectance),
// 16 bytes a point, no header.
//
// An empty file is a valid sweep of 0 points (callers such as `otl info` decide whether
// an empty frame is a problem).  Non-finite points are kept in place and counted, so the
// caller chooses to drop them; indices stay aligned with the file.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/error.hpp"

namespace otl::kitti {

struct PointCloud {
  std::vector<otl::PointXYZI> points;
  std::size_t non_finite = 0;  ///< points with any NaN/inf field (kept in points)
};

/// Decodes a .bin image held in memory; name is the path used in error messages.
/// Error "name: size 17 bytes is not a multiple of 16 (x, y, z, reflectance float32)".
Expected<PointCloud> parse_velodyne(const std::uint8_t* data, std::size_t size, const std::string& name);
/// Reads and decodes path.
Expected<PointCloud> read_velodyne(const std::string& path);

/// Encodes points as a .bin image (for tools that write sample data).
std::vector<std::uint8_t> encode_velodyne(const std::vector<otl::PointXYZI>& points);

}  // namespace otl::kitti

#pragma once
// Point-cloud exports other tools read: clusters with their class as ASCII PCD v0.7 (PCL's
// pcl_viewer, Open3D, CloudCompare).  Host code; the caller writes the text atomically.
//
//   # .PCD v0.7 - Point Cloud Data file format
//   VERSION 0.7
//   FIELDS x y z intensity label cluster
//   SIZE 4 4 4 4 4 4
//   TYPE F F F F I I
//   COUNT 1 1 1 1 1 1
//   WIDTH N
//   HEIGHT 1
//   VIEWPOINT 0 0 0 1 0 0 0
//   POINTS N
//   DATA ascii
//   x y z intensity label cluster      (one line per point)

#include <cstdint>
#include <string>
#include <vector>

namespace otl::report {

/// One point of an exported cloud: LiDAR-frame metres, reflectance, the class id of the
/// point's cluster (0 car, 1 pedestrian, 2 cyclist, -1 not classified) and the cluster's
/// index in its frame.
struct LabelledPoint {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  float intensity = 0.0F;
  std::int32_t label = -1;
  std::int32_t cluster = -1;
};

/// The whole PCD file (header above, floats with the fewest digits that read back to the
/// same bits, unorganised: HEIGHT 1).  Non-finite coordinates are written as "nan",
/// which PCL reads.
std::string pcd_ascii(const std::vector<LabelledPoint>& points);

}  // namespace otl::report

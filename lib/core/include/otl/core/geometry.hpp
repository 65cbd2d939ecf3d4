#pragma once
// Geometry vocabulary shared by the modules (float, fixed-size Eigen).
// Frames: LiDAR frame x forward, y left, z up (KITTI velodyne); metres, radians.

#include <cstddef>
#include <cstdint>

#include "otl/core/eigen.hpp"
#include "otl/core/span.hpp"

namespace otl {

using Vec2f = Eigen::Matrix<float, 2, 1>;
using Vec3f = Eigen::Matrix<float, 3, 1>;
using Vec4f = Eigen::Matrix<float, 4, 1>;
using Mat3f = Eigen::Matrix<float, 3, 3>;
using Mat34f = Eigen::Matrix<float, 3, 4>;
using Mat4f = Eigen::Matrix<float, 4, 4>;

/// One LiDAR return; the layout is exactly a KITTI velodyne record (4 x float32).
struct PointXYZI {
  float x = 0.0F;          ///< m
  float y = 0.0F;          ///< m
  float z = 0.0F;          ///< m
  float intensity = 0.0F;  ///< reflectance, KITTI: [0, 1]
};
static_assert(sizeof(PointXYZI) == 16, "PointXYZI must match the 16-byte KITTI record");

/// Views over caller-owned point arrays.
using PointView = Span<const PointXYZI>;
using MutablePointView = Span<PointXYZI>;

/// True when x, y, z and intensity are all finite.
bool is_finite(const PointXYZI& p) noexcept;

/// Oriented 3D box: centre, size along its own axes, yaw about +z.
struct Box3 {
  Vec3f center = Vec3f::Zero();  ///< m
  Vec3f size = Vec3f::Zero();    ///< m: length (along heading), width, height
  float yaw_rad = 0.0F;          ///< heading of the length axis from +x, counter-clockwise

  /// The 8 corners; bit 0 of the index picks -/+ length, bit 1 width, bit 2 height.
  void corners(Vec3f out[8]) const noexcept;
  /// Volume, m^3.
  float volume() const noexcept { return size.x() * size.y() * size.z(); }
};

/// Axis-aligned 2D box in pixels (or any planar unit): [x1, x2] x [y1, y2].
struct Box2 {
  float x1 = 0.0F;
  float y1 = 0.0F;
  float x2 = 0.0F;
  float y2 = 0.0F;

  float width() const noexcept { return x2 > x1 ? x2 - x1 : 0.0F; }
  float height() const noexcept { return y2 > y1 ? y2 - y1 : 0.0F; }
  float area() const noexcept { return width() * height(); }
  bool valid() const noexcept;  ///< finite and x1 <= x2, y1 <= y2
};

/// Intersection over union of two boxes; 0 when either is empty or they do not overlap.
float iou(const Box2& a, const Box2& b) noexcept;
/// Intersection of two boxes (an empty box when they do not overlap).
Box2 intersection(const Box2& a, const Box2& b) noexcept;

/// Rigid transform p' = R p + t.
struct RigidTransform {
  Mat3f rotation = Mat3f::Identity();
  Vec3f translation = Vec3f::Zero();

  Vec3f apply(const Vec3f& p) const noexcept { return rotation * p + translation; }
  RigidTransform inverse() const noexcept;
  /// (this * other).apply(p) == this->apply(other.apply(p)).
  RigidTransform operator*(const RigidTransform& other) const noexcept;
  Mat4f matrix() const noexcept;
  static RigidTransform from_matrix(const Mat34f& m) noexcept;
};

/// A 3x4 pinhole projection (KITTI P2 combined with rectification and velo->cam).
struct Projection {
  Mat34f matrix = Mat34f::Zero();

  /// Pixel of point p; false (pixel untouched) when p is not in front of the camera,
  /// i.e. the homogeneous depth w is <= min_depth (m).
  bool project(const Vec3f& p, Vec2f& pixel, float min_depth = 1e-3F) const noexcept;
};

}  // namespace otl

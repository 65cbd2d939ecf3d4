#include "otl/core/geometry.hpp"

#include <cmath>

namespace otl {

bool is_finite(const PointXYZI& p) noexcept {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
}

void Box3::corners(Vec3f out[8]) const noexcept {
  const float c = std::cos(yaw_rad);
  const float s = std::sin(yaw_rad);
  for (int i = 0; i < 8; ++i) {
    const float l = ((i & 1) != 0 ? 0.5F : -0.5F) * size.x();
    const float w = ((i & 2) != 0 ? 0.5F : -0.5F) * size.y();
    const float h = ((i & 4) != 0 ? 0.5F : -0.5F) * size.z();
    out[i] = center + Vec3f(c * l - s * w, s * l + c * w, h);
  }
}

bool Box2::valid() const noexcept {
  return std::isfinite(x1) && std::isfinite(y1) && std::isfinite(x2) && std::isfinite(y2) && x1 <= x2 && y1 <= y2;
}

Box2 intersection(const Box2& a, const Box2& b) noexcept {
  Box2 out;
  out.x1 = a.x1 > b.x1 ? a.x1 : b.x1;
  out.y1 = a.y1 > b.y1 ? a.y1 : b.y1;
  out.x2 = a.x2 < b.x2 ? a.x2 : b.x2;
  out.y2 = a.y2 < b.y2 ? a.y2 : b.y2;
  if (out.x2 < out.x1 || out.y2 < out.y1) return Box2{};
  return out;
}

float iou(const Box2& a, const Box2& b) noexcept {
  if (!a.valid() || !b.valid()) return 0.0F;
  const float inter = intersection(a, b).area();
  const float uni = a.area() + b.area() - inter;
  return uni > 0.0F ? inter / uni : 0.0F;
}

RigidTransform RigidTransform::inverse() const noexcept {
  RigidTransform out;
  out.rotation = rotation.transpose();
  out.translation = -(out.rotation * translation);
  return out;
}

RigidTransform RigidTransform::operator*(const RigidTransform& other) const noexcept {
  RigidTransform out;
  out.rotation = rotation * other.rotation;
  out.translation = rotation * other.translation + translation;
  return out;
}

Mat4f RigidTransform::matrix() const noexcept {
  Mat4f m = Mat4f::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

RigidTransform RigidTransform::from_matrix(const Mat34f& m) noexcept {
  RigidTransform out;
  out.rotation = m.leftCols<3>();
  out.translation = m.col(3);
  return out;
}

bool Projection::project(const Vec3f& p, Vec2f& pixel, float min_depth) const noexcept {
  const Vec3f h = matrix.leftCols<3>() * p + matrix.col(3);
  if (!(h.z() > min_depth)) return false;
  pixel = Vec2f(h.x() / h.z(), h.y() / h.z());
  return true;
}

}  // namespace otl

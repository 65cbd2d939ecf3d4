#include "otl/label/camera.hpp"

#include <cmath>

namespace otl::label {
namespace {

constexpr float kOrthonormalTolerance = 1e-3F;
/// Homogeneous depths at or below this are treated as "at the camera centre" (not projectable).
constexpr float kMinHomogeneousDepth = 1e-6F;

template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) return false;
    }
  }
  return true;
}

bool box_finite(const Box3& box) noexcept {
  return all_finite(box.center) && all_finite(box.size) && std::isfinite(box.yaw_rad);
}

/// Running bounding rectangle of projected points.
struct PixelBounds {
  float u_min = INFINITY;
  float v_min = INFINITY;
  float u_max = -INFINITY;
  float v_max = -INFINITY;
  bool any = false;

  void add(float u, float v) noexcept {
    u_min = u < u_min ? u : u_min;
    v_min = v < v_min ? v : v_min;
    u_max = u > u_max ? u : u_max;
    v_max = v > v_max ? v : v_max;
    any = true;
  }
};

/// Projects a camera-frame point with z >= near; false when the homogeneous depth is ~0.
bool add_projection(const Mat34f& p, const Vec3f& camera_point, PixelBounds& bounds) noexcept {
  const Vec3f h = p.leftCols<3>() * camera_point + p.col(3);
  if (!(h.z() > kMinHomogeneousDepth)) return false;
  bounds.add(h.x() / h.z(), h.y() / h.z());
  return true;
}

float clamp(float v, float lo, float hi) noexcept { return v < lo ? lo : (v > hi ? hi : v); }

// The 12 edges of Box3::corners(): corner indices differing in exactly one bit.
constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                               {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

}  // namespace

Status CameraModel::validate() const noexcept {
  if (!all_finite(velo_to_camera.rotation) || !all_finite(velo_to_camera.translation) || !all_finite(projection) ||
      !std::isfinite(image_width_px) || !std::isfinite(image_height_px)) {
    return Status::invalid_config;
  }
  const Mat3f& r = velo_to_camera.rotation;
  if (!(((r * r.transpose()) - Mat3f::Identity()).cwiseAbs().maxCoeff() <= kOrthonormalTolerance)) {
    return Status::invalid_config;
  }
  // Only a homogeneous depth of the form s z + t lets the near plane z = near bound it.
  if (projection(2, 0) != 0.0F || projection(2, 1) != 0.0F || !(projection(2, 2) > 0.0F)) {
    return Status::invalid_config;
  }
  if (!(image_width_px > 0.0F) || !(image_height_px > 0.0F)) return Status::invalid_config;
  return Status::ok;
}

BoxVisibility project_box_visibility(const Box3& box, const CameraModel& camera, float near_plane_m,
                                     Box2& out) noexcept {
  if (!box_finite(box) || !std::isfinite(near_plane_m) || !(near_plane_m > 0.0F)) return BoxVisibility::non_finite;
  Vec3f corners[8];
  box.corners(corners);
  for (Vec3f& c : corners) c = camera.velo_to_camera.apply(c);

  PixelBounds bounds;
  bool projectable = true;
  for (const Vec3f& c : corners) {
    if (c.z() >= near_plane_m) projectable &= add_projection(camera.projection, c, bounds);
  }
  for (const auto& edge : kEdges) {
    const Vec3f& a = corners[edge[0]];
    const Vec3f& b = corners[edge[1]];
    const bool a_front = a.z() >= near_plane_m;
    const bool b_front = b.z() >= near_plane_m;
    if (a_front == b_front) continue;
    // The edge crosses the plane: add the crossing point.
    const float t = (near_plane_m - a.z()) / (b.z() - a.z());
    Vec3f crossing = a + t * (b - a);
    crossing.z() = near_plane_m;
    projectable &= add_projection(camera.projection, crossing, bounds);
  }
  if (!bounds.any) return BoxVisibility::behind_camera;
  if (!projectable) return BoxVisibility::behind_camera;

  Box2 rect;
  rect.x1 = clamp(bounds.u_min, 0.0F, camera.image_width_px);
  rect.x2 = clamp(bounds.u_max, 0.0F, camera.image_width_px);
  rect.y1 = clamp(bounds.v_min, 0.0F, camera.image_height_px);
  rect.y2 = clamp(bounds.v_max, 0.0F, camera.image_height_px);
  if (!(rect.x2 > rect.x1) || !(rect.y2 > rect.y1)) return BoxVisibility::outside_image;
  out = rect;
  return BoxVisibility::in_image;
}

bool project_box(const Box3& box, const CameraModel& camera, float near_plane_m, Box2& out) noexcept {
  return project_box_visibility(box, camera, near_plane_m, out) == BoxVisibility::in_image;
}

Box3 reference_box(const Vec3f& centroid, const Vec3f& size) noexcept {
  Box3 box;
  box.center = centroid;
  box.size = size;
  box.yaw_rad = 0.0F;
  return box;
}

bool project_reference_box(const Vec3f& centroid, const Vec3f& size, const CameraModel& camera, float near_plane_m,
                           Box2& out) noexcept {
  return project_box(reference_box(centroid, size), camera, near_plane_m, out);
}

}  // namespace otl::label

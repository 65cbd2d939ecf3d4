#pragma once
// Camera model and 3D box -> image rectangle projection for the annotator
// (docs/design/label.md; the reference's missing depth check and image clipping fixed, Q6).
//
// Frames: a Box3 lives in the LiDAR frame (x forward, y left, z up).  velo_to_camera takes it
// to the rectified camera frame (x right, y down, z forward); projection (KITTI P2) takes a
// rectified-camera point to homogeneous pixels.

#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/status.hpp"

namespace otl::label {

struct CameraModel {
  /// LiDAR -> rectified camera (KITTI: R0_rect * Tr_velo_to_cam), z forward.
  RigidTransform velo_to_camera;
  /// Rectified camera -> homogeneous pixels (KITTI P2).  Its third row must be (0, 0, s, t)
  /// with s > 0, as for every KITTI P matrix: the homogeneous depth is then s z + t.
  Mat34f projection = Mat34f::Zero();
  float image_width_px = 1242.0F;   ///< pixels, > 0
  float image_height_px = 375.0F;   ///< pixels, > 0

  /// invalid_config when a value is not finite, the rotation is not orthonormal (1e-3),
  /// the projection's third row is not (0, 0, s > 0, t), or the image size is not positive.
  Status validate() const noexcept;
};

/// Where a projected box ended up.
enum class BoxVisibility : std::uint8_t {
  in_image,        ///< a non-empty rectangle inside the image
  behind_camera,   ///< no part of the box lies at z >= near plane
  outside_image,   ///< in front of the camera but its rectangle misses the image (or is empty)
  non_finite,      ///< the box (centre, size or yaw) is not finite
};

/// Projects box into the image of camera.  The 8 corners are taken to the camera frame; each
/// of the 12 edges is clipped against the near plane z = near_plane_m (the part with
/// z >= near is kept: a box partly behind the camera is clipped, not mirrored); the kept
/// corners and edge/plane intersections are projected and their bounding rectangle is
/// clipped to [0, width] x [0, height].  Because the box is convex this is exactly the
/// bounding rectangle of the projection of the box's part in front of the near plane.
/// out is written only for in_image.  near_plane_m must be > 0 and finite (else non_finite).
BoxVisibility project_box_visibility(const Box3& box, const CameraModel& camera, float near_plane_m,
                                     Box2& out) noexcept;

/// project_box_visibility(...) == BoxVisibility::in_image.
bool project_box(const Box3& box, const CameraModel& camera, float near_plane_m, Box2& out) noexcept;

/// The reference's box (docs/design/label.md, Q6): centred on the cluster centroid (not the box
/// centre), axis-aligned (yaw 0) although size holds the rotated rectangle's dimensions.
Box3 reference_box(const Vec3f& centroid, const Vec3f& size) noexcept;

/// project_box(reference_box(centroid, size), ...).
bool project_reference_box(const Vec3f& centroid, const Vec3f& size, const CameraModel& camera, float near_plane_m,
                           Box2& out) noexcept;

}  // namespace otl::label

#pragma once
// KITTI calibration in its three layouts, stored in double (host only) with conversions to
// the float core types.
//
//   object benchmark  calib/000000.txt  P0: .. P3:, R0_rect:, Tr_velo_to_cam:, Tr_imu_to_velo:
//   tracking          calib/0000.txt    P0: .. P3:, R_rect, Tr_velo_cam, Tr_imu_velo (no colons)
//   raw drive         <date>/calib_cam_to_cam.txt  (P_rect_00..03, R_rect_00),
//                     calib_velo_to_cam.txt (R:, T:), calib_imu_to_velo.txt (R:, T:)
//
// Required: P2, the rectifying rotation and velo->cam; P0, P1, P3 and imu->velo are kept when
// present.  Errors: "path: missing key P2", "path:3: P2 has 11 values, expected 12",
// "path:3: P2 value 4: 'abc' is not a finite number", "path:5: duplicate key R_rect
// (first on line 2)".

#include <array>
#include <string>
#include <string_view>

#include "otl/core/geometry.hpp"
#include "otl/kitti/error.hpp"

namespace otl::kitti {

using Mat34d = Eigen::Matrix<double, 3, 4>;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;

struct Calibration {
  std::array<Mat34d, 4> projection{Mat34d::Zero(), Mat34d::Zero(), Mat34d::Zero(), Mat34d::Zero()};  ///< P0..P3 (rectified)
  std::array<bool, 4> has_projection{};
  Mat3d rect_rotation = Mat3d::Identity();  ///< R0_rect / R_rect / R_rect_00: camera 0 -> rectified camera 0
  Mat4d velo_to_cam = Mat4d::Identity();    ///< Tr_velo_to_cam: velodyne -> (unrectified) camera 0
  Mat4d imu_to_velo = Mat4d::Identity();    ///< Tr_imu_to_velo, valid when has_imu_to_velo
  bool has_imu_to_velo = false;

  /// velodyne -> rectified camera 0, R_rect * Tr_velo_cam (4x4).
  Mat4d velo_to_rect_matrix() const;
  /// rectified camera 0 -> velodyne, the inverse of velo_to_rect_matrix().
  Mat4d rect_to_velo_matrix() const;
  /// Velodyne point -> image_02 pixel: P2 * R_rect * Tr_velo_cam.
  otl::Projection velo_to_image() const;
  otl::RigidTransform velo_to_rect() const;
  otl::RigidTransform rect_to_velo() const;
};

/// Object or tracking layout (detected per key); name is used in error messages.
Expected<Calibration> parse_calibration(std::string_view text, const std::string& name);
Expected<Calibration> read_calibration(const std::string& path);

/// One text file of a raw-drive calibration, with the name used in its errors.
struct NamedText {
  std::string_view text;
  std::string name;
};
/// Raw drive layout; imu_to_velo may have empty text and name (then has_imu_to_velo = false).
Expected<Calibration> parse_raw_calibration(const NamedText& cam_to_cam, const NamedText& velo_to_cam,
                                            const NamedText& imu_to_velo);
/// dir is a raw date directory (holding calib_cam_to_cam.txt) or a drive directory inside one.
/// calib_imu_to_velo.txt is optional.
Expected<Calibration> read_raw_calibration(const std::string& dir);

/// Writes the tracking layout (P0..P3, R_rect, Tr_velo_cam, Tr_imu_velo).
std::string format_tracking_calibration(const Calibration& calibration);

}  // namespace otl::kitti

#pragma once
// GPS/IMU (OXTS) records and raw-drive timestamps.
//
//   tracking  oxts/0000.txt           one line of 30 values per frame (line i = frame i)
//   raw       oxts/data/0000000000.txt  one such line per file
//   raw       */timestamps.txt        "2011-09-26 13:02:25.964389445" a line
//
// Errors: "path:4: 29 values, expected 30", "path:4: value 7: 'x' is not a finite number",
// "path:2: bad timestamp '2011-09-26 13:02' (expected YYYY-MM-DD HH:MM:SS.fraction)".

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/error.hpp"

namespace otl::kitti {

struct OxtsRecord {
  static constexpr std::size_t kValueCount = 30;
  /// lat lon alt roll pitch yaw vn ve vf vl vu ax ay az af al au wx wy wz wf wl wu posacc
  /// velacc navstat numsats posmode velmode orimode (KITTI devkit order).
  std::array<double, kValueCount> values{};

  double latitude_deg() const noexcept { return values[0]; }
  double longitude_deg() const noexcept { return values[1]; }
  double altitude_m() const noexcept { return values[2]; }
  double roll_rad() const noexcept { return values[3]; }
  double pitch_rad() const noexcept { return values[4]; }
  double yaw_rad() const noexcept { return values[5]; }
  double forward_speed_mps() const noexcept { return values[8]; }
};

Expected<std::vector<OxtsRecord>> parse_oxts(std::string_view text, const std::string& name);
Expected<std::vector<OxtsRecord>> read_oxts(const std::string& path);

/// Seconds since 1970-01-01 00:00 (UTC as written; KITTI does not store a zone).
Expected<std::vector<double>> parse_timestamps(std::string_view text, const std::string& name);
Expected<std::vector<double>> read_timestamps(const std::string& path);

/// Velodyne -> world pose of every record (KITTI devkit: Mercator projection at the first
/// record's latitude, yaw-pitch-roll attitude, through calib.imu_to_velo), expressed
/// relative to the pose of record `origin`, so that pose[origin] is the identity.  Empty
/// when origin is not a record.
std::vector<RigidTransform> velodyne_poses(const std::vector<OxtsRecord>& oxts, const Calibration& calib,
                                           std::size_t origin);

/// "%.15g" of the 30 values, space separated, with a newline (for sample writers).
std::string format_oxts(const OxtsRecord& record);

}  // namespace otl::kitti

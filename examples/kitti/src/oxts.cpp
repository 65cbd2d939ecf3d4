#include "otl/kitti/oxts.hpp"

#include <cmath>
#include <cstdio>

#include "text.hpp"

namespace otl::kitti {
namespace {

/// Days from 1970-01-01 to the given civil date (H. Hinnant's days_from_civil).
long long days_from_civil(long long year, unsigned month, unsigned day) {
  year -= month <= 2 ? 1 : 0;
  const long long era = (year >= 0 ? year : year - 399) / 400;
  const auto year_of_era = static_cast<unsigned>(year - era * 400);
  const unsigned day_of_year = (153U * (month > 2 ? month - 3U : month + 9U) + 2U) / 5U + day - 1U;
  const unsigned day_of_era = year_of_era * 365U + year_of_era / 4U - year_of_era / 100U + day_of_year;
  return era * 146097LL + static_cast<long long>(day_of_era) - 719468LL;
}

/// Integer field text[begin, begin + width) within [lo, hi].
bool digits(std::string_view text, std::size_t begin, std::size_t width, int lo, int hi, int& out) {
  if (begin + width > text.size()) return false;
  int value = 0;
  for (std::size_t i = begin; i < begin + width; ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    value = value * 10 + (text[i] - '0');
  }
  out = value;
  return value >= lo && value <= hi;
}

/// "YYYY-MM-DD HH:MM:SS[.fraction]" -> seconds; false when malformed.
bool parse_timestamp(std::string_view text, double& seconds) {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  const bool fields = digits(text, 0, 4, 0, 9999, year) && text.size() > 4 && text[4] == '-' &&
                      digits(text, 5, 2, 1, 12, month) && text.size() > 7 && text[7] == '-' &&
                      digits(text, 8, 2, 1, 31, day) && text.size() > 10 && text[10] == ' ' &&
                      digits(text, 11, 2, 0, 23, hour) && text.size() > 13 && text[13] == ':' &&
                      digits(text, 14, 2, 0, 59, minute) && text.size() > 16 && text[16] == ':' &&
                      digits(text, 17, 2, 0, 60, second);
  if (!fields) return false;
  double fraction = 0.0;
  if (text.size() > 19) {
    const std::string_view rest = text.substr(19);
    if (rest[0] != '.' || rest.size() < 2 || rest.size() > 19) return false;
    double scale = 0.1;
    for (std::size_t i = 1; i < rest.size(); ++i) {
      if (rest[i] < '0' || rest[i] > '9') return false;
      fraction += scale * (rest[i] - '0');
      scale /= 10.0;
    }
  }
  const long long days = days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  const long long whole = days * 86400LL + hour * 3600LL + minute * 60LL + second;
  seconds = static_cast<double>(whole) + fraction;
  return true;
}

}  // namespace

Expected<std::vector<OxtsRecord>> parse_oxts(std::string_view text, const std::string& name) {
  std::vector<OxtsRecord> records;
  for (const detail::TextLine& line : detail::non_blank_lines(text)) {
    detail::ColumnReader columns(name, line.number, detail::split_blanks(line.text));
    if (columns.size() != OxtsRecord::kValueCount) {
      return columns.error(std::to_string(columns.size()) + " values, expected " +
                           std::to_string(OxtsRecord::kValueCount));
    }
    OxtsRecord record;
    if (!columns.next_n(record.values.data(), record.values.size(), "oxts")) return columns.last_error();
    records.push_back(record);
  }
  return records;
}

Expected<std::vector<OxtsRecord>> read_oxts(const std::string& path) { return detail::read_and_parse(path, parse_oxts); }

Expected<std::vector<double>> parse_timestamps(std::string_view text, const std::string& name) {
  std::vector<double> seconds;
  for (const detail::TextLine& line : detail::non_blank_lines(text)) {
    double value = 0.0;
    if (!parse_timestamp(line.text, value)) {
      return error_at(name, line.number,
                      "bad timestamp " + detail::quoted(line.text) + " (expected YYYY-MM-DD HH:MM:SS.fraction)");
    }
    seconds.push_back(value);
  }
  return seconds;
}

Expected<std::vector<double>> read_timestamps(const std::string& path) { return detail::read_and_parse(path, parse_timestamps); }

std::string format_oxts(const OxtsRecord& record) {
  std::string out;
  char number[40];
  for (std::size_t i = 0; i < record.values.size(); ++i) {
    std::snprintf(number, sizeof(number), i == 0 ? "%.15g" : " %.15g", record.values[i]);
    out += number;
  }
  out += '\n';
  return out;
}

std::vector<RigidTransform> velodyne_poses(const std::vector<OxtsRecord>& oxts, const Calibration& calib,
                                           std::size_t origin) {
  std::vector<RigidTransform> poses;
  if (origin >= oxts.size()) return poses;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  constexpr double kEarthRadiusM = 6378137.0;
  const Mat4d imu_from_velo = calib.imu_to_velo.inverse();
  const double scale = std::cos(oxts.front().latitude_deg() * kDeg);
  std::vector<Mat4d> velo_world;
  velo_world.reserve(oxts.size());
  for (const OxtsRecord& r : oxts) {
    Mat4d imu = Mat4d::Identity();
    imu(0, 3) = scale * r.longitude_deg() * kDeg * kEarthRadiusM;
    imu(1, 3) = scale * kEarthRadiusM * std::log(std::tan((90.0 + r.latitude_deg()) * kDeg / 2.0));
    imu(2, 3) = r.altitude_m();
    imu.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(r.yaw_rad(), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(r.pitch_rad(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(r.roll_rad(), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    velo_world.push_back(imu * imu_from_velo);
  }
  const Mat4d world_to_origin = velo_world[origin].inverse();
  poses.reserve(velo_world.size());
  for (const Mat4d& t : velo_world) {
    poses.push_back(RigidTransform::from_matrix((world_to_origin * t).topRows<3>().cast<float>()));
  }
  return poses;
}

}  // namespace otl::kitti

#include "otl/kitti/calibration.hpp"

#include <cstdio>
#include <map>
#include <vector>

#include "files.hpp"
#include "text.hpp"

namespace otl::kitti {
namespace {

using detail::parse_number;
using detail::TextLine;

struct KeyLine {
  std::size_t line = 0;
  std::vector<std::string_view> values;
};

/// "key[:] value value ..." lines of one file; values stay text until a key is asked for,
/// so lines nobody needs (calib_time: 15-Mar-2012 11:37:16) never fail.
class KeyValueFile {
 public:
  static Expected<KeyValueFile> parse(std::string_view text, const std::string& name) {
    KeyValueFile file;
    file.name_ = name;
    for (const TextLine& line : detail::non_blank_lines(text)) {
      std::vector<std::string_view> tokens = detail::split_blanks(line.text);
      std::string key(tokens.front());
      if (key.size() > 1 && key.back() == ':') key.pop_back();
      const auto found = file.keys_.find(key);
      if (found != file.keys_.end()) {
        return error_at(name, line.number,
                        "duplicate key " + detail::quoted(key) + " (first on line " +
                            std::to_string(found->second.line) + ")");
      }
      tokens.erase(tokens.begin());
      file.keys_.emplace(std::move(key), KeyLine{line.number, std::move(tokens)});
    }
    return file;
  }

  bool has(const std::string& key) const { return keys_.count(key) != 0; }

  /// The first of keys present, or nullptr.
  const std::string* find_any(const std::vector<std::string>& keys) const {
    for (const std::string& key : keys) {
      if (has(key)) return &key;
    }
    return nullptr;
  }

  /// Reads key as a row-major rows x cols matrix.
  template <int Rows, int Cols>
  bool matrix(const std::string& key, Eigen::Matrix<double, Rows, Cols>& out, Error& error) const {
    const auto found = keys_.find(key);
    if (found == keys_.end()) {
      error = error_at(name_, 0, "missing key " + key);
      return false;
    }
    const KeyLine& entry = found->second;
    const std::size_t expected = static_cast<std::size_t>(Rows) * static_cast<std::size_t>(Cols);
    if (entry.values.size() != expected) {
      error = error_at(name_, entry.line,
                       key + " has " + std::to_string(entry.values.size()) + " values, expected " +
                           std::to_string(expected));
      return false;
    }
    for (std::size_t i = 0; i < expected; ++i) {
      double value = 0.0;
      if (!parse_number(entry.values[i], value)) {
        error = error_at(name_, entry.line,
                         key + " value " + std::to_string(i + 1) + ": " + detail::quoted(entry.values[i]) +
                             " is not a finite number");
        return false;
      }
      out(static_cast<Eigen::Index>(i) / Cols, static_cast<Eigen::Index>(i) % Cols) = value;
    }
    return true;
  }

  /// Reads the first of keys present; "missing key A (or B)" when none is.
  template <int Rows, int Cols>
  bool matrix_any(const std::vector<std::string>& keys, Eigen::Matrix<double, Rows, Cols>& out, Error& error) const {
    const std::string* key = find_any(keys);
    if (key != nullptr) return matrix(*key, out, error);
    std::string names = keys.front();
    for (std::size_t i = 1; i < keys.size(); ++i) names += (i == 1 ? " (or " : ", ") + keys[i];
    error = error_at(name_, 0, "missing key " + names + (keys.size() > 1 ? ")" : ""));
    return false;
  }

  /// A 4x4 rigid transform from a 12-value key (3x4) ...
  bool transform(const std::vector<std::string>& keys, Mat4d& out, Error& error) const {
    Mat34d top;
    if (!matrix_any(keys, top, error)) return false;
    out = Mat4d::Identity();
    out.topRows<3>() = top;
    return true;
  }
  /// ... or from a 9-value R and a 3-value T key (raw velo_to_cam, imu_to_velo).
  bool transform_rt(Mat4d& out, Error& error) const {
    Mat3d rotation;
    Eigen::Vector3d translation;
    if (!matrix("R", rotation, error) || !matrix("T", translation, error)) return false;
    out = Mat4d::Identity();
    out.topLeftCorner<3, 3>() = rotation;
    out.topRightCorner<3, 1>() = translation;
    return true;
  }

 private:
  std::string name_;
  std::map<std::string, KeyLine> keys_;
};

/// P0..P3 under the given key prefix ("P" + "0:" or "P_rect_0" + "0"); P2 is required.
bool read_projections(const KeyValueFile& file, const std::string& prefix, Calibration& out, Error& error) {
  for (std::size_t camera = 0; camera < out.projection.size(); ++camera) {
    const std::string key = prefix + std::to_string(camera);
    if (camera != 2 && !file.has(key)) continue;
    if (!file.matrix(key, out.projection[camera], error)) return false;
    out.has_projection[camera] = true;
  }
  return true;
}

Mat4d homogeneous(const Mat3d& rotation) {
  Mat4d out = Mat4d::Identity();
  out.topLeftCorner<3, 3>() = rotation;
  return out;
}

otl::RigidTransform to_rigid(const Mat4d& m) {
  return otl::RigidTransform::from_matrix(m.topRows<3>().cast<float>());
}

void append_row_major(std::string& out, const std::string& key, const double* values, std::size_t count) {
  out += key;
  char number[32];
  for (std::size_t i = 0; i < count; ++i) {
    std::snprintf(number, sizeof(number), " %.12e", values[i]);
    out += number;
  }
  out += '\n';
}

template <int Rows, int Cols>
void append_matrix(std::string& out, const std::string& key, const Eigen::Matrix<double, Rows, Cols>& m) {
  const Eigen::Matrix<double, Rows, Cols, (Rows > 1 && Cols > 1) ? Eigen::RowMajor : Eigen::ColMajor> row_major = m;
  append_row_major(out, key, row_major.data(), static_cast<std::size_t>(Rows * Cols));
}

}  // namespace

Mat4d Calibration::velo_to_rect_matrix() const { return homogeneous(rect_rotation) * velo_to_cam; }
Mat4d Calibration::rect_to_velo_matrix() const { return velo_to_rect_matrix().inverse(); }

otl::Projection Calibration::velo_to_image() const {
  otl::Projection out;
  out.matrix = (projection[2] * velo_to_rect_matrix()).cast<float>();
  return out;
}

otl::RigidTransform Calibration::velo_to_rect() const { return to_rigid(velo_to_rect_matrix()); }
otl::RigidTransform Calibration::rect_to_velo() const { return to_rigid(rect_to_velo_matrix()); }

Expected<Calibration> parse_calibration(std::string_view text, const std::string& name) {
  auto file = KeyValueFile::parse(text, name);
  if (!file) return file.error();
  const KeyValueFile& keys = file.value();
  Calibration out;
  Error error;
  if (!read_projections(keys, "P", out, error) ||
      !keys.matrix_any({"R0_rect", "R_rect"}, out.rect_rotation, error) ||
      !keys.transform({"Tr_velo_to_cam", "Tr_velo_cam"}, out.velo_to_cam, error)) {
    return error;
  }
  if (keys.find_any({"Tr_imu_to_velo", "Tr_imu_velo"}) != nullptr) {
    if (!keys.transform({"Tr_imu_to_velo", "Tr_imu_velo"}, out.imu_to_velo, error)) return error;
    out.has_imu_to_velo = true;
  }
  return out;
}

Expected<Calibration> read_calibration(const std::string& path) {
  return detail::read_and_parse(path, parse_calibration);
}

Expected<Calibration> parse_raw_calibration(const NamedText& cam_to_cam, const NamedText& velo_to_cam,
                                            const NamedText& imu_to_velo) {
  auto cam = KeyValueFile::parse(cam_to_cam.text, cam_to_cam.name);
  if (!cam) return cam.error();
  auto velo = KeyValueFile::parse(velo_to_cam.text, velo_to_cam.name);
  if (!velo) return velo.error();
  Calibration out;
  Error error;
  if (!read_projections(cam.value(), "P_rect_0", out, error) ||
      !cam.value().matrix("R_rect_00", out.rect_rotation, error) ||
      !velo.value().transform_rt(out.velo_to_cam, error)) {
    return error;
  }
  if (!imu_to_velo.name.empty()) {
    auto imu = KeyValueFile::parse(imu_to_velo.text, imu_to_velo.name);
    if (!imu) return imu.error();
    if (!imu.value().transform_rt(out.imu_to_velo, error)) return error;
    out.has_imu_to_velo = true;
  }
  return out;
}

Expected<Calibration> read_raw_calibration(const std::string& dir) {
  using detail::join;
  const std::string base = detail::is_regular_file(join(dir, "calib_cam_to_cam.txt")) ? dir : detail::parent_directory(dir);
  const std::string cam_path = join(base, "calib_cam_to_cam.txt");
  const std::string velo_path = join(base, "calib_velo_to_cam.txt");
  const std::string imu_path = join(base, "calib_imu_to_velo.txt");
  auto cam = detail::read_text_file(cam_path);
  if (!cam) return cam.error();
  auto velo = detail::read_text_file(velo_path);
  if (!velo) return velo.error();
  Expected<std::string> imu = std::string();
  NamedText imu_named;
  if (detail::is_regular_file(imu_path)) {
    imu = detail::read_text_file(imu_path);
    if (!imu) return imu.error();
    imu_named = NamedText{imu.value(), imu_path};
  }
  return parse_raw_calibration(NamedText{cam.value(), cam_path}, NamedText{velo.value(), velo_path}, imu_named);
}

std::string format_tracking_calibration(const Calibration& calibration) {
  std::string out;
  for (std::size_t camera = 0; camera < calibration.projection.size(); ++camera) {
    append_matrix(out, "P" + std::to_string(camera) + ":", calibration.projection[camera]);
  }
  append_matrix(out, "R_rect", calibration.rect_rotation);
  append_matrix(out, "Tr_velo_cam", Mat34d(calibration.velo_to_cam.topRows<3>()));
  append_matrix(out, "Tr_imu_velo", Mat34d(calibration.imu_to_velo.topRows<3>()));
  return out;
}

}  // namespace otl::kitti

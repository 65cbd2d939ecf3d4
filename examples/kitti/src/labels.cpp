#include "otl/kitti/labels.hpp"

#include <cmath>
#include <cstdio>

#include "otl/kitti/label_input.hpp"
#include "otl/label/camera.hpp"
#include "text.hpp"

namespace otl::kitti {
namespace {

constexpr const char* kTypeNames[kObjectTypeCount] = {"Car",     "Van",  "Truck", "Pedestrian", "Person_sitting",
                                                       "Cyclist", "Tram", "Misc",  "DontCare"};
constexpr std::size_t kObjectColumns = 15;

/// The 15 object columns starting at the reader's position.
bool read_object_columns(detail::ColumnReader& columns, Label& out, Error& error) {
  const std::string_view type = columns.next_text();
  if (!parse_object_type(type, out.type)) {
    error = columns.error("unknown object type " + detail::quoted(type));
    return false;
  }
  float box[4] = {};
  double dimensions[3] = {};
  double location[3] = {};
  const bool ok = columns.next(out.truncated, "truncated") && columns.next(out.occluded, "occluded") &&
                  columns.next(out.alpha, "alpha") && columns.next_n(box, 4, "bbox") &&
                  columns.next_n(dimensions, 3, "dimensions") && columns.next_n(location, 3, "location") &&
                  columns.next(out.rotation_y, "rotation_y");
  if (!ok) {
    error = columns.last_error();
    return false;
  }
  out.box2 = otl::Box2{box[0], box[1], box[2], box[3]};
  out.dimensions = Eigen::Vector3d(dimensions[0], dimensions[1], dimensions[2]);
  out.location = Eigen::Vector3d(location[0], location[1], location[2]);
  return true;
}

/// What a line of the wrong column count looks like when it is the other KITTI label layout
/// (a label_2 line where label_02 is read, or the reverse), else "".
std::string other_layout(const detail::ColumnReader& columns, std::size_t leading_columns) {
  const std::size_t n = columns.size();
  ObjectType type = ObjectType::dont_care;
  if (leading_columns != 0 && (n == kObjectColumns || n == kObjectColumns + 1) &&
      parse_object_type(columns.text_at(0), type)) {
    return ": looks like a KITTI object label_2 file (" + std::to_string(n) +
           " columns: type first, no frame and track id); a tracking label file has 17 (18 with a score)";
  }
  if (leading_columns == 0 && (n == kObjectColumns + 2 || n == kObjectColumns + 3) && n > 2 &&
      parse_object_type(columns.text_at(2), type)) {
    return ": looks like a KITTI tracking label_02 file (" + std::to_string(n) +
           " columns: frame and track id first); an object label_2 file has 15 (16 with a score)";
  }
  return std::string();
}

/// Parses every line with leading_columns (0 object, 2 tracking) before the object columns.
Expected<std::vector<Label>> parse_labels(std::string_view text, const std::string& name, std::size_t leading_columns) {
  std::vector<Label> labels;
  const std::size_t columns_min = leading_columns + kObjectColumns;
  for (const detail::TextLine& line : detail::non_blank_lines(text)) {
    detail::ColumnReader columns(name, line.number, detail::split_blanks(line.text));
    if (columns.size() != columns_min && columns.size() != columns_min + 1) {
      return columns.error(std::to_string(columns.size()) + " columns, expected " + std::to_string(columns_min) +
                           " or " + std::to_string(columns_min + 1) + other_layout(columns, leading_columns));
    }
    Label label;
    label.line = line.number;
    Error error;
    if (leading_columns != 0) {
      if (!columns.next(label.frame, "frame") || !columns.next(label.track_id, "track_id")) return columns.last_error();
      if (label.frame < 0) return columns.error("column 1 (frame): negative frame " + std::to_string(label.frame));
    }
    if (!read_object_columns(columns, label, error)) return error;
    if (columns.size() == columns_min + 1) {
      if (!columns.next(label.score, "score")) return columns.last_error();
      label.has_score = true;
    }
    labels.push_back(label);
  }
  return labels;
}

/// Heading direction of the length axis in the rectified camera frame: R_y(ry) * x.
Eigen::Vector3d camera_heading(double rotation_y) { return {std::cos(rotation_y), 0.0, -std::sin(rotation_y)}; }

}  // namespace

const char* to_string(ObjectType type) noexcept {
  const auto index = static_cast<std::size_t>(type);
  return index < kObjectTypeCount ? kTypeNames[index] : "?";
}

bool parse_object_type(std::string_view name, ObjectType& out) noexcept {
  for (std::size_t i = 0; i < kObjectTypeCount; ++i) {
    if (name == kTypeNames[i]) {
      out = static_cast<ObjectType>(i);
      return true;
    }
  }
  return false;
}

Expected<std::vector<Label>> parse_object_labels(std::string_view text, const std::string& name) {
  return parse_labels(text, name, 0);
}
Expected<std::vector<Label>> parse_tracking_labels(std::string_view text, const std::string& name) {
  return parse_labels(text, name, 2);
}
Expected<std::vector<Label>> read_object_labels(const std::string& path) { return detail::read_and_parse(path, parse_object_labels); }
Expected<std::vector<Label>> read_tracking_labels(const std::string& path) {
  return detail::read_and_parse(path, parse_tracking_labels);
}

otl::Box3 label_box_velodyne(const Label& label, const Calibration& calibration) {
  const Mat4d rect_to_velo = calibration.rect_to_velo_matrix();
  const double height = label.dimensions.x();
  // Camera y points down: the mid-height centre is half a height above the bottom centre.
  const Eigen::Vector3d center_rect = label.location - Eigen::Vector3d(0.0, height / 2.0, 0.0);
  const Eigen::Vector3d center = rect_to_velo.topLeftCorner<3, 3>() * center_rect + rect_to_velo.topRightCorner<3, 1>();
  const Eigen::Vector3d heading = rect_to_velo.topLeftCorner<3, 3>() * camera_heading(label.rotation_y);
  otl::Box3 box;
  box.center = center.cast<float>();
  box.size = otl::Vec3f(static_cast<float>(label.dimensions.z()), static_cast<float>(label.dimensions.y()),
                        static_cast<float>(height));
  // With the nominal KITTI axes this is yaw = -rotation_y - pi/2; the real rotation adds
  // its small tilt corrections.
  box.yaw_rad = static_cast<float>(std::atan2(heading.y(), heading.x()));
  return box;
}

void set_label_box_from_velodyne(const otl::Box3& box, const Calibration& calibration, Label& label) {
  const Mat4d velo_to_rect = calibration.velo_to_rect_matrix();
  const double height = static_cast<double>(box.size.z());
  const Eigen::Vector3d center = box.center.cast<double>();
  const Eigen::Vector3d center_rect = velo_to_rect.topLeftCorner<3, 3>() * center + velo_to_rect.topRightCorner<3, 1>();
  const double yaw = static_cast<double>(box.yaw_rad);
  const Eigen::Vector3d heading = velo_to_rect.topLeftCorner<3, 3>() * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  label.location = center_rect + Eigen::Vector3d(0.0, height / 2.0, 0.0);
  label.dimensions = Eigen::Vector3d(height, static_cast<double>(box.size.y()), static_cast<double>(box.size.x()));
  label.rotation_y = std::atan2(-heading.z(), heading.x());
}

bool box_contains(const otl::Box3& box, const otl::Vec3f& p) noexcept {
  const float dx = p.x() - box.center.x();
  const float dy = p.y() - box.center.y();
  const float c = std::cos(box.yaw_rad);
  const float s = std::sin(box.yaw_rad);
  const float along = c * dx + s * dy;
  const float across = -s * dx + c * dy;
  return std::fabs(along) <= box.size.x() / 2.0F && std::fabs(across) <= box.size.y() / 2.0F &&
         std::fabs(p.z() - box.center.z()) <= box.size.z() / 2.0F;
}

std::string format_tracking_label(const Label& label) {
  char line[512];
  std::snprintf(line, sizeof(line), "%d %d %s %.0f %d %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n",
                label.frame, label.track_id, to_string(label.type), static_cast<double>(label.truncated),
                label.occluded, static_cast<double>(label.alpha), static_cast<double>(label.box2.x1),
                static_cast<double>(label.box2.y1), static_cast<double>(label.box2.x2),
                static_cast<double>(label.box2.y2), label.dimensions.x(), label.dimensions.y(), label.dimensions.z(),
                label.location.x(), label.location.y(), label.location.z(), label.rotation_y);
  return line;
}

ResultFields result_fields(const otl::Box3& box, const Calibration& calibration) {
  ResultFields out;
  set_label_box_from_velodyne(box, calibration, out.label);
  out.in_image = label::project_box(box, camera_model(calibration), 0.1F, out.label.box2);
  if (!out.in_image) out.label.box2 = otl::Box2{-1.0F, -1.0F, -1.0F, -1.0F};
  out.alpha_rad = std::remainder(out.label.rotation_y - std::atan2(out.label.location.x(), out.label.location.z()), 2.0 * M_PI);
  out.label.alpha = static_cast<float>(out.alpha_rad);
  return out;
}

std::string format_object_result(const char* type, const ResultFields& fields, float score) {
  const Label& label = fields.label;
  char line[512];
  std::snprintf(line, sizeof(line), "%s -1 -1 %.6f %.2f %.2f %.2f %.2f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", type,
                fields.alpha_rad, static_cast<double>(label.box2.x1), static_cast<double>(label.box2.y1),
                static_cast<double>(label.box2.x2), static_cast<double>(label.box2.y2), label.dimensions.x(),
                label.dimensions.y(), label.dimensions.z(), label.location.x(), label.location.y(), label.location.z(),
                label.rotation_y, static_cast<double>(score));
  return line;
}

std::string format_tracking_result(int frame, int track_id, const char* type, const otl::Box3& box, float score,
                                   const Calibration& calibration) {
  return std::to_string(frame) + " " + std::to_string(track_id) + " " +
         format_object_result(type, result_fields(box, calibration), score);
}

}  // namespace otl::kitti

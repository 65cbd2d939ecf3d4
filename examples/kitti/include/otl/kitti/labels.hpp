#pragma once
// KITTI ground-truth labels.
//
//   object   label_2/000000.txt   type truncated occluded alpha x1 y1 x2 y2 h w l x y z rotation_y [score]
//   tracking label_02/0000.txt    frame track_id <the 15 object columns>
//
// Location (x, y, z) is the BOTTOM centre of the box in the rectified camera 0 frame
// (x right, y down, z forward); rotation_y is the heading about the camera's y axis.
// DontCare regions are kept (type ObjectType::dont_care; their 3D fields are -1/-1000).
// An empty file is a frame without labels.  Errors: "path:3: unknown object type 'Bus'",
// "path:3: 14 columns, expected 15 or 16", "path:3: column 12 (x): 'abc' is not a finite number".

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/error.hpp"

namespace otl::kitti {

enum class ObjectType { car, van, truck, pedestrian, person_sitting, cyclist, tram, misc, dont_care };
constexpr std::size_t kObjectTypeCount = 9;

/// KITTI spelling ("Person_sitting", "DontCare").
const char* to_string(ObjectType type) noexcept;
/// false for names KITTI does not define (case-sensitive, as KITTI writes them).
bool parse_object_type(std::string_view name, ObjectType& out) noexcept;

struct Label {
  std::size_t line = 0;  ///< line in the source file (for messages)
  int frame = -1;     ///< tracking only; -1 in object labels
  int track_id = -1;  ///< tracking only; -1 for DontCare and object labels
  ObjectType type = ObjectType::dont_care;
  float truncated = 0.0F;  ///< 0..1 (object) or 0/1/2 (tracking); -1 for DontCare
  int occluded = 0;        ///< 0 visible .. 3 unknown; -1 for DontCare
  float alpha = 0.0F;      ///< observation angle, rad
  otl::Box2 box2;          ///< image_02 pixels
  Eigen::Vector3d dimensions = Eigen::Vector3d::Zero();  ///< height, width, length (m)
  Eigen::Vector3d location = Eigen::Vector3d::Zero();    ///< bottom centre, rectified camera 0 (m)
  double rotation_y = 0.0;                               ///< rad
  bool has_score = false;
  float score = 0.0F;

  bool dont_care() const noexcept { return type == ObjectType::dont_care; }
};

Expected<std::vector<Label>> parse_object_labels(std::string_view text, const std::string& name);
Expected<std::vector<Label>> read_object_labels(const std::string& path);
Expected<std::vector<Label>> parse_tracking_labels(std::string_view text, const std::string& name);
Expected<std::vector<Label>> read_tracking_labels(const std::string& path);

/// The 3D box of label in the velodyne frame: centre at mid-height, size (l, w, h), yaw of
/// the length axis about +z.  See docs/kitti-io.md for the formula.
otl::Box3 label_box_velodyne(const Label& label, const Calibration& calibration);
/// Inverse of label_box_velodyne for the 3D fields (location, dimensions, rotation_y).
void set_label_box_from_velodyne(const otl::Box3& box, const Calibration& calibration, Label& label);
/// True when p (velodyne frame) lies inside box (borders included).
bool box_contains(const otl::Box3& box, const otl::Vec3f& p) noexcept;

/// One label line in the tracking layout (for tools that write sample data).
std::string format_tracking_label(const Label& label);

/// The columns a KITTI result line derives from a velodyne-frame box: the 3D fields
/// (set_label_box_from_velodyne), alpha = rotation_y - atan2(x, z) wrapped to [-pi, pi],
/// and the image box (the box's projection into image_02, clipped to the image).
/// in_image false: the box is not in front of the camera or outside the image; box2 is
/// then -1 -1 -1 -1.
struct ResultFields {
  Label label;
  double alpha_rad = 0.0;  ///< label.alpha before its rounding to float
  bool in_image = false;
};
ResultFields result_fields(const otl::Box3& box, const Calibration& calibration);

/// One KITTI object results line (the label_2 layout, 16 columns): "type -1 -1 alpha x1
/// y1 x2 y2 h w l x y z ry score\n"; truncated and occluded are unknown to a LiDAR
/// classifier and written -1 as the devkit expects of results.
std::string format_object_result(const char* type, const ResultFields& fields, float score);

/// One KITTI tracking results line for a velodyne-frame box: "frame id type -1 -1 alpha
/// x1 y1 x2 y2 h w l x y z ry score\n" (the image box is the box's projection into image_02,
/// clipped; -1 -1 -1 -1 when it is not in front of the camera).
std::string format_tracking_result(int frame, int track_id, const char* type, const otl::Box3& box, float score,
                                   const Calibration& calibration);

}  // namespace otl::kitti

#include "otl/kitti/label_input.hpp"

#include <cmath>

#include "otl/label/classes.hpp"

namespace otl::kitti {

label::CameraModel camera_model(const Calibration& calibration, float image_width_px, float image_height_px) {
  label::CameraModel camera;
  camera.velo_to_camera = calibration.velo_to_rect();
  camera.projection = calibration.projection[2].cast<float>();
  camera.image_width_px = image_width_px;
  camera.image_height_px = image_height_px;
  return camera;
}

std::int32_t class_id(DetectionClass cls) noexcept {
  switch (cls) {
    case DetectionClass::car: return 0;
    case DetectionClass::pedestrian: return 1;
    case DetectionClass::cyclist: return 2;
    case DetectionClass::other: break;
  }
  return label::kUnknownClass;
}

bool camera_fov_yaw(const label::CameraModel& camera, float& left_yaw_rad, float& right_yaw_rad) noexcept {
  const float fx = camera.projection(0, 0);
  if (!(fx > 0.0F)) return false;
  left_yaw_rad = std::atan(camera.projection(0, 2) / fx);
  right_yaw_rad = -std::atan((camera.image_width_px - camera.projection(0, 2)) / fx);
  return true;
}

const char* kitti_type_name(std::int32_t class_id) noexcept {
  switch (class_id) {
    case 0: return "Car";
    case 1: return "Pedestrian";
    case 2: return "Cyclist";
    default: return "Misc";
  }
}

std::vector<label::Detection2D> to_label_detections(const std::vector<Detection>& detections) {
  std::vector<label::Detection2D> out;
  out.reserve(detections.size());
  for (const Detection& d : detections) {
    const std::int32_t id = class_id(d.cls);
    if (id == label::kUnknownClass) continue;
    label::Detection2D det;
    det.box = d.box;
    det.class_id = id;
    det.score = d.score;
    out.push_back(det);
  }
  return out;
}

}  // namespace otl::kitti

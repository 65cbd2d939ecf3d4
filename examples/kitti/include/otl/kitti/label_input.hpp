#pragma once
// KITTI records -> the Label Generator's input types (otl::label): the camera model of a
// calibration and the 2D detections of a frame with the learned classes' ids.

#include <cstdint>
#include <vector>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/camera.hpp"

namespace otl::kitti {

/// KITTI's image_02 size (tracking and object benchmarks: 1242 x 375 for most drives).
constexpr float kImageWidthPx = 1242.0F;
constexpr float kImageHeightPx = 375.0F;

/// velodyne -> rectified camera 0 (R_rect * Tr_velo_cam) and P2.
label::CameraModel camera_model(const Calibration& calibration, float image_width_px = kImageWidthPx,
                                float image_height_px = kImageHeightPx);

/// The camera's horizontal field of view in the LiDAR frame's x-y plane, as the yaw of its
/// left and right edges from +x (counter-clockwise; the right one negative for a forward
/// camera), from the focal length and principal point of the camera model.  False when the
/// model has no focal length.
bool camera_fov_yaw(const label::CameraModel& camera, float& left_yaw_rad, float& right_yaw_rad) noexcept;

/// car -> 0, pedestrian -> 1, cyclist -> 2 (label::class ids); other -> label::kUnknownClass.
std::int32_t class_id(DetectionClass cls) noexcept;

/// KITTI type name of a class id: "Car", "Pedestrian", "Cyclist"; "Misc" for anything else.
const char* kitti_type_name(std::int32_t class_id) noexcept;

/// The detections of the learned classes (class `other` left out), in file order.
std::vector<label::Detection2D> to_label_detections(const std::vector<Detection>& detections);

}  // namespace otl::kitti

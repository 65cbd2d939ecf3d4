#pragma once
// 2D detections of third-party detectors, mapped into one type.
//
//   kitti      KITTI results: the label layout plus a score column; either per-frame object
//              files (16 columns, the frame comes from the caller) or tracking results
//              (18 columns: frame track_id ... score).  Car -> car, Pedestrian and
//              Person_sitting -> pedestrian, Cyclist -> cyclist, other types -> other,
//              DontCare lines are skipped.
//   pointrcnn  "frame,class,x1,y1,x2,y2,score,h,w,l,x,y,z,ry,alpha", class 1 pedestrian,
//              2 car, 3 cyclist.  Scores are raw logits (may be negative): kept as they are.
//              The 3D box (h, w, l > 0; bottom-centre location and rotation_y in the
//              rectified camera frame, as in a KITTI label) is kept in Detection::box3d.
//   yolov8     "frame,-1,x1,y1,x2,y2,score,class" with COCO ids: 0 person -> pedestrian,
//              1 bicycle -> cyclist, 2 car -> car, any other id -> other.
//   2d         "frame,x1,y1,x2,y2,score", one file per class (the 2D format of DeepFusionMOT /
//              AB3DMOT-style trackers, e.g. the RRC and YOLOX files): the class is not in the
//              file, the caller gives it (a folder named like rrc_Car, or CLASS=FILE).
//
// Errors: "path:3: 14 fields, expected 15 (pointrcnn); ..." (a wrong field count also lists
// the field counts of every comma format), "path:3: unknown PointRCNN class 7",
// "path:3: column 3 (x1): 'abc' is not a finite number", "path:3: column 2 (class): '1e12' is
// not a finite number" (integer columns must be whole numbers in range),
// "path:3: 3D box dimensions must be > 0".

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/kitti/error.hpp"

namespace otl::kitti {

enum class DetectionClass { car, pedestrian, cyclist, other };
constexpr std::size_t kDetectionClassCount = 4;
const char* to_string(DetectionClass cls) noexcept;

/// "car", "pedestrian", "cyclist" (also KITTI's "Car", "Pedestrian", "Cyclist"); false otherwise.
bool parse_detection_class(std::string_view name, DetectionClass& out) noexcept;

enum class DetectionFormat { kitti, pointrcnn, yolov8, one_class_2d };
/// "kitti", "pointrcnn", "yolov8", "2d".
const char* to_string(DetectionFormat format) noexcept;
/// "kitti", "pointrcnn", "yolov8" (also "yolo"), "2d"; false otherwise.
bool parse_detection_format(std::string_view name, DetectionFormat& out) noexcept;
/// The format of the first non-blank line (comma fields: 15 -> pointrcnn, 8 -> yolov8,
/// 6 -> 2d; blank-separated -> kitti); false when it matches none (or the text is blank).
bool guess_detection_format(std::string_view text, DetectionFormat& out);
/// Whether a file of this format names each detection's class (2d files do not).
constexpr bool format_has_classes(DetectionFormat format) noexcept { return format != DetectionFormat::one_class_2d; }

/// The class a detector folder's name ends with: "rrc_Car" -> car, "yolox_Pedestrian" ->
/// pedestrian, "pointrcnn_Cyclist" -> cyclist (the suffix after the last '_', any case);
/// false when the name has no such suffix.
bool class_of_detector_name(std::string_view detector, DetectionClass& out) noexcept;
/// The detector family of a folder name: the part before a class suffix ("rrc_Car" -> "rrc"),
/// the whole name otherwise ("yolov8s_coco_filtered").
std::string detector_family(const std::string& detector);

/// A 3D box as the 3D fields of a KITTI label (rectified camera frame).
struct CameraBox3 {
  double height_m = 0.0, width_m = 0.0, length_m = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;  ///< bottom centre
  double rotation_y_rad = 0.0;
};

struct Detection {
  int frame = 0;
  DetectionClass cls = DetectionClass::other;
  otl::Box2 box;  ///< image_02 pixels
  float score = 0.0F;
  bool has_box3d = false;  ///< pointrcnn
  CameraBox3 box3d;
};

using DetectionsByFrame = std::map<int, std::vector<Detection>>;

/// `frame` of a file that holds a whole sequence (tracking or raw drive): a KITTI-format file
/// must then be KITTI tracking results (18 columns); one in the per-frame object layout (16
/// columns, no frame number: every detection would land on one frame) is refused, saying so.
constexpr int kWholeSequence = -1;

/// frame is the frame of a per-frame KITTI object results file, or kWholeSequence (ignored
/// by the other formats); cls is the class of every detection of a 2d file (ignored by the
/// formats that name classes).
Expected<DetectionsByFrame> parse_detections(std::string_view text, const std::string& name, DetectionFormat format,
                                             int frame = 0, DetectionClass cls = DetectionClass::other);
Expected<DetectionsByFrame> read_detections(const std::string& path, DetectionFormat format, int frame = 0,
                                            DetectionClass cls = DetectionClass::other);

/// Detections per class over all frames.
std::array<std::size_t, kDetectionClassCount> count_by_class(const DetectionsByFrame& detections);

}  // namespace otl::kitti

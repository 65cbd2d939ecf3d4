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
//   yolov8     "frame,-1,x1,y1,x2,y2,score,class" with COCO ids: 0 person -> pedestrian,
//              1 bicycle -> cyclist, 2 car -> car, any other id -> other.
//
// Errors: "path:3: 14 fields, expected 15", "path:3: unknown PointRCNN class 7",
// "path:3: column 3 (x1): 'abc' is not a finite number".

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

enum class DetectionFormat { kitti, pointrcnn, yolov8 };
const char* to_string(DetectionFormat format) noexcept;
/// "kitti", "pointrcnn", "yolov8"; false otherwise.
bool parse_detection_format(std::string_view name, DetectionFormat& out) noexcept;
/// The format of the first non-blank line (comma fields: 15 -> pointrcnn, 8 -> yolov8;
/// blank-separated -> kitti); false when it matches none (or the text is blank).
bool guess_detection_format(std::string_view text, DetectionFormat& out);

struct Detection {
  int frame = 0;
  DetectionClass cls = DetectionClass::other;
  otl::Box2 box;  ///< image_02 pixels
  float score = 0.0F;
};

using DetectionsByFrame = std::map<int, std::vector<Detection>>;

/// frame is the frame of a per-frame KITTI object results file (ignored otherwise).
Expected<DetectionsByFrame> parse_detections(std::string_view text, const std::string& name, DetectionFormat format,
                                             int frame = 0);
Expected<DetectionsByFrame> read_detections(const std::string& path, DetectionFormat format, int frame = 0);

/// Detections per class over all frames.
std::array<std::size_t, kDetectionClassCount> count_by_class(const DetectionsByFrame& detections);

}  // namespace otl::kitti

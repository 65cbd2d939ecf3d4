#include "otl/kitti/detections.hpp"

#include "otl/kitti/labels.hpp"
#include "text.hpp"

namespace otl::kitti {
namespace {

constexpr std::size_t kPointRcnnFields = 15;
constexpr std::size_t kYoloFields = 8;
constexpr std::size_t kKittiObjectColumns = 16;
constexpr std::size_t kKittiTrackingColumns = 18;

DetectionClass class_of_kitti(ObjectType type) {
  switch (type) {
    case ObjectType::car: return DetectionClass::car;
    case ObjectType::pedestrian:
    case ObjectType::person_sitting: return DetectionClass::pedestrian;
    case ObjectType::cyclist: return DetectionClass::cyclist;
    default: return DetectionClass::other;
  }
}

bool class_of_pointrcnn(int id, DetectionClass& out) {
  switch (id) {
    case 1: out = DetectionClass::pedestrian; return true;
    case 2: out = DetectionClass::car; return true;
    case 3: out = DetectionClass::cyclist; return true;
    default: return false;
  }
}

bool class_of_coco(int id, DetectionClass& out) {
  if (id < 0) return false;
  out = id == 0 ? DetectionClass::pedestrian : id == 1 ? DetectionClass::cyclist
                                             : id == 2 ? DetectionClass::car
                                                       : DetectionClass::other;
  return true;
}

/// One comma-separated line: frame, (class | -1), x1, y1, x2, y2, score, ... [class].
Expected<Detection> parse_comma_line(const std::string& name, const detail::TextLine& line, DetectionFormat format) {
  const bool pointrcnn = format == DetectionFormat::pointrcnn;
  const std::size_t expected = pointrcnn ? kPointRcnnFields : kYoloFields;
  detail::ColumnReader fields(name, line.number, detail::split_fields(line.text, ','));
  if (fields.size() != expected) {
    return fields.error(std::to_string(fields.size()) + " fields, expected " + std::to_string(expected));
  }
  Detection out;
  int second = 0;
  float box[4] = {};
  if (!fields.next(out.frame, "frame") || !fields.next(second, "class") || !fields.next_n(box, 4, "bbox") ||
      !fields.next(out.score, "score")) {
    return fields.last_error();
  }
  out.box = otl::Box2{box[0], box[1], box[2], box[3]};
  if (pointrcnn) {
    if (!class_of_pointrcnn(second, out.cls)) return fields.error("unknown PointRCNN class " + std::to_string(second));
    return out;
  }
  int coco = 0;
  if (!fields.next(coco, "class")) return fields.last_error();
  if (!class_of_coco(coco, out.cls)) return fields.error("unknown COCO class " + std::to_string(coco));
  return out;
}

Expected<DetectionsByFrame> parse_comma_detections(std::string_view text, const std::string& name,
                                                   DetectionFormat format) {
  DetectionsByFrame out;
  for (const detail::TextLine& line : detail::non_blank_lines(text)) {
    auto detection = parse_comma_line(name, line, format);
    if (!detection) return detection.error();
    out[detection.value().frame].push_back(detection.value());
  }
  return out;
}

Expected<DetectionsByFrame> parse_kitti_detections(std::string_view text, const std::string& name, int frame) {
  const std::vector<detail::TextLine> lines = detail::non_blank_lines(text);
  if (lines.empty()) return DetectionsByFrame();
  const bool tracking = detail::split_blanks(lines.front().text).size() == kKittiTrackingColumns;
  auto labels = tracking ? parse_tracking_labels(text, name) : parse_object_labels(text, name);
  if (!labels) return labels.error();
  DetectionsByFrame out;
  for (const Label& label : labels.value()) {
    if (!label.has_score) {
      return error_at(name, label.line,
                      "missing score column (" +
                          std::to_string(tracking ? kKittiTrackingColumns : kKittiObjectColumns) + " columns expected)");
    }
    if (label.dont_care()) continue;
    const int label_frame = tracking ? label.frame : frame;
    out[label_frame].push_back(Detection{label_frame, class_of_kitti(label.type), label.box2, label.score});
  }
  return out;
}

}  // namespace

const char* to_string(DetectionClass cls) noexcept {
  switch (cls) {
    case DetectionClass::car: return "car";
    case DetectionClass::pedestrian: return "pedestrian";
    case DetectionClass::cyclist: return "cyclist";
    case DetectionClass::other: return "other";
  }
  return "?";
}

const char* to_string(DetectionFormat format) noexcept {
  switch (format) {
    case DetectionFormat::kitti: return "kitti";
    case DetectionFormat::pointrcnn: return "pointrcnn";
    case DetectionFormat::yolov8: return "yolov8";
  }
  return "?";
}

bool parse_detection_format(std::string_view name, DetectionFormat& out) noexcept {
  for (DetectionFormat format : {DetectionFormat::kitti, DetectionFormat::pointrcnn, DetectionFormat::yolov8}) {
    if (name == to_string(format)) {
      out = format;
      return true;
    }
  }
  return false;
}

bool guess_detection_format(std::string_view text, DetectionFormat& out) {
  const std::vector<detail::TextLine> lines = detail::non_blank_lines(text);
  if (lines.empty()) return false;
  const std::string_view first = lines.front().text;
  if (first.find(',') == std::string_view::npos) {
    const std::size_t columns = detail::split_blanks(first).size();
    out = DetectionFormat::kitti;
    return columns == kKittiObjectColumns || columns == kKittiTrackingColumns;
  }
  const std::size_t fields = detail::split_fields(first, ',').size();
  if (fields == kPointRcnnFields) out = DetectionFormat::pointrcnn;
  if (fields == kYoloFields) out = DetectionFormat::yolov8;
  return fields == kPointRcnnFields || fields == kYoloFields;
}

Expected<DetectionsByFrame> parse_detections(std::string_view text, const std::string& name, DetectionFormat format,
                                             int frame) {
  if (format == DetectionFormat::kitti) return parse_kitti_detections(text, name, frame);
  return parse_comma_detections(text, name, format);
}

Expected<DetectionsByFrame> read_detections(const std::string& path, DetectionFormat format, int frame) {
  return detail::read_and_parse(path, [format, frame](std::string_view text, const std::string& name) {
    return parse_detections(text, name, format, frame);
  });
}

std::array<std::size_t, kDetectionClassCount> count_by_class(const DetectionsByFrame& detections) {
  std::array<std::size_t, kDetectionClassCount> counts{};
  for (const auto& entry : detections) {
    for (const Detection& detection : entry.second) ++counts[static_cast<std::size_t>(detection.cls)];
  }
  return counts;
}

}  // namespace otl::kitti

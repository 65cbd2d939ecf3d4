#include "otl/kitti/detections.hpp"

#include "otl/kitti/labels.hpp"
#include "text.hpp"

namespace otl::kitti {
namespace {

constexpr std::size_t kPointRcnnFields = 15;
constexpr std::size_t kYoloFields = 8;
constexpr std::size_t kOneClass2dFields = 6;
constexpr const char* kCommaFormats =
    "the comma formats have 6 fields (2d: frame,x1,y1,x2,y2,score), 8 (yolov8: frame,-1,x1,y1,x2,y2,score,class) "
    "or 15 (pointrcnn: frame,class,x1,y1,x2,y2,score,h,w,l,x,y,z,ry,alpha)";

std::size_t comma_fields_of(DetectionFormat format) {
  switch (format) {
    case DetectionFormat::pointrcnn: return kPointRcnnFields;
    case DetectionFormat::yolov8: return kYoloFields;
    default: return kOneClass2dFields;
  }
}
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

/// One comma-separated line: frame, [(class | -1),] x1, y1, x2, y2, score, ... [class].
Expected<Detection> parse_comma_line(const std::string& name, const detail::TextLine& line, DetectionFormat format,
                                     DetectionClass file_class) {
  const bool pointrcnn = format == DetectionFormat::pointrcnn;
  const bool one_class = format == DetectionFormat::one_class_2d;
  const std::size_t expected = comma_fields_of(format);
  detail::ColumnReader fields(name, line.number, detail::split_fields(line.text, ','));
  if (fields.size() != expected) {
    return fields.error(std::to_string(fields.size()) + " fields, expected " + std::to_string(expected) + " (" +
                        to_string(format) + "); " + kCommaFormats);
  }
  Detection out;
  int second = 0;
  float box[4] = {};
  if (!fields.next(out.frame, "frame") || (!one_class && !fields.next(second, "class")) ||
      !fields.next_n(box, 4, "bbox") || !fields.next(out.score, "score")) {
    return fields.last_error();
  }
  out.box = otl::Box2{box[0], box[1], box[2], box[3]};
  if (one_class) {
    out.cls = file_class;
    return out;
  }
  if (pointrcnn) {
    if (!class_of_pointrcnn(second, out.cls)) return fields.error("unknown PointRCNN class " + std::to_string(second));
    double b[8] = {};  // h, w, l, x, y, z, ry, alpha (alpha checked, not kept)
    if (!fields.next_n(b, 8, "3D box")) return fields.last_error();
    if (!(b[0] > 0.0 && b[1] > 0.0 && b[2] > 0.0)) return fields.error("3D box dimensions must be > 0");
    out.has_box3d = true;
    out.box3d = CameraBox3{b[0], b[1], b[2], b[3], b[4], b[5], b[6]};
    return out;
  }
  int coco = 0;
  if (!fields.next(coco, "class")) return fields.last_error();
  if (!class_of_coco(coco, out.cls)) return fields.error("unknown COCO class " + std::to_string(coco));
  return out;
}

Expected<DetectionsByFrame> parse_comma_detections(std::string_view text, const std::string& name,
                                                   DetectionFormat format, DetectionClass file_class) {
  DetectionsByFrame out;
  for (const detail::TextLine& line : detail::non_blank_lines(text)) {
    auto detection = parse_comma_line(name, line, format, file_class);
    if (!detection) return detection.error();
    out[detection.value().frame].push_back(detection.value());
  }
  return out;
}

Expected<DetectionsByFrame> parse_kitti_detections(std::string_view text, const std::string& name, int frame) {
  const std::vector<detail::TextLine> lines = detail::non_blank_lines(text);
  if (lines.empty()) return DetectionsByFrame();
  const std::size_t columns = detail::split_blanks(lines.front().text).size();
  const bool tracking = columns == kKittiTrackingColumns;
  if (frame == kWholeSequence && !tracking) {
    const bool object = columns == kKittiObjectColumns || columns == kKittiObjectColumns - 1;
    const char* looks = object ? ": looks like a KITTI object results file (label_2 layout, one frame's, no frame number)"
                        : columns == kKittiTrackingColumns - 1 ? ": looks like KITTI tracking labels (no score column)"
                                                               : "";
    return error_at(name, lines.front().number,
                    std::to_string(columns) + " columns" + looks +
                        "; a sequence's KITTI detection file holds tracking results: 18 columns (frame track_id type "
                        "... score)");
  }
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
    Detection d;
    d.frame = label_frame;
    d.cls = class_of_kitti(label.type);
    d.box = label.box2;
    d.score = label.score;
    out[label_frame].push_back(d);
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

bool parse_detection_class(std::string_view name, DetectionClass& out) noexcept {
  const std::pair<const char*, DetectionClass> names[] = {
      {"car", DetectionClass::car},         {"Car", DetectionClass::car},
      {"pedestrian", DetectionClass::pedestrian}, {"Pedestrian", DetectionClass::pedestrian},
      {"cyclist", DetectionClass::cyclist}, {"Cyclist", DetectionClass::cyclist}};
  for (const auto& [text, cls] : names) {
    if (name == text) {
      out = cls;
      return true;
    }
  }
  return false;
}

bool class_of_detector_name(std::string_view detector, DetectionClass& out) noexcept {
  const std::size_t underscore = detector.rfind('_');
  if (underscore == std::string_view::npos) return false;
  std::string lower(detector.substr(underscore + 1));
  for (char& c : lower) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return parse_detection_class(lower, out);
}

std::string detector_family(const std::string& detector) {
  DetectionClass cls = DetectionClass::other;
  if (!class_of_detector_name(detector, cls)) return detector;
  return detector.substr(0, detector.rfind('_'));
}

const char* to_string(DetectionFormat format) noexcept {
  switch (format) {
    case DetectionFormat::kitti: return "kitti";
    case DetectionFormat::pointrcnn: return "pointrcnn";
    case DetectionFormat::yolov8: return "yolov8";
    case DetectionFormat::one_class_2d: return "2d";
  }
  return "?";
}

bool parse_detection_format(std::string_view name, DetectionFormat& out) noexcept {
  if (name == "yolo") name = "yolov8";
  for (DetectionFormat format : {DetectionFormat::kitti, DetectionFormat::pointrcnn, DetectionFormat::yolov8,
                                 DetectionFormat::one_class_2d}) {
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
  for (DetectionFormat format : {DetectionFormat::pointrcnn, DetectionFormat::yolov8, DetectionFormat::one_class_2d}) {
    if (fields == comma_fields_of(format)) {
      out = format;
      return true;
    }
  }
  return false;
}

Expected<DetectionsByFrame> parse_detections(std::string_view text, const std::string& name, DetectionFormat format,
                                             int frame, DetectionClass cls) {
  if (format == DetectionFormat::one_class_2d && cls == DetectionClass::other) {
    return error_at(name, 0,
                    "a 2d detection file (frame,x1,y1,x2,y2,score) holds one class that the file does not name: "
                    "give it as CLASS=FILE or keep the file in a folder named like rrc_Car");
  }
  if (format == DetectionFormat::kitti) return parse_kitti_detections(text, name, frame);
  return parse_comma_detections(text, name, format, cls);
}

Expected<DetectionsByFrame> read_detections(const std::string& path, DetectionFormat format, int frame,
                                            DetectionClass cls) {
  return detail::read_and_parse(path, [format, frame, cls](std::string_view text, const std::string& name) {
    return parse_detections(text, name, format, frame, cls);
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

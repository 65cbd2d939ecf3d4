#include "otl/replay/source.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

#include "otl/kitti/label_input.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/posix/file.hpp"

namespace otl::replay {
namespace {

bool parse_format(const std::string& name, kitti::DetectionFormat& out) {
  return kitti::parse_detection_format(name == "yolo" ? "yolov8" : name, out);
}

const kitti::DatasetGroup* pick_group(const kitti::DatasetLayout& layout, const SourceOptions& o) {
  const kitti::DatasetGroup* raw = nullptr;
  for (const kitti::DatasetGroup& g : layout.groups) {
    if (g.kind == kitti::SequenceKind::tracking && g.sequence == o.sequence && o.layout != "raw") return &g;
    if (g.kind == kitti::SequenceKind::raw && raw == nullptr) raw = &g;
  }
  return o.layout == "tracking" ? nullptr : raw;
}

kitti::Expected<std::optional<kitti::DetectionSource>> detection_source(const kitti::DatasetLayout& layout,
                                                                        const kitti::DatasetGroup& group,
                                                                        const SourceOptions& o, Source& out) {
  kitti::DetectionSource source;
  if (!o.detections.empty()) {
    source.path = o.detections;
    if (!o.format.empty() && !parse_format(o.format, source.format)) {
      return kitti::Error{o.format + ": unknown detection format (yolo, pointrcnn, kitti)"};
    }
    if (o.format.empty()) {
      std::vector<std::uint8_t> bytes;
      std::string error;
      if (!posix::read_file(o.detections, bytes, error)) return kitti::Error{error};
      const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      if (!kitti::guess_detection_format(text, source.format)) {
        return kitti::Error{o.detections + ":1: not a KITTI, PointRCNN or YOLOv8 detection file (give --format)"};
      }
    }
  } else {
    const kitti::DetectorFile* file = pick_detector(layout.detector_files, group.sequence);
    if (file == nullptr) return std::optional<kitti::DetectionSource>{};
    source.path = file->path;
    source.format = file->format;
    out.detector = file->detector;
  }
  out.detections_path = source.path;
  if (out.detector.empty()) out.detector = source.path;
  return std::optional<kitti::DetectionSource>{source};
}

}  // namespace

const kitti::DetectorFile* pick_detector(const std::vector<kitti::DetectorFile>& files, const std::string& sequence) {
  const auto find = [&](auto&& wanted) -> const kitti::DetectorFile* {
    for (const kitti::DetectorFile& f : files) {
      if (f.sequence == sequence && wanted(f.detector)) return &f;
    }
    return nullptr;
  };
  const auto has = [](const std::string& s, const char* part) { return s.find(part) != std::string::npos; };
  if (const auto* f = find([](const std::string& d) { return d == "yolov8s_coco_filtered"; })) return f;
  if (const auto* f = find([&](const std::string& d) { return has(d, "yolo"); })) return f;
  if (const auto* f = find([](const std::string& d) { return d == "kitti_2d"; })) return f;
  return find([&](const std::string& d) { return !has(d, "pointrcnn"); });
}

label::CameraModel camera_of(const kitti::Frame& frame) { return kitti::camera_model(*frame.calibration); }

kitti::Expected<Source> open_source(const std::string& dir, const SourceOptions& o) {
  if (o.layout != "auto" && o.layout != "tracking" && o.layout != "raw") {
    return kitti::Error{"--layout " + o.layout + ": expected tracking, raw or auto"};
  }
  auto layout = kitti::discover_dataset(dir);
  if (!layout) return layout.error();
  const kitti::DatasetGroup* group = pick_group(layout.value(), o);
  if (group == nullptr) {
    return kitti::Error{dir + ": no " + (o.layout == "auto" ? std::string("tracking sequence ") + o.sequence +
                                                                  " or raw drive"
                                                            : o.layout + " data") +
                        " found"};
  }
  Source out;
  auto detections = detection_source(layout.value(), *group, o, out);
  if (!detections) return detections.error();
  auto sequence = group->kind == kitti::SequenceKind::tracking
                      ? kitti::open_tracking_sequence(group->path, group->sequence, detections.value())
                      : kitti::open_raw_drive(group->path, detections.value());
  if (!sequence) return sequence.error();
  out.sequence = sequence.take();
  if (out.sequence.frames.empty()) return kitti::Error{dir + ": the sequence has no frames"};
  for (kitti::Frame& f : out.sequence.frames) {
    if (!o.labels) {
      f.has_labels = false;
      f.labels.clear();
    }
    out.has_labels = out.has_labels || f.has_labels;
  }
  if (!out.sequence.oxts.empty()) {
    const auto& first = out.sequence.frames.front();
    const auto poses = kitti::velodyne_poses(out.sequence.oxts, *first.calibration,
                                             static_cast<std::size_t>(first.index));
    if (!poses.empty()) {
      for (const kitti::Frame& f : out.sequence.frames) {
        const auto i = static_cast<std::size_t>(f.index);
        if (i >= poses.size()) {
          out.poses.clear();
          break;
        }
        out.poses.push_back(poses[i]);
      }
    }
  }
  return out;
}

}  // namespace otl::replay

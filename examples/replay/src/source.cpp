#include "otl/replay/source.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string_view>

#include "otl/kitti/label_input.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/kitti/suspicious.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/posix/file.hpp"
#include "synthetic_drive.hpp"

namespace otl::replay {
namespace {

bool parse_format(const std::string& name, kitti::DetectionFormat& out) {
  return kitti::parse_detection_format(name, out);
}

const kitti::DatasetGroup* pick_group(const kitti::DatasetLayout& layout, const SourceOptions& o) {
  const kitti::DatasetGroup* raw = nullptr;
  const kitti::DatasetGroup* object = nullptr;
  bool tracking = false;
  for (const kitti::DatasetGroup& g : layout.groups) {
    if (g.kind == kitti::SequenceKind::tracking && g.sequence == o.sequence && o.layout != "raw") return &g;
    if (g.kind == kitti::SequenceKind::raw && raw == nullptr) raw = &g;
    if (g.kind == kitti::SequenceKind::object && object == nullptr) object = &g;
    tracking = tracking || g.kind == kitti::SequenceKind::tracking;
  }
  // A --sequence the tracking data does not hold is an error listing those present, never
  // a silent switch to a raw drive.
  if (o.layout == "tracking" || (o.layout == "auto" && tracking)) return nullptr;
  if (o.layout == "object") return object;
  return raw != nullptr ? raw : o.layout == "auto" ? object : nullptr;
}

std::string file_text(const std::string& path, std::string& error) {
  std::vector<std::uint8_t> bytes;
  if (!posix::read_file(path, bytes, error)) return std::string();
  return std::string(bytes.begin(), bytes.end());
}

/// The files named on the command line (CLASS=FILE or FILE), each with its format.
kitti::Expected<std::vector<DetectionFileUse>> named_files(const SourceOptions& o) {
  std::vector<DetectionFileUse> out;
  for (const DetectionArgument& a : o.detections) {
    DetectionFileUse use;
    use.path = a.path;
    if (!a.cls.empty()) {
      use.has_class = kitti::parse_detection_class(a.cls, use.cls);
      if (!use.has_class) return kitti::Error{"--detections " + a.cls + "=" + a.path +
                                              ": unknown class '" + a.cls + "' (car, pedestrian, cyclist)"};
    }
    if (!o.format.empty()) {
      if (!parse_format(o.format, use.format)) {
        return kitti::Error{o.format + ": unknown detection format (yolov8, pointrcnn, kitti, 2d)"};
      }
    } else {
      std::string error;
      const std::string text = file_text(a.path, error);
      if (!error.empty()) return kitti::Error{error};
      if (!kitti::guess_detection_format(text, use.format)) {
        return kitti::Error{a.path + ":1: not a KITTI, PointRCNN, YOLOv8 or 2d detection file (give --format)"};
      }
    }
    if (use.format == kitti::DetectionFormat::one_class_2d && !use.has_class) {
      return kitti::Error{a.path + ": a 2d detection file (frame,x1,y1,x2,y2,score) does not name its class: "
                          "give it as --detections CLASS=" + a.path + " (car, pedestrian or cyclist)"};
    }
    out.push_back(use);
  }
  return out;
}

kitti::Expected<std::vector<DetectionFileUse>> discovered_files(const kitti::DatasetLayout& layout,
                                                                const kitti::DatasetGroup& group,
                                                                const SourceOptions& o) {
  std::vector<DetectionFileUse> out;
  const auto picked = pick_detectors(layout.detector_files, group.sequence, o.detector);
  if (picked.empty() && !o.detector.empty()) {
    std::string known;
    for (const kitti::DetectorFile& f : layout.detector_files) {
      if (f.sequence == group.sequence) known += (known.empty() ? "" : ", ") + f.detector;
    }
    return kitti::Error{"--detector " + o.detector + ": no such detector next to sequence " + group.sequence +
                        " (found: " + (known.empty() ? std::string("none") : known) + ")"};
  }
  for (const kitti::DetectorFile* f : picked) {
    DetectionFileUse use;
    use.path = f->path;
    use.detector = f->detector;
    use.format = f->format;
    use.has_class = f->cls != kitti::DetectionClass::other;
    use.cls = f->cls;
    out.push_back(use);
  }
  return out;
}

/// A PointRCNN score is a logit (any real); the annotator takes a probability in [0, 1].
float detection_probability(kitti::DetectionFormat format, float score) {
  if (format != kitti::DetectionFormat::pointrcnn) return score;
  return static_cast<float>(1.0 / (1.0 + std::exp(-static_cast<double>(score))));
}

/// Reads every file and attaches its detections to the frames of out.sequence.
kitti::Expected<bool> attach(std::vector<DetectionFileUse> files, Source& out) {
  std::map<int, kitti::Frame*> by_index;
  for (kitti::Frame& f : out.sequence.frames) by_index[f.index] = &f;
  for (DetectionFileUse& use : files) {
    auto read = kitti::read_detections(use.path, use.format, kitti::kWholeSequence, use.cls);
    if (!read) return read.error();
    for (const auto& [frame, detections] : read.value()) {
      const auto found = by_index.find(frame);
      for (kitti::Detection d : detections) {
        if (use.has_class && d.cls != use.cls) {
          ++use.other_class;
        } else if (found == by_index.end()) {
          ++use.no_frame;
        } else {
          d.score = detection_probability(use.format, d.score);
          found->second->detections.push_back(d);
          ++use.used;
        }
      }
    }
  }
  out.detection_files = std::move(files);
  return true;
}

std::string detector_name(const std::vector<DetectionFileUse>& files) {
  std::string families;
  for (const DetectionFileUse& f : files) {
    const std::filesystem::path path(f.path);
    const std::string name = !f.detector.empty()
                                 ? kitti::detector_family(f.detector)
                                 : (path.parent_path().filename() / path.filename()).string();  // rrc_Car/0000.txt
    const std::string entry = (f.has_class && f.detector.empty() ? std::string(kitti::to_string(f.cls)) + "=" : "") + name;
    if (families.find(entry) == std::string::npos) families += (families.empty() ? "" : "+") + entry;
  }
  return families;
}

kitti::Expected<bool> attach_detections(const kitti::DatasetLayout& layout, const kitti::DatasetGroup& group,
                                        const SourceOptions& o, Source& out) {
  auto files = o.detections.empty() ? discovered_files(layout, group, o) : named_files(o);
  if (!files) return files.error();
  out.detector = detector_name(files.value());
  return attach(files.take(), out);
}

}  // namespace

std::vector<const kitti::DetectorFile*> pick_detectors(const std::vector<kitti::DetectorFile>& files,
                                                       const std::string& sequence, const std::string& family) {
  const auto family_files = [&](const std::string& wanted) {
    std::vector<const kitti::DetectorFile*> out;
    for (const kitti::DetectorFile& f : files) {
      if (f.sequence == sequence && (kitti::detector_family(f.detector) == wanted || f.detector == wanted)) {
        out.push_back(&f);
      }
    }
    return out;
  };
  if (!family.empty()) return family_files(family);
  const auto first_family = [&](auto&& wanted) -> std::vector<const kitti::DetectorFile*> {
    for (const kitti::DetectorFile& f : files) {
      if (f.sequence == sequence && wanted(f.detector)) return family_files(kitti::detector_family(f.detector));
    }
    return {};
  };
  const auto has = [](const std::string& s, const char* part) { return s.find(part) != std::string::npos; };
  for (const char* preferred : {"rrc", "yolox", "yolov8s_coco_filtered"}) {
    auto out = family_files(preferred);
    if (!out.empty()) return out;
  }
  auto yolo = first_family([&](const std::string& d) { return has(d, "yolo"); });
  if (!yolo.empty()) return yolo;
  auto synth = family_files("kitti_2d");
  if (!synth.empty()) return synth;
  return first_family([&](const std::string& d) { return !has(d, "pointrcnn"); });
}

std::vector<kitti::Detection> ground_truth_detections(const kitti::Frame& frame) {
  std::vector<kitti::Detection> out;
  for (const kitti::Label& l : frame.labels) {
    kitti::Detection d;
    d.frame = frame.index;
    d.box = l.box2;
    d.score = 1.0F;
    switch (l.type) {
      case kitti::ObjectType::car:
      case kitti::ObjectType::van: d.cls = kitti::DetectionClass::car; break;
      case kitti::ObjectType::pedestrian:
      case kitti::ObjectType::person_sitting: d.cls = kitti::DetectionClass::pedestrian; break;
      case kitti::ObjectType::cyclist: d.cls = kitti::DetectionClass::cyclist; break;
      default: continue;
    }
    out.push_back(d);
  }
  return out;
}

std::vector<std::string> suspicious_input(const Source& source) {
  std::vector<std::string> out;
  for (const DetectionFileUse& f : source.detection_files) {
    if (f.no_frame > 0) {
      out.push_back(f.path + ": " + std::to_string(f.no_frame) +
                    " detections for frames the sequence does not hold (frames renumbered, or another sequence's file?)");
    }
  }
  const std::vector<std::string> sequence = kitti::suspicious_sequence(source.sequence, source.poses);
  out.insert(out.end(), sequence.begin(), sequence.end());
  return out;
}

std::string describe_detection_files(const Source& source) {
  std::string out;
  for (const DetectionFileUse& f : source.detection_files) {
    out += "detections: " + f.path + " (" + kitti::to_string(f.format);
    if (f.has_class) out += std::string(", ") + kitti::to_string(f.cls);
    if (source.synthetic != nullptr) {
      out += "): the simulated camera, frame by frame\n";
      continue;
    }
    out += "): " + std::to_string(f.used) + " used";
    if (f.other_class > 0) out += ", " + std::to_string(f.other_class) + " of other classes ignored";
    if (f.no_frame > 0) out += ", " + std::to_string(f.no_frame) + " for frames the sequence does not hold ignored";
    out += "\n";
  }
  return out;
}

std::size_t frame_count(const Source& source) {
  return source.synthetic != nullptr ? static_cast<std::size_t>(source.synthetic->frames())
                                     : source.sequence.frames.size();
}

int frame_index(const Source& source, std::size_t i) {
  return source.synthetic != nullptr ? static_cast<int>(i) : source.sequence.frames[i].index;
}

bool load_source_frame(const Source& source, std::size_t i, SourceFrame& out, std::string& error) {
  if (source.synthetic != nullptr) {
    if (!source.synthetic->load(i, out, error)) return false;
  } else {
    out.frame = source.sequence.frames[i];
    auto cloud = kitti::read_velodyne(out.frame.cloud_path);
    if (!cloud) {
      error = cloud.error().message;
      return false;
    }
    out.points = cloud.take().points;
    out.pose.reset();
    if (!source.poses.empty()) out.pose = source.poses[i];
  }
  if (source.ground_truth_teacher) out.frame.detections = ground_truth_detections(out.frame);
  return true;
}

label::CameraModel camera_of(const kitti::Frame& frame) { return kitti::camera_model(*frame.calibration); }

kitti::Expected<Source> open_source(const std::string& dir, const SourceOptions& o) {
  if (o.layout != "auto" && o.layout != "tracking" && o.layout != "raw" && o.layout != "object") {
    return kitti::Error{"--layout " + o.layout + ": expected tracking, raw, object or auto"};
  }
  auto layout = kitti::discover_dataset(dir);
  if (!layout) return layout.error();
  const kitti::DatasetGroup* group = pick_group(layout.value(), o);
  if (group == nullptr) {
    const std::string present = kitti::describe_groups(layout.value());  // so the user can pick
    return kitti::Error{dir + ": no " + (o.layout == "auto" ? std::string("tracking sequence ") + o.sequence +
                                                                  " or raw drive"
                                                            : o.layout + " data") +
                        " found" + (present.empty() ? std::string() : "; present: " + present)};
  }
  Source out;
  auto sequence = group->kind == kitti::SequenceKind::tracking ? kitti::open_tracking_sequence(group->path, group->sequence)
                  : group->kind == kitti::SequenceKind::raw    ? kitti::open_raw_drive(group->path)
                                                               : kitti::open_object_benchmark(group->path);
  if (!sequence) return sequence.error();
  out.sequence = sequence.take();
  if (out.sequence.frames.empty()) return kitti::Error{dir + ": the sequence has no frames"};
  auto attached = attach_detections(layout.value(), *group, o, out);
  if (!attached) return attached.error();
  for (kitti::Frame& f : out.sequence.frames) {
    if (!o.labels) {
      f.has_labels = false;
      f.labels.clear();
    }
    out.has_labels = out.has_labels || f.has_labels;
  }
  out.poses = kitti::frame_poses(out.sequence);
  out.warnings = suspicious_input(out);
  return out;
}

}  // namespace otl::replay

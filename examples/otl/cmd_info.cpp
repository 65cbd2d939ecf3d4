// otl info PATH: what a KITTI directory holds, read through the otl_kitti readers.

#include <algorithm>
#include <array>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "otl/kitti/dataset.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/kitti/suspicious.hpp"
#include "otl/kitti/velodyne.hpp"

namespace otl::cli {
namespace {

using kitti::Frame;
using kitti::Sequence;

struct Spread {
  std::size_t min = 0;
  double median = 0.0;
  std::size_t max = 0;
};

Spread spread_of(std::vector<std::size_t> values) {
  Spread out;
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  const std::size_t half = values.size() / 2;
  out.min = values.front();
  out.max = values.back();
  out.median = values.size() % 2 == 1 ? static_cast<double>(values[half])
                                      : (static_cast<double>(values[half - 1]) + static_cast<double>(values[half])) / 2.0;
  return out;
}

void print_spread(const char* what, const std::vector<std::size_t>& values, const char* unit) {
  const Spread s = spread_of(values);
  std::printf("  %-22s min %zu, median %.1f, max %zu (%zu %s)\n", what, s.min, s.median, s.max, values.size(), unit);
}

/// Per-frame point counts, non-finite points and LiDAR points inside each labelled box.
struct CloudSummary {
  std::vector<std::size_t> points_per_frame;
  std::size_t non_finite = 0;
  std::vector<std::size_t> points_per_box;
  std::size_t empty_boxes = 0;
};

std::size_t points_inside(const otl::Box3& box, const std::vector<otl::PointXYZI>& points) {
  return static_cast<std::size_t>(std::count_if(points.begin(), points.end(), [&box](const otl::PointXYZI& p) {
    return otl::is_finite(p) && kitti::box_contains(box, otl::Vec3f(p.x, p.y, p.z));
  }));
}

kitti::Expected<CloudSummary> summarise_clouds(const Sequence& sequence) {
  CloudSummary out;
  for (const Frame& frame : sequence.frames) {
    auto cloud = kitti::read_velodyne(frame.cloud_path);
    if (!cloud) return cloud.error();
    out.points_per_frame.push_back(cloud.value().points.size());
    out.non_finite += cloud.value().non_finite;
    for (const kitti::Label& label : frame.labels) {
      if (label.dont_care()) continue;
      const std::size_t inside = points_inside(kitti::label_box_velodyne(label, *frame.calibration), cloud.value().points);
      out.points_per_box.push_back(inside);
      if (inside == 0) ++out.empty_boxes;
    }
  }
  return out;
}

void print_frames(const Sequence& sequence) {
  if (sequence.frames.empty()) {
    std::printf("  %-22s 0\n", "frames:");
    return;
  }
  const Frame& first = sequence.frames.front();
  const Frame& last = sequence.frames.back();
  std::printf("  %-22s %zu (ids %d..%d), time %.6f .. %.6f s (span %.3f s)\n", "frames:", sequence.frames.size(),
              first.index, last.index, first.timestamp_s, last.timestamp_s, last.timestamp_s - first.timestamp_s);
}

void print_labels(const Sequence& sequence) {
  std::array<std::size_t, kitti::kObjectTypeCount> per_type{};
  std::set<int> track_ids;
  std::size_t labelled_frames = 0;
  for (const Frame& frame : sequence.frames) {
    if (frame.has_labels) ++labelled_frames;
    for (const kitti::Label& label : frame.labels) {
      ++per_type[static_cast<std::size_t>(label.type)];
      if (label.track_id >= 0) track_ids.insert(label.track_id);
    }
  }
  if (labelled_frames == 0) {
    std::printf("  %-22s none\n", "labels:");
    return;
  }
  std::printf("  %-22s", "labels:");
  for (std::size_t type = 0; type < per_type.size(); ++type) {
    if (per_type[type] != 0) std::printf(" %s %zu", kitti::to_string(static_cast<kitti::ObjectType>(type)), per_type[type]);
  }
  std::printf(" (%zu labelled frames", labelled_frames);
  if (sequence.kind == kitti::SequenceKind::tracking) std::printf(", %zu track ids", track_ids.size());
  std::printf(")\n");
}

void print_clouds(const CloudSummary& clouds) {
  print_spread("points per frame:", clouds.points_per_frame, "frames");
  std::printf("  %-22s %zu\n", "non-finite points:", clouds.non_finite);
  if (clouds.points_per_box.empty()) return;
  print_spread("points in label boxes:", clouds.points_per_box, "boxes");
  std::printf("  %-22s %zu\n", "boxes without points:", clouds.empty_boxes);
}

void print_calibration(const kitti::Calibration& calibration, const char* sequence_calibration_title) {
  const kitti::Mat34d& p2 = calibration.projection[2];
  const otl::RigidTransform velo_to_cam = otl::RigidTransform::from_matrix(calibration.velo_to_cam.topRows<3>().cast<float>());
  std::printf("  %-22s P2 fx %.3f fy %.3f cx %.3f cy %.3f; velo->cam t (%.4f, %.4f, %.4f) m; imu->velo %s\n",
              sequence_calibration_title, p2(0, 0), p2(1, 1), p2(0, 2), p2(1, 2), static_cast<double>(velo_to_cam.translation.x()),
              static_cast<double>(velo_to_cam.translation.y()), static_cast<double>(velo_to_cam.translation.z()),
              calibration.has_imu_to_velo ? "present" : "absent");
}

bool print_detector_files(const kitti::DatasetLayout& layout, const Sequence& seq, std::vector<std::string>& warnings) {
  const std::string& sequence = seq.name;
  std::vector<int> frames;
  for (const Frame& f : seq.frames) frames.push_back(f.index);
  for (const kitti::DetectorFile& file : layout.detector_files) {
    if (file.sequence != sequence) continue;
    auto detections = kitti::read_detections(file.path, file.format, kitti::kWholeSequence, file.cls);
    if (!detections) {
      std::fprintf(stderr, "%s\n", detections.error().message.c_str());
      return false;
    }
    const auto said = kitti::suspicious_detections(detections.value(), file.path, frames);
    warnings.insert(warnings.end(), said.begin(), said.end());
    const auto counts = kitti::count_by_class(detections.value());
    std::printf("  detections %-34s (%s, %zu frames):", (file.detector + "/" + sequence + ".txt").c_str(),
                kitti::to_string(file.format), detections.value().size());
    for (std::size_t cls = 0; cls < counts.size(); ++cls) {
      if (counts[cls] != 0) std::printf(" %s %zu", kitti::to_string(static_cast<kitti::DetectionClass>(cls)), counts[cls]);
    }
    std::printf("\n");
  }
  return true;
}

kitti::Expected<Sequence> open_group(const kitti::DatasetGroup& group) {
  switch (group.kind) {
    case kitti::SequenceKind::tracking: return kitti::open_tracking_sequence(group.path, group.sequence);
    case kitti::SequenceKind::object: return kitti::open_object_benchmark(group.path);
    case kitti::SequenceKind::raw: return kitti::open_raw_drive(group.path);
  }
  return kitti::Error{group.path + ": unknown group"};
}

/// Prints what the group holds and appends what looks wrong in it to warnings.
bool print_group(const kitti::DatasetLayout& layout, const kitti::DatasetGroup& group, std::vector<std::string>& warnings) {
  auto sequence = open_group(group);
  if (!sequence) {
    std::fprintf(stderr, "%s\n", sequence.error().message.c_str());
    return false;
  }
  const auto said = kitti::suspicious_sequence(sequence.value());
  warnings.insert(warnings.end(), said.begin(), said.end());
  auto clouds = summarise_clouds(sequence.value());
  if (!clouds) {
    std::fprintf(stderr, "%s\n", clouds.error().message.c_str());
    return false;
  }
  std::printf("%s %s  (%s)\n", kitti::to_string(group.kind), sequence.value().name.c_str(), group.path.c_str());
  print_frames(sequence.value());
  print_clouds(clouds.value());
  print_labels(sequence.value());
  if (!sequence.value().oxts.empty()) std::printf("  %-22s %zu records\n", "oxts:", sequence.value().oxts.size());
  if (!sequence.value().frames.empty()) {
    const bool per_frame = group.kind == kitti::SequenceKind::object;
    print_calibration(*sequence.value().frames.front().calibration, per_frame ? "calib (first frame):" : "calibration:");
  }
  return group.kind != kitti::SequenceKind::tracking || print_detector_files(layout, sequence.value(), warnings);
}

}  // namespace

int run_info(const Args& args) {
  ParsedArgs p;
  const int usage = parse_or_report(spec_of("info"), args, p);
  if (usage >= 0) return usage;
  const Args& positional = p.inputs;
  const bool strict = p.has("--strict");
  auto layout = kitti::discover_dataset(positional.front());
  if (!layout) {
    std::fprintf(stderr, "%s\n", layout.error().message.c_str());
    return kExitFailure;
  }
  std::vector<std::string> warnings;
  for (const kitti::DatasetGroup& group : layout.value().groups) {
    if (!print_group(layout.value(), group, warnings)) return kExitFailure;
  }
  return kitti::report_suspicious("info", warnings, strict) ? kExitOk : kExitFailure;
}

}  // namespace otl::cli

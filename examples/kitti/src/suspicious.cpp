#include "otl/kitti/suspicious.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

namespace otl::kitti {
namespace {

bool absurd_box(const otl::Box2& b) noexcept {
  // The negated comparisons also catch NaN (the parsers refuse it; a caller's data may not).
  return !(b.x1 <= b.x2) || !(b.y1 <= b.y2) || !(std::fabs(b.x1) <= kMaxDetectionPixel) ||
         !(std::fabs(b.x2) <= kMaxDetectionPixel) || !(std::fabs(b.y1) <= kMaxDetectionPixel) ||
         !(std::fabs(b.y2) <= kMaxDetectionPixel);
}

/// The first of `count` findings in label files: its file and line.
struct LabelFinding {
  std::size_t count = 0;
  std::string path;
  std::size_t line = 0;
  std::string detail;  ///< about the first one

  void add(const std::string& file, std::size_t at, const std::string& what = std::string()) {
    if (count++ == 0) {
      path = file;
      line = at;
      detail = what;
    }
  }
  std::string where() const { return path + ":" + std::to_string(line); }
};

/// Tracking labels naming one (frame, track id) twice, and label 2D boxes that are inverted
/// or absurd, over every label file of seq.
void check_label_lines(const Sequence& seq, std::vector<std::string>& out) {
  LabelFinding duplicates, boxes;
  std::map<std::pair<int, int>, std::size_t> seen;  // (frame, track id) -> line
  for (const Frame& f : seq.frames) {
    for (const Label& l : f.labels) {
      if (absurd_box(l.box2)) boxes.add(f.labels_path, l.line);
      if (l.track_id < 0 || l.dont_care()) continue;  // object labels and DontCare regions have none
      const auto [at, fresh] = seen.emplace(std::make_pair(l.frame, l.track_id), l.line);
      if (!fresh) {
        duplicates.add(f.labels_path, l.line,
                       "frame " + std::to_string(l.frame) + " track id " + std::to_string(l.track_id) +
                           " is also on line " + std::to_string(at->second));
      }
    }
  }
  if (duplicates.count > 0) {
    out.push_back(duplicates.where() + ": " + duplicates.detail + " (" + std::to_string(duplicates.count) +
                  " labels repeat a (frame, track id): one object labelled twice, or two files joined)");
  }
  if (boxes.count > 0) {
    out.push_back(boxes.where() + ": " + std::to_string(boxes.count) +
                  " labels have a 2D box with x1 > x2, y1 > y2 or a corner beyond 1e5 px (the first on this line)");
  }
}

std::string boxes_warning(const std::string& where, std::size_t count) {
  return where + ": " + std::to_string(count) +
         " detections have x1 > x2, y1 > y2 or a corner beyond 1e5 px (they match nothing)";
}

/// Ego poses whose step between two frames disagrees with the oxts forward speed over the
/// frames' time difference (lines deleted or shuffled shift every later pose): the first such
/// step, or "".
std::string oxts_jump(const Sequence& seq, const std::vector<RigidTransform>& poses) {
  if (poses.size() != seq.frames.size()) return std::string();
  for (std::size_t i = 1; i < seq.frames.size(); ++i) {
    const Frame& a = seq.frames[i - 1];
    const Frame& b = seq.frames[i];
    if (!a.oxts || !b.oxts) continue;
    const double dt = b.timestamp_s - a.timestamp_s;
    const double expected = 0.5 * (std::fabs(a.oxts->forward_speed_mps()) + std::fabs(b.oxts->forward_speed_mps())) * dt;
    const double moved = static_cast<double>((poses[i].translation - poses[i - 1].translation).norm());
    // 1.5x the travelled distance plus 0.5 m: GPS/IMU noise and speed changes within a frame stay far below.
    if (moved > 1.5 * expected + 0.5 || moved < expected / 1.5 - 0.5) {
      char text[256];
      std::snprintf(text, sizeof(text),
                    ": the oxts poses of frames %d and %d are %.1f m apart where the speed gives %.1f m (oxts "
                    "lines missing or out of order?)",
                    a.index, b.index, moved, expected);
      return seq.path + text;
    }
  }
  return std::string();
}

/// The first pair of frames whose times do not increase, or "".
std::string time_goes_back(const Sequence& seq) {
  for (std::size_t i = 1; i < seq.frames.size(); ++i) {
    const Frame& a = seq.frames[i - 1];
    const Frame& b = seq.frames[i];
    if (!(b.timestamp_s > a.timestamp_s)) {
      char text[192];
      std::snprintf(text, sizeof(text), ": frame %d is at %.6f s, not after frame %d (%.6f s): time goes back or stands",
                    b.index, b.timestamp_s, a.index, a.timestamp_s);
      return seq.path + text;
    }
  }
  return std::string();
}

}  // namespace

std::vector<RigidTransform> frame_poses(const Sequence& seq) {
  std::vector<RigidTransform> out;
  if (seq.oxts.empty() || seq.frames.empty()) return out;
  const Frame& first = seq.frames.front();
  if (first.index < 0) return out;
  const auto poses = velodyne_poses(seq.oxts, *first.calibration, static_cast<std::size_t>(first.index));
  if (poses.empty()) return out;
  for (const Frame& f : seq.frames) {
    if (f.index < 0 || static_cast<std::size_t>(f.index) >= poses.size()) return {};
    out.push_back(poses[static_cast<std::size_t>(f.index)]);
  }
  return out;
}

std::vector<std::string> suspicious_sequence(const Sequence& seq) { return suspicious_sequence(seq, frame_poses(seq)); }

std::vector<std::string> suspicious_sequence(const Sequence& seq, const std::vector<RigidTransform>& poses) {
  std::vector<std::string> out;
  if (seq.labels_without_frame > 0) {
    out.push_back(seq.path + ": " + std::to_string(seq.labels_without_frame) +
                  " ground-truth labels for frames that have no cloud file");
  }
  std::size_t empty = 0, bad_labels = 0, bad_detections = 0;
  std::set<const Calibration*> calibrations;
  for (const Frame& f : seq.frames) {
    std::error_code ec;
    if (std::filesystem::file_size(f.cloud_path, ec) == 0 && !ec) ++empty;
    calibrations.insert(f.calibration.get());
    for (const Label& l : f.labels) {
      if (l.dont_care()) continue;
      const Eigen::Vector3d d = l.dimensions;
      if (!(d.minCoeff() > 0.0) || !(d.maxCoeff() <= kMaxLabelSizeM)) ++bad_labels;
    }
    for (const Detection& d : f.detections) bad_detections += absurd_box(d.box) ? 1U : 0U;
  }
  if (empty > 0) out.push_back(seq.path + ": " + std::to_string(empty) + " cloud files are empty (0 points)");
  if (bad_labels > 0) {
    out.push_back(seq.path + ": " + std::to_string(bad_labels) +
                  " labelled boxes have a size <= 0 or > 30 m (they match no cluster)");
  }
  if (bad_detections > 0) out.push_back(boxes_warning(seq.path, bad_detections));
  check_label_lines(seq, out);
  for (const Calibration* c : calibrations) {
    const double p2 = c->projection[2].leftCols<3>().determinant();
    const double rotation = c->velo_to_cam.topLeftCorner<3, 3>().determinant();
    if (!(std::fabs(p2) > 1e-9) || !(std::fabs(rotation - 1.0) < 0.01)) {
      out.push_back(seq.path + ": degenerate calibration (P2 determinant " + std::to_string(p2) +
                    ", Tr_velo_cam rotation determinant " + std::to_string(rotation) +
                    "): nothing projects into the camera");
      break;
    }
  }
  if (const std::string back = time_goes_back(seq); !back.empty()) out.push_back(back);
  if (const std::string jump = oxts_jump(seq, poses); !jump.empty()) out.push_back(jump);
  if (!seq.oxts.empty() && !seq.frames.empty() && poses.empty()) {
    out.push_back(seq.path + ": the oxts file has " + std::to_string(seq.oxts.size()) +
                  " records but the frames go to " + std::to_string(seq.frames.back().index) +
                  ": ego motion is off (tracking in the sensor frame)");
  }
  return out;
}

std::vector<std::string> suspicious_detections(const DetectionsByFrame& detections, const std::string& path,
                                               const std::vector<int>& frames) {
  std::vector<std::string> out;
  const std::set<int> known(frames.begin(), frames.end());
  std::size_t no_frame = 0, bad = 0;
  for (const auto& [frame, list] : detections) {
    if (!known.empty() && known.count(frame) == 0) no_frame += list.size();
    for (const Detection& d : list) bad += absurd_box(d.box) ? 1U : 0U;
  }
  if (no_frame > 0) {
    out.push_back(path + ": " + std::to_string(no_frame) +
                  " detections for frames the sequence does not hold (frames renumbered, or another sequence's file?)");
  }
  if (bad > 0) out.push_back(boxes_warning(path, bad));
  return out;
}

std::vector<std::string> suspicious_cloud(const PointCloud& cloud, const std::string& path) {
  std::vector<std::string> out;
  if (cloud.points.empty()) out.push_back(path + ": the cloud is empty (0 points)");
  if (cloud.non_finite > 0) {
    out.push_back(path + ": " + std::to_string(cloud.non_finite) + " of " + std::to_string(cloud.points.size()) +
                  " points have a NaN or infinite field (not clustered)");
  }
  return out;
}

bool report_suspicious(const char* command, const std::vector<std::string>& warnings, bool strict) {
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!strict || warnings.empty()) return true;
  std::fprintf(stderr, "otl %s: --strict: %zu warning(s), exiting with 1\n", command, warnings.size());
  return false;
}

}  // namespace otl::kitti

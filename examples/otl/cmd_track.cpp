// otl track: runs otl::track over a KITTI tracking sequence and writes the KITTI tracking
// results format; with ground truth present it prints CLEAR-MOT counts.
//
// Measurements: `gt-centres` (label_02 box centres in the velodyne frame, so the tracker is
// judged on real motion alone) or `detections` (3D boxes of a PointRCNN file).  Matching for
// the CLEAR-MOT counts: per frame, ground-truth objects (every non-DontCare label) and output
// tracks are paired by bird's-eye centre distance <= 2 m in the velodyne frame; a pair that was
// matched in the previous frame and is still within 2 m is kept first (CLEAR-MOT), the rest is
// paired greedily by increasing distance.  MOTA = 1 - (misses + false positives + ID switches)
// / ground-truth objects; MOTP = mean distance of the matched pairs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/track/tracker.hpp"

namespace otl::cli {
namespace {

constexpr const char* kName = "track";
constexpr double kMatchDistanceM = 2.0;

struct Options {
  std::string dir;
  std::string sequence = "0000";
  std::string measurements = "gt-centres";
  std::string detections;
  std::string format = "pointrcnn";
  bool ego = false;
  std::string out;
};

bool parse_options(const Args& args, Options& o, int& exit_code) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&](std::string& into) {
      if (i + 1 >= args.size()) return false;
      into = args[++i];
      return true;
    };
    std::string ego;
    bool ok = true;
    if (a == "--kitti-tracking") ok = value(o.dir);
    else if (a == "--sequence") ok = value(o.sequence);
    else if (a == "--measurements") ok = value(o.measurements);
    else if (a == "--detections") ok = value(o.detections);
    else if (a == "--format") ok = value(o.format);
    else if (a == "--out") ok = value(o.out);
    else if (a == "--ego") {
      ok = value(ego) && ego == "oxts";
      o.ego = true;
    } else {
      exit_code = usage_error(kName, "unknown argument " + a);
      return false;
    }
    if (!ok) {
      exit_code = usage_error(kName, "bad or missing value for " + a);
      return false;
    }
  }
  if (o.dir.empty()) {
    exit_code = usage_error(kName, "--kitti-tracking DIR is required");
    return false;
  }
  if (o.measurements != "gt-centres" && o.measurements != "detections") {
    exit_code = usage_error(kName, "--measurements must be gt-centres or detections");
    return false;
  }
  if (o.measurements == "detections" && (o.detections.empty() || o.format != "pointrcnn")) {
    exit_code = usage_error(kName, "--measurements detections needs --detections FILE --format pointrcnn");
    return false;
  }
  return true;
}

std::int32_t annotator_class(kitti::ObjectType type) {
  switch (type) {
    case kitti::ObjectType::car:
    case kitti::ObjectType::van:
      return 0;
    case kitti::ObjectType::pedestrian:
    case kitti::ObjectType::person_sitting:
      return 1;
    case kitti::ObjectType::cyclist:
      return 2;
    default:
      return track::kUnknownClass;
  }
}

track::Measurement measurement_from_box(const otl::Box3& box, std::int32_t cls, float score, std::uint32_t index) {
  track::Measurement m;
  m.x_m = box.center.x();
  m.y_m = box.center.y();
  m.z_m = box.center.z();
  m.box = box;
  m.annotator_class = cls;
  m.annotator_score = score;
  m.index = index;
  return m;
}

/// PointRCNN "frame,class,x1,y1,x2,y2,score,h,w,l,x,y,z,ry,alpha" 3D boxes (class 1 pedestrian,
/// 2 car, 3 cyclist; location = bottom centre in the rectified camera frame, like labels).
bool read_pointrcnn_boxes(const std::string& path, const kitti::Calibration& calib,
                          std::map<int, std::vector<track::Measurement>>& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double v[15];
    for (double& x : v) {
      if (!(ss >> x) || !std::isfinite(x)) {
        error = path + ":" + std::to_string(line_no) + ": expected 15 numeric fields";
        return false;
      }
    }
    kitti::Label label;
    label.dimensions = Eigen::Vector3d(v[7], v[8], v[9]);
    label.location = Eigen::Vector3d(v[10], v[11], v[12]);
    label.rotation_y = v[13];
    const int cls_code = static_cast<int>(v[1]);
    const std::int32_t cls = cls_code == 2 ? 0 : cls_code == 1 ? 1 : cls_code == 3 ? 2 : track::kUnknownClass;
    auto& frame = out[static_cast<int>(v[0])];
    frame.push_back(measurement_from_box(kitti::label_box_velodyne(label, calib), cls, static_cast<float>(v[6]),
                                         static_cast<std::uint32_t>(frame.size())));
  }
  return true;
}

struct OutputObject {
  std::uint32_t id = 0;
  otl::Box3 box;  ///< velodyne frame
  std::int32_t cls = track::kUnknownClass;
  float score = 1.0F;
};

/// The tracker's outputs of this frame, back in the velodyne frame.
std::vector<OutputObject> frame_outputs(const track::Tracker& tracker, const otl::RigidTransform* pose) {
  otl::StaticVector<track::TrackOutput, track::kMaxTracks> out;
  tracker.collect_output(out);
  const otl::RigidTransform to_sensor = pose != nullptr ? pose->inverse() : otl::RigidTransform{};
  const float pose_yaw = pose != nullptr ? std::atan2(pose->rotation(1, 0), pose->rotation(0, 0)) : 0.0F;
  std::vector<OutputObject> objects;
  for (const track::TrackOutput& o : out) {
    OutputObject obj;
    obj.id = o.id;
    obj.box = o.track->carried.box;
    const otl::Vec3f world(o.position.x(), o.position.y(), 0.0F);
    const otl::Vec3f sensor = to_sensor.apply(world);
    obj.box.center.x() = sensor.x();
    obj.box.center.y() = sensor.y();
    obj.box.yaw_rad = track::wrap_angle(o.yaw_rad - pose_yaw);
    obj.cls = o.label;
    obj.score = o.label == track::kUnknownClass ? 1.0F : o.label_score;
    objects.push_back(obj);
  }
  return objects;
}

void write_result(std::FILE* f, int frame, const OutputObject& obj, const kitti::Calibration& calib) {
  std::fputs(kitti::format_tracking_result(frame, static_cast<int>(obj.id), kitti::kitti_type_name(obj.cls), obj.box, obj.score,
                                           calib)
                 .c_str(),
             f);
}

/// CLEAR-MOT counting (see the file comment).
struct ClearMot {
  std::size_t gt = 0, matches = 0, misses = 0, false_positives = 0, id_switches = 0;
  double distance_sum = 0.0;
  std::map<int, std::uint32_t> last_match;  ///< GT track id -> tracker id it was last matched to
  std::map<int, std::uint32_t> previous;    ///< matches of the previous frame

  void frame(const std::vector<std::pair<int, otl::Vec2f>>& truth, const std::vector<OutputObject>& outputs) {
    std::map<int, std::uint32_t> now;
    std::set<std::size_t> used_outputs;
    std::set<std::size_t> used_truth;
    const auto distance = [&](std::size_t t, std::size_t o) {
      return static_cast<double>((truth[t].second - outputs[o].box.center.head<2>()).norm());
    };
    const auto match = [&](std::size_t t, std::size_t o) {
      used_truth.insert(t);
      used_outputs.insert(o);
      now[truth[t].first] = outputs[o].id;
      distance_sum += distance(t, o);
      ++matches;
    };
    for (std::size_t t = 0; t < truth.size(); ++t) {  // keep last frame's pairs that still fit
      const auto prev = previous.find(truth[t].first);
      if (prev == previous.end()) continue;
      for (std::size_t o = 0; o < outputs.size(); ++o) {
        if (outputs[o].id == prev->second && !used_outputs.count(o) && distance(t, o) <= kMatchDistanceM) match(t, o);
      }
    }
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> pairs;
    for (std::size_t t = 0; t < truth.size(); ++t) {
      for (std::size_t o = 0; o < outputs.size(); ++o) {
        if (!used_truth.count(t) && !used_outputs.count(o) && distance(t, o) <= kMatchDistanceM) {
          pairs.push_back({distance(t, o), {t, o}});
        }
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& p : pairs) {
      if (!used_truth.count(p.second.first) && !used_outputs.count(p.second.second)) match(p.second.first, p.second.second);
    }
    for (const auto& kv : now) {
      const auto last = last_match.find(kv.first);
      if (last != last_match.end() && last->second != kv.second) ++id_switches;
      last_match[kv.first] = kv.second;
    }
    gt += truth.size();
    misses += truth.size() - used_truth.size();
    false_positives += outputs.size() - used_outputs.size();
    previous = now;
  }
};

}  // namespace

int run_track(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options(args, o, exit_code)) return exit_code;
  auto opened = kitti::open_tracking_sequence(o.dir, o.sequence);
  if (!opened) {
    std::fprintf(stderr, "%s\n", opened.error().message.c_str());
    return kExitFailure;
  }
  const kitti::Sequence& seq = opened.value();
  if (seq.frames.empty()) {
    std::fprintf(stderr, "%s: no frames in sequence %s\n", o.dir.c_str(), o.sequence.c_str());
    return kExitFailure;
  }
  const kitti::Calibration& calib = *seq.frames.front().calibration;
  std::map<int, std::vector<track::Measurement>> detections;
  std::string error;
  if (o.measurements == "detections" && !read_pointrcnn_boxes(o.detections, calib, detections, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  // Poses relative to the first frame, so the world frame starts at the sensor.
  const auto first_frame = static_cast<std::size_t>(seq.frames.empty() ? 0 : seq.frames.front().index);
  const std::vector<otl::RigidTransform> poses =
      o.ego ? kitti::velodyne_poses(seq.oxts, calib, first_frame) : std::vector<otl::RigidTransform>{};
  if (o.ego && poses.size() <= static_cast<std::size_t>(seq.frames.back().index)) {
    std::fprintf(stderr, "%s: --ego oxts needs an oxts record for every frame\n", o.dir.c_str());
    return kExitFailure;
  }
  std::FILE* out = o.out.empty() ? nullptr : std::fopen(o.out.c_str(), "w");
  if (!o.out.empty() && out == nullptr) {
    std::fprintf(stderr, "%s: cannot write\n", o.out.c_str());
    return kExitFailure;
  }
  track::TrackerConfig config;
  std::vector<unsigned char> buffer(track::Tracker::required_bytes(config));
  otl::Arena arena(buffer.data(), buffer.size());
  track::Tracker tracker;
  if (tracker.init(config, arena) != Status::ok) {
    std::fprintf(stderr, "otl track: tracker init failed\n");
    return kExitFailure;
  }
  ClearMot mot;
  bool has_truth = false;
  std::set<std::uint32_t> ids;
  for (const kitti::Frame& frame : seq.frames) {
    std::vector<track::Measurement> meas;
    std::vector<std::pair<int, otl::Vec2f>> truth;
    for (const kitti::Label& label : frame.labels) {
      if (label.dont_care() || label.track_id < 0) continue;
      const otl::Box3 box = kitti::label_box_velodyne(label, *frame.calibration);
      truth.push_back({label.track_id, box.center.head<2>()});
      if (o.measurements == "gt-centres") {
        meas.push_back(measurement_from_box(box, annotator_class(label.type), 1.0F,
                                            static_cast<std::uint32_t>(label.track_id)));
      }
    }
    if (o.measurements == "detections") meas = detections[frame.index];
    has_truth = has_truth || frame.has_labels;
    const otl::RigidTransform* pose = o.ego ? &poses[static_cast<std::size_t>(frame.index)] : nullptr;
    track::FrameInput in;
    in.timestamp_s = frame.timestamp_s;
    in.frame = static_cast<std::uint32_t>(frame.index);
    in.measurements = otl::Span<const track::Measurement>(meas.data(), meas.size());
    in.sensor_to_world = pose;
    track::FrameReport report;
    const Status status = tracker.step(in, report);
    if (status != Status::ok) {
      std::fprintf(stderr, "frame %d: %s (faults 0x%x)\n", frame.index, otl::to_string(status), report.faults);
    }
    if ((report.faults & track::kFaultClockReanchored) != 0U) {
      std::fprintf(stderr, "frame %d: %s, %.3f s since the last frame, %u frames missed: %zu tracks closed, %zu coasted across\n",
                   frame.index, (report.faults & track::kFaultTimeGap) != 0U ? "time gap" : "clock went back",
                   report.dt_s, report.frames_missed, report.tracks_gap_closed, report.tracks_bridged);
    }
    const std::vector<OutputObject> outputs = frame_outputs(tracker, pose);
    for (const OutputObject& obj : outputs) {
      ids.insert(obj.id);
      if (out != nullptr) write_result(out, frame.index, obj, *frame.calibration);
    }
    if (frame.has_labels) mot.frame(truth, outputs);
  }
  if (out != nullptr) std::fclose(out);
  std::printf("frames %zu, output tracks %zu\n", seq.frames.size(), ids.size());
  if (has_truth && mot.gt > 0) {
    const double mota =
        1.0 - static_cast<double>(mot.misses + mot.false_positives + mot.id_switches) / static_cast<double>(mot.gt);
    std::printf("CLEAR-MOT (bird's-eye centre distance <= %.1f m): GT objects %zu, matches %zu, misses %zu, "
                "false positives %zu, ID switches %zu, MOTA %.4f, MOTP %.3f m\n",
                kMatchDistanceM, mot.gt, mot.matches, mot.misses, mot.false_positives, mot.id_switches, mota,
                mot.matches > 0 ? mot.distance_sum / static_cast<double>(mot.matches) : 0.0);
  }
  return kExitOk;
}

}  // namespace otl::cli

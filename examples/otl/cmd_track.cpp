// otl track: runs otl::track over a KITTI tracking sequence and writes the KITTI tracking
// results format; with ground truth present it prints the KITTI-style 3D MOT evaluation
// (mot_eval.hpp: CLEAR MOT with the devkit's rules, sAMOTA / AMOTA) per class, and the
// legacy centre-distance counts.  `--evaluate RESULTS` scores an existing results file.
//
// Measurements: `gt-centres` (label_02 box centres in the velodyne frame, so the tracker is
// judged on real motion alone) or `detections` (3D boxes of PointRCNN files).  Legacy counts:
// per frame, ground-truth objects (every non-DontCare label) and output tracks are paired by
// bird's-eye centre distance <= 2 m in the velodyne frame; a pair that was matched in the
// previous frame and is still within 2 m is kept first, the rest is paired greedily by
// increasing distance.  MOTA = 1 - (misses + false positives + ID switches) / ground-truth
// objects; MOTP = mean distance of the matched pairs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ab3dmot_baseline.hpp"
#include "args.hpp"
#include "command.hpp"
#include "mot_eval.hpp"
#include "otl/kitti/suspicious.hpp"
#include "otl/kitti/calibration.hpp"
#include "otl/kitti/detections.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/kitti/dataset.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/posix/file.hpp"
#include "otl/track/tracker.hpp"

namespace otl::cli {
namespace {

constexpr const char* kName = "track";
constexpr double kMatchDistanceM = 2.0;

struct Options {
  std::string dir;
  std::string sequence = "0000";
  std::string measurements = "gt-centres";
  std::vector<std::string> detections;
  std::string format = "pointrcnn";
  std::string ego = "auto";  ///< auto (oxts when present), oxts, none
  std::string tracker = "otl";  ///< otl (otl::track) or ab3dmot (the baseline, ab3dmot_baseline.hpp)
  std::string out;
  std::string evaluate;      ///< score this results file instead of tracking
  /// Per class (car, pedestrian, cyclist); NaN = the default of the measurement kind.
  float min_score[track::kScoredClassCount] = {NAN, NAN, NAN};
  std::vector<mot::EvalClass> eval_classes = {mot::EvalClass::car, mot::EvalClass::pedestrian, mot::EvalClass::cyclist};
  std::vector<double> eval_iou = {0.25, 0.7};
  double eval_distance_m = 2.0;
  bool eval_dont_care = true;
  bool sweep = true;
  bool list_false_positives = false;  ///< --eval-list-fp: (frame, id) of every FP at the best MOTA
  bool strict = false;                ///< --strict: suspicious input is an error (exit 1)
};

/// Default detection score thresholds of `otl track` for PointRCNN (raw logits), per class
/// (docs/design/track.md, "otl track").
constexpr float kPointRcnnMinScore[track::kScoredClassCount] = {0.5F, 0.5F, 0.5F};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

bool parse_double(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(out);
}

int class_index(const std::string& name) {
  if (name == "car") return 0;
  if (name == "pedestrian") return 1;
  if (name == "cyclist") return 2;
  return -1;
}

bool parse_min_score(const std::string& v, Options& o) {
  const std::size_t eq = v.find('=');
  if (eq == std::string::npos) return false;
  const int cls = class_index(v.substr(0, eq));
  double score = 0.0;
  if (cls < 0 || !parse_double(v.substr(eq + 1), score)) return false;
  o.min_score[cls] = static_cast<float>(score);
  return true;
}

bool parse_eval_classes(const std::string& v, Options& o) {
  o.eval_classes.clear();
  for (const std::string& name : split(v, ',')) {
    mot::EvalClass c;
    if (!mot::parse_eval_class(name, c)) return false;
    o.eval_classes.push_back(c);
  }
  return !o.eval_classes.empty();
}

bool parse_iou_list(const std::string& v, Options& o) {
  o.eval_iou.clear();
  for (const std::string& item : split(v, ',')) {
    double x = 0.0;
    if (!parse_double(item, x) || !(x > 0.0) || x > 1.0) return false;
    o.eval_iou.push_back(x);
  }
  return true;
}

bool parse_options(const Args& args, Options& o, int& exit_code) {
  ParsedArgs p;
  exit_code = parse_or_report(spec_of(kName), args, p);
  if (exit_code >= 0) return false;
  o.dir = p.inputs.front();
  o.sequence = p.text("--sequence");
  o.measurements = p.text("--measurements");
  o.detections = p.all("--detections");
  o.format = p.text("--format");
  o.tracker = p.text("--tracker");
  o.out = p.text("--out");
  o.evaluate = p.text("--evaluate");
  o.ego = p.text("--ego");
  o.eval_distance_m = p.number("--eval-distance");
  o.eval_dont_care = p.text("--eval-dontcare") == "on";
  o.sweep = !p.has("--no-sweep");
  o.strict = p.has("--strict");
  o.list_false_positives = p.has("--eval-list-fp");
  for (const std::string& v : p.all("--min-score")) {
    if (!parse_min_score(v, o)) {
      exit_code = usage_error(kName, "--min-score '" + v + "': expected CLASS=S with CLASS car, pedestrian or cyclist");
      return false;
    }
  }
  if (!parse_eval_classes(p.text("--eval-classes"), o)) {
    exit_code = usage_error(kName, "--eval-classes '" + p.text("--eval-classes") +
                                       "': expected a comma-separated list of car, pedestrian, cyclist");
    return false;
  }
  if (!parse_iou_list(p.text("--eval-iou"), o)) {
    exit_code = usage_error(kName, "--eval-iou '" + p.text("--eval-iou") + "': expected numbers in (0, 1], comma-separated");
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

std::int32_t annotator_class(kitti::DetectionClass cls) {
  switch (cls) {
    case kitti::DetectionClass::car: return 0;
    case kitti::DetectionClass::pedestrian: return 1;
    case kitti::DetectionClass::cyclist: return 2;
    default: return track::kUnknownClass;
  }
}

/// The 3D boxes of a PointRCNN file (kitti::read_detections, the one range-checked parser of
/// the format), velodyne frame, per frame.
bool read_pointrcnn_boxes(const std::string& path, const kitti::Calibration& calib,
                          std::map<int, std::vector<track::Measurement>>& out, std::string& error) {
  auto parsed = kitti::read_detections(path, kitti::DetectionFormat::pointrcnn);
  if (!parsed) {
    error = parsed.error().message;
    return false;
  }
  for (const auto& [frame_index, detections] : parsed.value()) {
    auto& frame = out[frame_index];
    for (const kitti::Detection& d : detections) {
      kitti::Label label;
      label.dimensions = Eigen::Vector3d(d.box3d.height_m, d.box3d.width_m, d.box3d.length_m);
      label.location = Eigen::Vector3d(d.box3d.x_m, d.box3d.y_m, d.box3d.z_m);
      label.rotation_y = d.box3d.rotation_y_rad;
      frame.push_back(measurement_from_box(kitti::label_box_velodyne(label, calib), annotator_class(d.cls), d.score,
                                           static_cast<std::uint32_t>(frame.size())));
    }
  }
  return true;
}

struct OutputObject {
  std::uint32_t id = 0;
  otl::Box3 box;  ///< velodyne frame
  std::int32_t cls = track::kUnknownClass;
  float score = 1.0F;
};

float yaw_of(const otl::RigidTransform& pose) { return std::atan2(pose.rotation(1, 0), pose.rotation(0, 0)); }

/// The tracker's outputs of this frame, back in the velodyne frame: filtered position, centre
/// height, size and heading.
std::vector<OutputObject> frame_outputs(const track::Tracker& tracker, const otl::RigidTransform* pose) {
  otl::StaticVector<track::TrackOutput, track::kMaxTracks> out;
  tracker.collect_output(out);
  const otl::RigidTransform to_sensor = pose != nullptr ? pose->inverse() : otl::RigidTransform{};
  const float pose_yaw = pose != nullptr ? yaw_of(*pose) : 0.0F;
  std::vector<OutputObject> objects;
  for (const track::TrackOutput& o : out) {
    OutputObject obj;
    obj.id = o.id;
    obj.box.center = to_sensor.apply(otl::Vec3f(o.position.x(), o.position.y(), o.z_m));
    obj.box.size = o.size_m;
    obj.box.yaw_rad = track::wrap_angle(o.yaw_rad - pose_yaw);
    obj.cls = o.label;
    obj.score = o.label == track::kUnknownClass ? 1.0F : o.label_score;
    objects.push_back(obj);
  }
  return objects;
}

/// The AB3DMOT baseline, one tracker per class as AB3DMOT runs (measurements of unknown class
/// are not tracked); output ids are (baseline id) * 4 + class, so the classes never share one.
struct Baseline {
  ab3dmot::Tracker per_class[track::kScoredClassCount];

  std::vector<OutputObject> step(const std::vector<track::Measurement>& meas, const otl::RigidTransform* pose,
                                 const float (&min_score)[track::kScoredClassCount]) {
    const float pose_yaw = pose != nullptr ? yaw_of(*pose) : 0.0F;
    const otl::RigidTransform to_sensor = pose != nullptr ? pose->inverse() : otl::RigidTransform{};
    std::vector<OutputObject> objects;
    for (std::size_t c = 0; c < track::kScoredClassCount; ++c) {
      std::vector<ab3dmot::Detection> detections;
      for (const track::Measurement& m : meas) {
        if (m.annotator_class != static_cast<std::int32_t>(c) || m.annotator_score < min_score[c]) continue;
        ab3dmot::Detection d{m.box, m.annotator_score};
        if (pose != nullptr) {
          d.box.center = pose->apply(m.box.center);
          d.box.yaw_rad = track::wrap_angle(m.box.yaw_rad + pose_yaw);
        }
        detections.push_back(d);
      }
      std::vector<ab3dmot::Output> out;
      per_class[c].step(detections, out);
      for (const ab3dmot::Output& o : out) {
        OutputObject obj;
        obj.id = o.id * 4U + static_cast<std::uint32_t>(c);
        obj.box = o.box;
        obj.box.center = to_sensor.apply(o.box.center);
        obj.box.yaw_rad = track::wrap_angle(o.box.yaw_rad - pose_yaw);
        obj.cls = static_cast<std::int32_t>(c);
        obj.score = o.score;
        objects.push_back(obj);
      }
    }
    return objects;
  }
};

/// Legacy CLEAR-MOT counting (see the file comment).
struct LegacyCounts {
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

  void print() const {
    const double mota = 1.0 - static_cast<double>(misses + false_positives + id_switches) / static_cast<double>(gt);
    std::printf("legacy counts (bird's-eye centre distance <= %.1f m, velodyne frame, every label, every output): GT objects %zu, "
                "matches %zu, misses %zu, false positives %zu, ID switches %zu, MOTA %.4f, MOTP %.3f m\n",
                kMatchDistanceM, gt, matches, misses, false_positives, id_switches, mota,
                matches > 0 ? distance_sum / static_cast<double>(matches) : 0.0);
  }
};

bool class_present(const std::vector<mot::FrameRecords>& frames, mot::EvalClass c) {
  const kitti::ObjectType t = c == mot::EvalClass::car          ? kitti::ObjectType::car
                              : c == mot::EvalClass::pedestrian ? kitti::ObjectType::pedestrian
                                                                : kitti::ObjectType::cyclist;
  for (const mot::FrameRecords& f : frames) {
    for (const kitti::Label& l : f.truth) {
      if (l.type == t) return true;
    }
  }
  return false;
}

void print_counts(const char* what, const mot::ClearMot& m, bool distance) {
  std::printf("  %-26s MOTA %.4f  MOTP %.4f%s  TP %zu  FP %zu  FN %zu  IDS %zu  FRAG %zu  mismatches %zu  "
              "MT %zu  PT %zu  ML %zu  recall %.4f  precision %.4f  ids %zu  (GT %zu, ignored GT %zu, ignored outputs %zu)\n",
              what, m.mota(), m.motp(), distance ? " m" : "", m.tp, m.fp, m.fn, m.id_switches, m.fragmentations,
              m.mismatches, m.mostly_tracked, m.partly_tracked, m.mostly_lost, m.recall(), m.precision(), m.output_ids,
              m.gt, m.ignored_gt, m.ignored_outputs);
}

/// The KITTI-style evaluation of every class with ground truth, per matching criterion.
void print_evaluation(const std::vector<mot::FrameRecords>& frames, const Options& o) {
  for (const mot::EvalClass cls : o.eval_classes) {
    if (!class_present(frames, cls)) continue;
    std::vector<mot::EvalOptions> criteria;
    for (const double iou : o.eval_iou) {
      mot::EvalOptions e;
      e.cls = cls;
      e.matching = mot::Matching::iou_3d;
      e.min_iou = iou;
      e.dont_care = o.eval_dont_care;
      criteria.push_back(e);
    }
    mot::EvalOptions d;
    d.cls = cls;
    d.matching = mot::Matching::centre_distance;
    d.max_distance_m = o.eval_distance_m;
    d.dont_care = o.eval_dont_care;
    criteria.push_back(d);
    for (const mot::EvalOptions& e : criteria) {
      const bool distance = e.matching == mot::Matching::centre_distance;
      char title[160];
      std::snprintf(title, sizeof(title), "%s, %s %.2f%s, DontCare %s", mot::to_string(cls),
                    distance ? "centre distance <=" : "3D IoU >=", distance ? e.max_distance_m : e.min_iou,
                    distance ? " m" : "", e.dont_care ? "on" : "off");
      if (!o.sweep) {
        std::printf("KITTI 3D MOT: %s\n", title);
        print_counts("every output:", mot::evaluate(frames, e), distance);
        continue;
      }
      const mot::Sweep s = mot::evaluate_sweep(frames, e);
      std::printf("KITTI 3D MOT: %s: sAMOTA %.4f  AMOTA %.4f  AMOTP %.4f  (%zu of %zu recall steps reached)\n", title,
                  s.samota, s.amota, s.amotp, s.points.size(), s.recall_steps);
      print_counts("every output:", s.all, distance);
      char best[64];
      std::snprintf(best, sizeof(best), "best MOTA, score >= %.3f:", s.best_threshold);
      print_counts(best, s.best, distance);
      if (o.list_false_positives) {
        std::printf("  false positives at the best MOTA (frame:id):");
        for (const auto& [frame, id] : s.best.false_positive_records) std::printf(" %d:%d", frame, id);
        std::printf("\n");
      }
    }
  }
}

std::vector<mot::FrameRecords> records_from(const kitti::Sequence& seq, const std::vector<kitti::Label>& outputs) {
  std::vector<mot::FrameRecords> frames;
  std::map<int, std::size_t> index;
  for (const kitti::Frame& f : seq.frames) {
    if (!f.has_labels) continue;
    index[f.index] = frames.size();
    mot::FrameRecords r;
    r.frame = f.index;
    r.truth = f.labels;
    frames.push_back(std::move(r));
  }
  for (const kitti::Label& l : outputs) {
    const auto it = index.find(l.frame);
    if (it != index.end()) frames[it->second].outputs.push_back(l);
  }
  return frames;
}

int evaluate_file(const Options& o, const kitti::Sequence& seq) {
  auto results = kitti::read_tracking_labels(o.evaluate);
  if (!results) {
    std::fprintf(stderr, "%s\n", results.error().message.c_str());
    return kExitFailure;
  }
  const std::vector<mot::FrameRecords> frames = records_from(seq, results.value());
  if (frames.empty()) {
    std::fprintf(stderr, "%s: no labelled frames to evaluate against\n", o.dir.c_str());
    return kExitFailure;
  }
  print_evaluation(frames, o);
  return kExitOk;
}

}  // namespace

int run_track(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options(args, o, exit_code)) return exit_code;
  auto training = kitti::find_tracking_sequence(o.dir, o.sequence);  // a KITTI root too, as replay
  if (!training) {
    std::fprintf(stderr, "%s\n", training.error().message.c_str());
    return kExitFailure;
  }
  auto opened = kitti::open_tracking_sequence(training.value(), o.sequence);
  if (!opened) {
    std::fprintf(stderr, "%s\n", opened.error().message.c_str());
    return kExitFailure;
  }
  const kitti::Sequence& seq = opened.value();
  if (!kitti::report_suspicious(kName, kitti::suspicious_sequence(seq), o.strict)) return kExitFailure;
  if (seq.frames.empty()) {
    std::fprintf(stderr, "%s: no frames in sequence %s\n", o.dir.c_str(), o.sequence.c_str());
    return kExitFailure;
  }
  if (!o.evaluate.empty()) return evaluate_file(o, seq);
  const kitti::Calibration& calib = *seq.frames.front().calibration;
  std::map<int, std::vector<track::Measurement>> detections;
  std::string error;
  for (const std::string& file : o.detections) {
    std::map<int, std::vector<track::Measurement>> one;
    if (o.measurements == "detections" && !read_pointrcnn_boxes(file, calib, one, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitFailure;
    }
    for (auto& kv : one) {
      auto& frame = detections[kv.first];
      for (track::Measurement& m : kv.second) {
        m.index = static_cast<std::uint32_t>(frame.size());
        frame.push_back(m);
      }
    }
  }
  // Poses relative to the first frame, so the world frame starts at the sensor.
  const auto first_frame = static_cast<std::size_t>(seq.frames.front().index);
  const bool poses_present = seq.oxts.size() > static_cast<std::size_t>(seq.frames.back().index);
  if (o.ego == "oxts" && !poses_present) {
    std::fprintf(stderr, "%s: --ego oxts needs an oxts record for every frame\n", o.dir.c_str());
    return kExitFailure;
  }
  const bool ego = o.ego == "oxts" || (o.ego == "auto" && poses_present);
  const std::vector<otl::RigidTransform> poses =
      ego ? kitti::velodyne_poses(seq.oxts, calib, first_frame) : std::vector<otl::RigidTransform>{};
  // The results file is written atomically at the end; an unwritable --out fails before the work.
  if (!o.out.empty() && !posix::check_writable(o.out, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  track::TrackerConfig config;
  for (std::size_t c = 0; c < track::kScoredClassCount; ++c) {
    if (!std::isnan(o.min_score[c])) {
      config.min_detection_score[c] = o.min_score[c];
    } else if (o.measurements == "detections") {
      config.min_detection_score[c] = kPointRcnnMinScore[c];
    }
  }
  std::vector<unsigned char> buffer(track::Tracker::required_bytes(config));
  otl::Arena arena(buffer.data(), buffer.size());
  track::Tracker tracker;
  if (tracker.init(config, arena) != Status::ok) {
    std::fprintf(stderr, "otl track: tracker init failed\n");
    return kExitFailure;
  }
  // The baseline takes every detection unless --min-score is given (AB3DMOT's KITTI
  // configuration has no score threshold).
  std::unique_ptr<Baseline> baseline = o.tracker == "ab3dmot" ? std::make_unique<Baseline>() : nullptr;
  float baseline_min_score[track::kScoredClassCount];
  for (std::size_t c = 0; c < track::kScoredClassCount; ++c) {
    baseline_min_score[c] = std::isnan(o.min_score[c]) ? -std::numeric_limits<float>::infinity() : o.min_score[c];
  }
  LegacyCounts legacy;
  bool has_truth = false;
  std::set<std::uint32_t> ids;
  std::string results_text;
  std::vector<double> step_ms;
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
    const otl::RigidTransform* pose = ego ? &poses[static_cast<std::size_t>(frame.index)] : nullptr;
    track::FrameInput in;
    in.timestamp_s = frame.timestamp_s;
    in.frame = static_cast<std::uint32_t>(frame.index);
    in.measurements = otl::Span<const track::Measurement>(meas.data(), meas.size());
    in.sensor_to_world = pose;
    track::FrameReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const Status status = baseline ? Status::ok : tracker.step(in, report);
    const std::vector<OutputObject> outputs =
        baseline ? baseline->step(meas, pose, baseline_min_score) : frame_outputs(tracker, pose);
    step_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (status != Status::ok) {
      std::fprintf(stderr, "frame %d: %s (faults 0x%x)\n", frame.index, otl::to_string(status), report.faults);
    }
    if ((report.faults & track::kFaultClockReanchored) != 0U) {
      std::fprintf(stderr, "frame %d: %s, %.3f s since the last frame, %u frames missed: %zu tracks closed, %zu coasted across\n",
                   frame.index, (report.faults & track::kFaultTimeGap) != 0U ? "time gap" : "clock went back",
                   report.dt_s, report.frames_missed, report.tracks_gap_closed, report.tracks_bridged);
    }
    for (const OutputObject& obj : outputs) {
      ids.insert(obj.id);
      results_text += kitti::format_tracking_result(frame.index, static_cast<int>(obj.id), kitti::kitti_type_name(obj.cls),
                                                    obj.box, obj.score, *frame.calibration);
    }
    if (frame.has_labels) legacy.frame(truth, outputs);
  }
  if (!o.out.empty() && !posix::write_file_atomic(o.out, results_text.data(), results_text.size(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());  // the previous results file, if any, is untouched
    return kExitFailure;
  }
  std::vector<double> sorted = step_ms;
  std::sort(sorted.begin(), sorted.end());
  double total_ms = 0.0;
  for (const double t : step_ms) total_ms += t;
  std::printf("tracker %s, frames %zu, output tracks %zu, ego %s; tracker step + output %.4f ms/frame mean, %.4f median\n",
              baseline ? "ab3dmot (baseline)" : "otl", seq.frames.size(), ids.size(), ego ? "oxts" : "none (sensor frame)",
              total_ms / static_cast<double>(step_ms.size()), sorted[sorted.size() / 2]);
  if (has_truth && legacy.gt > 0) {
    legacy.print();
    auto written = kitti::parse_tracking_labels(results_text, "otl track results");
    if (!written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return kExitFailure;
    }
    print_evaluation(records_from(seq, written.value()), o);
  }
  return kExitOk;
}

}  // namespace otl::cli

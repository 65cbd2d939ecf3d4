// `otl replay --synth`: a drive of `otl synth` generated frame by frame as it is replayed.
// Each frame goes through the text `otl synth` would write and the readers that would load
// it, so it equals the frame read back from disk, bit for bit (tests/test_replay_synth.cpp).

#include "synthetic_drive.hpp"

#include <cstdio>

#include "otl/kitti/calibration.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/oxts.hpp"
#include "otl/synth/camera.hpp"
#include "otl/synth/writers.hpp"

namespace otl::replay {

namespace {

std::string frame_name(const synth::SynthConfig& config, int frame) {
  char name[64];
  std::snprintf(name, sizeof(name), "/velodyne/%s/%06d.bin", config.sequence.c_str(), frame);
  return "synth:" + std::to_string(config.seed) + name;
}

}  // namespace

void SyntheticDrive::restart() {
  generator_ = std::make_unique<synth::Generator>(config_);
  previous_speed_mps_ = config_.scene.ego_speed_mps;  // what `otl synth` takes before frame 0
}

bool SyntheticDrive::step_oxts(kitti::OxtsRecord& record, std::string& error) {
  const std::string line = synth::oxts_line(scratch_, previous_speed_mps_, config_.scene.frame_period_s);
  previous_speed_mps_ = scratch_.ego_speed_mps;
  auto parsed = kitti::parse_oxts(line, frame_name(config_, scratch_.frame) + " (oxts)");
  if (!parsed || parsed.value().size() != 1) {
    error = parsed ? "synthetic oxts line did not parse as one record" : parsed.error().message;
    return false;
  }
  record = parsed.value().front();
  if (scratch_.frame == 0) first_ = record;
  return true;
}

bool SyntheticDrive::attach_labels(SourceFrame& out, std::string& error) const {
  out.frame.has_labels = labels_;
  if (!labels_) return true;
  std::string text;
  for (const synth::GtObject& o : scratch_.objects) text += synth::label_line(scratch_.frame, o);
  auto labels = kitti::parse_tracking_labels(text, out.frame.cloud_path + " (labels)");
  if (!labels) {
    error = labels.error().message;
    return false;
  }
  out.frame.labels = labels.take();
  return true;
}

bool SyntheticDrive::attach_detections(SourceFrame& out, std::string& error) const {
  if (config_.detector.mode == synth::DetectorConfig::Mode::none) return true;
  std::string text;
  for (const synth::Detection& d : scratch_.detections) text += synth::coco_detection_line(scratch_.frame, d);
  auto detections = kitti::parse_detections(text, out.frame.cloud_path + " (detections)", kitti::DetectionFormat::yolov8);
  if (!detections) {
    error = detections.error().message;
    return false;
  }
  const auto found = detections.value().find(scratch_.frame);
  if (found != detections.value().end()) out.frame.detections = found->second;
  return true;
}

bool SyntheticDrive::load(std::size_t position, SourceFrame& out, std::string& error) {
  const int wanted = static_cast<int>(position);
  if (generator_ == nullptr || generator_->next_frame() > wanted) restart();
  kitti::OxtsRecord record;
  while (generator_->next_frame() < wanted) {
    generator_->skip(scratch_);
    if (!step_oxts(record, error)) return false;
  }
  generator_->generate(scratch_);
  if (!step_oxts(record, error)) return false;
  out = SourceFrame{};
  kitti::Frame& f = out.frame;
  f.index = scratch_.frame;
  f.timestamp_s = f.index * kitti::kFramePeriodS;  // as the tracking reader sets it
  f.cloud_path = frame_name(config_, f.index);
  f.calibration = calibration_;
  f.oxts = record;
  if (!attach_labels(out, error) || !attach_detections(out, error)) return false;
  out.points = scratch_.sweep.points;  // float32 already: the .bin round trip is exact
  const std::vector<kitti::OxtsRecord> records =
      f.index == 0 ? std::vector<kitti::OxtsRecord>{record} : std::vector<kitti::OxtsRecord>{first_, record};
  const auto poses = kitti::velodyne_poses(records, *calibration_, 0);
  if (!poses.empty()) out.pose = poses.back();
  return true;
}

kitti::Expected<Source> open_synthetic_source(const synth::SynthConfig& config, const SourceOptions& options) {
  const std::string invalid = config.validate();
  if (!invalid.empty()) return kitti::Error{"--synth: invalid drive: " + invalid};
  if (!options.detections.empty() || !options.detector.empty() || !options.format.empty() ||
      options.layout != "auto") {
    return kitti::Error{"--synth generates its drive and its detections: --layout, --detections, --detector FAMILY "
                        "and --format do not apply"};
  }
  auto calibration = kitti::parse_calibration(synth::KittiCalibration::tracking_0000().tracking_text(),
                                              "synth (built-in calibration)");
  if (!calibration) return calibration.error();
  Source out;
  out.sequence.kind = kitti::SequenceKind::tracking;
  out.sequence.name = config.sequence;
  out.sequence.path = "synth:" + std::to_string(config.seed);
  out.has_labels = options.labels;
  if (config.detector.mode != synth::DetectorConfig::Mode::none) {
    DetectionFileUse use;
    use.path = out.sequence.path + "/detections/yolo_coco/" + config.sequence + ".txt (generated)";
    use.detector = "yolo_coco";
    use.format = kitti::DetectionFormat::yolov8;
    out.detection_files.push_back(use);
    out.detector = "yolo_coco";
  }
  out.synthetic = std::make_shared<SyntheticDrive>(
      config, std::make_shared<const kitti::Calibration>(calibration.take()), options.labels);
  return out;
}

}  // namespace otl::replay

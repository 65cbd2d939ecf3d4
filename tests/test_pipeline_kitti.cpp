// The pipeline on the real shared KITTI tracking sequence 0000 (every shipped sweep, 20..129
// today) with its camera detections, scored against the ground-truth boxes: issue 9's
// pseudo-label precision bar for cars with the paper's thresholds, for the COCO-trained
// YOLOv8 (yolov8s_coco_filtered: frames 100..129 only) and the KITTI-trained RRC
// (rrc_Car + rrc_Pedestrian, the auto-discovered default).  Recall at the paper thresholds
// and at 0.5 for every class is printed for docs/design/label.md.  SKIPs without the data.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "otl/kitti/label_input.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/replay/evaluation.hpp"
#include "otl/replay/source.hpp"

namespace {

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
}

struct Run {
  otl::report::PseudoLabelQuality quality;
  std::uint64_t learned = 0;
  std::uint64_t frames = 0;
};

Run run_sequence(const otl::replay::Source& source, const otl::pipeline::PipelineConfig& config) {
  const std::size_t bytes = otl::pipeline::Pipeline::required_bytes(config);
  std::unique_ptr<unsigned char[]> buffer(new unsigned char[bytes]);
  otl::Arena arena(buffer.get(), bytes);
  otl::pipeline::Pipeline p;
  REQUIRE(p.init(config, arena) == otl::Status::ok);
  otl::replay::PseudoLabelScorer scorer;
  otl::replay::PseudoLabelScorer settled;  // as `otl replay` keeps it: frames settled once no sample can name them
  std::size_t most_open = 0;
  Run run;
  for (std::size_t i = 0; i < source.sequence.frames.size(); ++i) {
    const otl::kitti::Frame& f = source.sequence.frames[i];
    auto cloud = otl::kitti::read_velodyne(f.cloud_path);
    REQUIRE(cloud.ok());
    const auto detections = otl::kitti::to_label_detections(f.detections);
    const otl::label::CameraModel camera = otl::replay::camera_of(f);
    otl::pipeline::Frame frame;
    frame.points = otl::PointView(cloud.value().points.data(), cloud.value().points.size());
    frame.timestamp_s = f.timestamp_s;
    frame.index = static_cast<std::uint32_t>(f.index);
    frame.sensor_to_world = source.poses.empty() ? nullptr : &source.poses[i];
    frame.detections = otl::Span<const otl::label::Detection2D>(detections.data(), detections.size());
    frame.camera = &camera;
    const otl::Status s = p.step(frame);
    CHECK((s == otl::Status::ok || s == otl::Status::capacity_exceeded));
    const auto truths = otl::replay::truth_of_step(p, f);
    scorer.add_frame(frame.index, truths);
    scorer.add_samples(p.emitted_samples());
    settled.add_frame(frame.index, truths);
    settled.add_samples(p.emitted_samples());
    std::uint32_t open_from = frame.index + 1;
    if (p.oldest_pending_frame(open_from)) open_from = std::min(open_from, frame.index + 1);
    settled.settle_before(open_from);
    most_open = std::max(most_open, settled.open_clusters());
    for (std::size_t k = 0; k < p.emitted_samples().size(); ++k) {
      const auto& info = p.emitted_samples().info(k);
      if (info.label != 0 || info.frame != frame.index || info.cluster >= truths.size()) continue;
      const auto& t = truths[info.cluster];
      if (t.label >= 0 || t.ignored_object) continue;
      const auto& c = p.clusters()[info.cluster].cluster;
      std::printf("  car label on background: frame %u track %u at (%.1f, %.1f) m, %.1f x %.1f x %.1f m, %u points\n",
                  info.frame, info.track_id, static_cast<double>(c.box.center.x()), static_cast<double>(c.box.center.y()),
                  static_cast<double>(c.box.size.x()), static_cast<double>(c.box.size.y()),
                  static_cast<double>(c.box.size.z()), c.count);
    }
  }
  run.quality = scorer.quality();
  // Settling loses nothing: the same quality, no late sample, and fewer clusters held than
  // the drive's (the oldest pending sample bounds the frames kept open).
  CHECK(settled.late_samples() == 0);
  CHECK(settled.quality().matrix().rows() == run.quality.matrix().rows());
  CHECK(most_open < scorer.open_clusters());
  std::printf("pseudo-label scorer: at most %zu clusters open, %zu kept without settling\n", most_open,
              scorer.open_clusters());
  run.learned = p.forest().stats().samples_learned;
  run.frames = p.counters().frames;
  return run;
}

void print(const char* name, const Run& run) {
  std::printf("%s: frames %llu, learned %llu\n", name, static_cast<unsigned long long>(run.frames),
              static_cast<unsigned long long>(run.learned));
  for (std::uint32_t k = 0; k < 3; ++k) {
    const auto s = run.quality.scores(k);
    std::printf("  %-10s labelled %4llu  precision %.3f  recall %.3f  (truth %llu)\n",
                otl::report::class_name(k), static_cast<unsigned long long>(run.quality.labelled(k)), s.precision,
                s.recall, static_cast<unsigned long long>(s.support));
  }
  std::printf("  pseudo-label matrix (rows truth car/ped/cyc/none, columns label car/ped/cyc/none):\n");
  for (const auto& row : run.quality.matrix().rows()) {
    std::printf("   ");
    for (const auto v : row) std::printf(" %5llu", static_cast<unsigned long long>(v));
    std::printf("\n");
  }
}

}  // namespace

namespace {

/// The sequence with one detector family's files; false (SKIP) without the data.
bool open_with(const std::string& detector, otl::replay::Source& out) {
  otl::replay::SourceOptions options;
  options.detector = detector;
  auto source = otl::replay::open_source(data_dir(), options);
  if (!source) {
    WARN("SKIP: no KITTI tracking data at " << data_dir() << " (" << source.error().message << ")");
    return false;
  }
  out = source.take();
  // Every frame of the sequence is replayed, and every detection is for one of them.
  std::size_t on_other_frames = 0;
  for (const auto& f : out.detection_files) on_other_frames += f.no_frame;
  CHECK(on_other_frames == 0);
  CHECK(!out.detection_files.empty());
  return true;
}

}  // namespace

TEST_CASE("pipeline on KITTI 0000 with RRC: car pseudo-labels >= 90 % precise at the paper thresholds",
          "[pipeline][kitti]") {
  otl::replay::Source source;
  if (!open_with("", source)) return;
  REQUIRE(source.detector == "rrc");  // auto-discovery prefers the KITTI-trained camera detector
  REQUIRE(source.detection_files.size() == 2);
  const Run at_paper = run_sequence(source, otl::pipeline::PipelineConfig::paper());
  print("RRC, paper thresholds (car 0.7, pedestrian 0.5, cyclist 0.5)", at_paper);
  const auto car = at_paper.quality.scores(0);
  CHECK(at_paper.frames == source.sequence.frames.size());
  CHECK(at_paper.quality.labelled(0) >= 100);
  CHECK(car.precision >= 0.90);
  CHECK(car.recall > 0.3);
  CHECK(at_paper.learned > 0);
}

TEST_CASE("pipeline on KITTI 0000 with YOLOv8: car pseudo-labels >= 90 % precise at the paper thresholds",
          "[pipeline][kitti]") {
  otl::replay::Source source;
  if (!open_with("yolov8s_coco_filtered", source)) return;
  REQUIRE(source.detector == "yolov8s_coco_filtered");

  const otl::pipeline::PipelineConfig paper = otl::pipeline::PipelineConfig::paper();
  const Run at_paper = run_sequence(source, paper);
  print("paper thresholds (car 0.7, pedestrian 0.5, cyclist 0.5)", at_paper);
  const auto car = at_paper.quality.scores(0);
  CHECK(at_paper.quality.labelled(0) >= 20);
  CHECK(car.precision >= 0.90);
  CHECK(car.recall > 0.0);
  CHECK(at_paper.learned > 0);

  otl::pipeline::PipelineConfig loose = paper;
  for (float& t : loose.annotator.iou_threshold) t = 0.5F;
  const Run at_half = run_sequence(source, loose);
  print("IoU 0.5 for every class", at_half);
  CHECK(at_half.quality.scores(0).recall >= car.recall);
}

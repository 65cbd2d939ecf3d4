// The KITTI readers (otl::kitti) load what otl synth writes: the sequence walker finds
// every frame, the clouds are the generator's, the labels convert back to velodyne boxes
// that hold their agents' returns, oxts and both detection formats parse.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "otl/kitti/sequence.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/synth/writers.hpp"

using namespace otl::synth;
namespace fs = std::filesystem;

TEST_CASE("otl::kitti reads a synthetic drive back", "[synth][kitti]") {
  SynthConfig config;
  config.frames = 5;
  config.seed = 3;
  config.sequence = "0042";
  config.scene.cars = 16;
  config.scene.pedestrians = 12;
  config.scene.cyclists = 6;
  const fs::path dir = fs::temp_directory_path() / ("otl_synth_kitti_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  DriveStats stats;
  std::string error;
  REQUIRE(write_drive(config, dir.string(), nullptr, stats, error));

  Generator generator(config);
  const auto yolo = otl::kitti::DetectionSource{(dir / "detections" / "yolo_coco" / "0042.txt").string(),
                                                otl::kitti::DetectionFormat::yolov8};
  auto opened = otl::kitti::open_tracking_sequence(dir.string(), "0042", yolo);
  REQUIRE(opened.ok());
  const otl::kitti::Sequence& sequence = opened.value();
  REQUIRE(sequence.frames.size() == 5);
  REQUIRE(sequence.oxts.size() == 5);
  std::size_t labels = 0, detections = 0, boxes_checked = 0;
  for (const otl::kitti::Frame& frame : sequence.frames) {
    FrameOutput truth;
    generator.generate(truth);
    REQUIRE(frame.index == truth.frame);
    auto cloud = otl::kitti::read_velodyne(frame.cloud_path);
    REQUIRE(cloud.ok());
    REQUIRE(cloud.value().points.size() == truth.sweep.points.size());
    CHECK(cloud.value().non_finite == 0);
    REQUIRE(frame.labels.size() == truth.objects.size());
    REQUIRE(frame.detections.size() == truth.detections.size());
    REQUIRE(frame.oxts.has_value());
    CHECK(frame.oxts->forward_speed_mps() == Approx(truth.ego_speed_mps).margin(1e-9));
    labels += frame.labels.size();
    detections += frame.detections.size();
    std::map<int, int> own_points;
    for (std::size_t i = 0; i < truth.sweep.owners.size(); ++i) {
      if (truth.sweep.owners[i] >= 0) ++own_points[generator.traffic().agents()[static_cast<std::size_t>(truth.sweep.owners[i])].track_id];
    }
    for (std::size_t k = 0; k < frame.labels.size(); ++k) {
      const otl::kitti::Label& label = frame.labels[k];
      const GtObject& object = truth.objects[k];
      CHECK(label.track_id == object.track_id);
      CHECK(label.occluded == object.occlusion_level);
      // The reader's velodyne box holds (at least) the agent's own returns, up to the
      // range noise at its faces.
      const otl::Box3 box = otl::kitti::label_box_velodyne(label, *frame.calibration);
      otl::Box3 grown = box;
      grown.size += otl::Vec3f(0.2F, 0.2F, 0.2F);
      int inside = 0;
      for (std::size_t i = 0; i < truth.sweep.points.size(); ++i) {
        const int owner = truth.sweep.owners[i];
        if (owner < 0 || generator.traffic().agents()[static_cast<std::size_t>(owner)].track_id != label.track_id) continue;
        const auto& p = cloud.value().points[i];
        inside += otl::kitti::box_contains(grown, otl::Vec3f(p.x, p.y, p.z)) ? 1 : 0;
      }
      CHECK(inside == own_points[label.track_id]);
      boxes_checked += own_points[label.track_id] > 0 ? 1U : 0U;
    }
  }
  CHECK(labels == stats.labels);
  CHECK(detections == stats.detections);
  CHECK(boxes_checked > 10);
  fs::remove_all(dir);
}

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "otl/kitti/dataset.hpp"
#include "otl/kitti/sequence.hpp"
#include "otl/kitti/velodyne.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::SequenceKind;
using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

namespace {

std::string velodyne_bytes(std::size_t points) {
  const std::vector<std::uint8_t> bin = otl::kitti::encode_velodyne(std::vector<otl::PointXYZI>(points));
  return std::string(bin.begin(), bin.end());
}

/// A raw date dir with one drive of two frames and the three calib files.
std::string write_raw_drive(const ScratchDir& dir, const std::string& timestamps) {
  dir.write("2011_09_26/calib_cam_to_cam.txt",
            "R_rect_00: 1 0 0 0 1 0 0 0 1\nP_rect_02: 700 0 600 45 0 700 180 0.2 0 0 1 0.003\n");
  dir.write("2011_09_26/calib_velo_to_cam.txt", "R: 0 -1 0 0 0 -1 1 0 0\nT: 0 -0.08 -0.27\n");
  const std::string drive = "2011_09_26/2011_09_26_drive_0001_sync/";
  dir.write(drive + "velodyne_points/data/0000000000.bin", velodyne_bytes(3));
  dir.write(drive + "velodyne_points/data/0000000001.bin", velodyne_bytes(5));
  if (!timestamps.empty()) dir.write(drive + "velodyne_points/timestamps.txt", timestamps);
  std::string oxts = "49.0";
  for (int i = 1; i < 30; ++i) oxts += " 0";
  dir.write(drive + "oxts/data/0000000000.txt", oxts + "\n");
  return dir.path() + "/" + drive;
}

}  // namespace

TEST_CASE("sequence: tracking 0000 frames in order with labels and detections", "[kitti][sequence][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const otl::kitti::DetectionSource source{data + "/detections/tracking/training/pointrcnn_Car/0000.txt",
                                           otl::kitti::DetectionFormat::pointrcnn};
  auto sequence = otl::kitti::open_tracking_sequence(data + "/tracking/training", "0000", source);
  REQUIRE(sequence.ok());
  const auto& frames = sequence.value().frames;
  // The shipped sweeps (frames 20..129 today, consecutive: the data README).
  const std::set<int> shipped = otl::kitti::test::velodyne_frames(data + "/tracking/training/velodyne/0000");
  REQUIRE(frames.size() == shipped.size());
  REQUIRE(*shipped.rbegin() - *shipped.begin() + 1 == static_cast<int>(shipped.size()));
  std::size_t detections = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(frames[i].index == static_cast<int>(static_cast<std::size_t>(*shipped.begin()) + i));
    CHECK(frames[i].timestamp_s == Approx(frames[i].index * 0.1));
    CHECK(frames[i].has_labels);
    CHECK(frames[i].oxts.has_value());
    REQUIRE(frames[i].calibration != nullptr);
    std::size_t objects = 0;
    for (const auto& label : frames[i].labels) {
      CHECK(label.frame == frames[i].index);
      if (!label.dont_care()) ++objects;
    }
    CHECK(objects >= 3);
    CHECK(objects <= 9);
    detections += frames[i].detections.size();
  }
  // Every line of the detection file is for a shipped frame (detections trimmed to the sweeps).
  std::ifstream file(source.path);
  std::size_t lines = 0;
  for (std::string line; std::getline(file, line);) lines += line.empty() ? 0U : 1U;
  CHECK(detections == lines);
  CHECK(sequence.value().oxts.size() == 154);
  auto first = otl::kitti::read_velodyne(frames.front().cloud_path);
  REQUIRE(first.ok());
}

TEST_CASE("sequence: object benchmark frames, each with its calib and labels", "[kitti][sequence][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto sequence = otl::kitti::open_object_benchmark(data + "/object/training");
  REQUIRE(sequence.ok());
  const auto& frames = sequence.value().frames;
  REQUIRE(frames.size() == 4);
  CHECK(frames[0].index == 0);
  CHECK(frames[0].labels.size() == 1);
  CHECK(frames[3].index == 134);
  CHECK(frames[3].labels.size() == 17);
  CHECK(frames[3].cloud_path.find("velodyne_reduced") != std::string::npos);
  CHECK(frames[0].calibration != frames[1].calibration);
}

TEST_CASE("sequence: raw drive of the real data", "[kitti][sequence][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto sequence = otl::kitti::open_raw_drive(data + "/raw/2011_09_26/2011_09_26_drive_unknown_sync");
  REQUIRE(sequence.ok());
  REQUIRE(sequence.value().frames.size() == 3);
  CHECK(sequence.value().frames[2].timestamp_s == Approx(0.2));  // no timestamps.txt: 10 Hz
  CHECK_FALSE(sequence.value().frames[0].has_labels);
  CHECK(sequence.value().frames[0].calibration->has_imu_to_velo);
}

TEST_CASE("dataset: the data root holds tracking, object, raw and its detector files", "[kitti][sequence][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto layout = otl::kitti::discover_dataset(data);
  REQUIRE(layout.ok());
  REQUIRE(layout.value().groups.size() == 3);
  CHECK(layout.value().groups[0].kind == SequenceKind::tracking);
  CHECK(layout.value().groups[0].sequence == "0000");
  CHECK(layout.value().groups[1].kind == SequenceKind::object);
  CHECK(layout.value().groups[2].kind == SequenceKind::raw);
  // One file per detector folder of detections/tracking/training.
  std::size_t folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data + "/detections/tracking/training")) {
    folders += entry.is_directory() ? 1U : 0U;
  }
  REQUIRE(layout.value().detector_files.size() == folders);
  for (const auto& file : layout.value().detector_files) {
    INFO(file.detector);
    const bool pointrcnn = file.detector.rfind("pointrcnn", 0) == 0;
    const bool yolov8 = file.detector.rfind("yolov8", 0) == 0;
    CHECK(file.format == (pointrcnn ? otl::kitti::DetectionFormat::pointrcnn
                          : yolov8  ? otl::kitti::DetectionFormat::yolov8
                                    : otl::kitti::DetectionFormat::one_class_2d));
    // A <family>_<Class> folder names its class (rrc_Car, yolox_Pedestrian, pointrcnn_Cyclist).
    CHECK((file.cls != otl::kitti::DetectionClass::other) == !yolov8);
  }
  for (const char* sub : {"/tracking/training", "/tracking", "/object/training", "/raw/2011_09_26",
                          "/raw/2011_09_26/2011_09_26_drive_unknown_sync"}) {
    auto one = otl::kitti::discover_dataset(data + sub);
    REQUIRE(one.ok());
    CHECK(one.value().groups.size() == 1);
  }
}

TEST_CASE("sequence: a hand-made raw drive with timestamps", "[kitti][sequence]") {
  ScratchDir dir;
  SECTION("timestamps are used") {
    const std::string drive = write_raw_drive(dir, "2011-09-26 13:02:25.5\n2011-09-26 13:02:25.6\n");
    auto sequence = otl::kitti::open_raw_drive(drive);
    REQUIRE(sequence.ok());
    REQUIRE(sequence.value().frames.size() == 2);
    CHECK(sequence.value().frames[1].timestamp_s - sequence.value().frames[0].timestamp_s == Approx(0.1).margin(1e-6));
    CHECK_FALSE(sequence.value().frames[0].calibration->has_imu_to_velo);
    CHECK(sequence.value().name == "2011_09_26_drive_0001_sync");
    REQUIRE(sequence.value().oxts.size() == 1);
    CHECK(sequence.value().frames[0].oxts.has_value());
    CHECK_FALSE(sequence.value().frames[1].oxts.has_value());
  }
  SECTION("too few timestamps") {
    const std::string drive = write_raw_drive(dir, "2011-09-26 13:02:25.5\n");
    auto sequence = otl::kitti::open_raw_drive(drive);
    REQUIRE_FALSE(sequence.ok());
    check_error(sequence.error(), drive + "velodyne_points/timestamps.txt", 0, "no timestamp for frame 1");
  }
}

TEST_CASE("sequence: missing pieces are errors naming the path", "[kitti][sequence]") {
  ScratchDir dir;
  auto missing = otl::kitti::discover_dataset(dir.path() + "/nothing");
  REQUIRE_FALSE(missing.ok());
  check_error(missing.error(), dir.path() + "/nothing", 0, "no such directory");
  auto empty = otl::kitti::discover_dataset(dir.path());
  REQUIRE_FALSE(empty.ok());
  check_error(empty.error(), dir.path(), 0, "not a KITTI tracking, object or raw directory");
  dir.write("velodyne/0000/000000.bin", velodyne_bytes(2));
  dir.write("velodyne/0000/frame.bin", velodyne_bytes(2));
  const std::string calib = dir.write("calib/0000.txt", "P2: 1 2 3\n");
  auto bad_calib = otl::kitti::open_tracking_sequence(dir.path(), "0000");
  REQUIRE_FALSE(bad_calib.ok());
  check_error(bad_calib.error(), calib, 1, "P2 has 3 values, expected 12");
  dir.write("calib/0000.txt", "P2: 1 0 0 0 0 1 0 0 0 0 1 0\nR_rect 1 0 0 0 1 0 0 0 1\nTr_velo_cam 1 0 0 0 0 1 0 0 0 0 1 0\n");
  auto bad_name = otl::kitti::open_tracking_sequence(dir.path(), "0000");
  REQUIRE_FALSE(bad_name.ok());
  check_error(bad_name.error(), dir.path() + "/velodyne/0000/frame.bin", 0, "file name is not a frame number");
  std::filesystem::remove(dir.path() + "/velodyne/0000/frame.bin");
  // Two names of one frame number: which cloud is frame 0 is unknowable.
  dir.write("velodyne/0000/0.bin", velodyne_bytes(2));
  auto twice = otl::kitti::open_tracking_sequence(dir.path(), "0000");
  REQUIRE_FALSE(twice.ok());
  CHECK(twice.error().message.find("frame number 0 also names") != std::string::npos);
  std::filesystem::remove(dir.path() + "/velodyne/0000/0.bin");
  const std::string labels = dir.write("label_02/0000.txt", "0 1 Car 0 0 0 1 2 3 4 1 1 1 1 1 1 0\n0 2 Bus 0 0 0 1 2 3 4 1 1 1 1 1 1 0\n");
  auto bad_labels = otl::kitti::open_tracking_sequence(dir.path(), "0000");
  REQUIRE_FALSE(bad_labels.ok());
  check_error(bad_labels.error(), labels, 2, "unknown object type 'Bus'");
  dir.write("label_02/0000.txt", "");
  auto ok = otl::kitti::open_tracking_sequence(dir.path(), "0000");
  REQUIRE(ok.ok());
  CHECK(ok.value().frames.size() == 1);
  CHECK(ok.value().frames[0].labels.empty());
}

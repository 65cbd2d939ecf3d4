// Written drives: layout, file formats (parsed back and compared with the generator),
// oxts geometry, byte-identical reruns and a golden checksum (same on x86-64 and aarch64).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "otl/synth/writers.hpp"

using namespace otl::synth;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("otl_synth_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> rows(const fs::path& path, char separator) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream fs_line(line);
    if (separator == ' ') {
      while (fs_line >> field) fields.push_back(field);
    } else {
      while (std::getline(fs_line, field, separator)) fields.push_back(field);
    }
    out.push_back(fields);
  }
  return out;
}

SynthConfig small_config() {
  SynthConfig config;
  config.frames = 4;
  config.seed = 11;
  config.sequence = "0007";
  return config;
}

}  // namespace

TEST_CASE("write_drive writes the KITTI tracking layout that the generator describes", "[synth][output]") {
  const SynthConfig config = small_config();
  const fs::path dir = temp_dir("layout");
  DriveStats stats;
  std::string error;
  REQUIRE(write_drive(config, dir.string(), nullptr, stats, error));
  CHECK(error.empty());
  // Regenerate in memory to compare.
  Generator generator(config);
  std::vector<FrameOutput> frames(static_cast<std::size_t>(config.frames));
  for (FrameOutput& f : frames) generator.generate(f);

  for (int f = 0; f < config.frames; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.bin", f);
    const std::string bytes = slurp(dir / "velodyne" / "0007" / name);
    const auto& points = frames[static_cast<std::size_t>(f)].sweep.points;
    REQUIRE(bytes.size() == points.size() * 16);
    CHECK(std::memcmp(bytes.data(), points.data(), bytes.size()) == 0);  // little-endian hosts
  }
  const auto labels = rows(dir / "label_02" / "0007.txt", ' ');
  std::size_t expected_labels = 0;
  for (const auto& f : frames) expected_labels += f.objects.size();
  REQUIRE(labels.size() == expected_labels);
  REQUIRE(expected_labels > 0);
  std::size_t row = 0;
  for (const auto& f : frames) {
    for (const GtObject& o : f.objects) {
      const auto& r = labels[row++];
      REQUIRE(r.size() == 17);
      CHECK(std::stoi(r[0]) == f.frame);
      CHECK(std::stoi(r[1]) == o.track_id);
      CHECK(r[2] == kitti_type(o.cls));
      CHECK(std::stod(r[6]) == Approx(o.x1).margin(1e-6));
      CHECK(std::stod(r[13]) == Approx(o.location[0]).margin(1e-6));
      CHECK(std::stod(r[16]) == Approx(o.rotation_y).margin(1e-6));
    }
  }
  const auto calib = rows(dir / "calib" / "0007.txt", ' ');
  REQUIRE(calib.size() == 7);
  CHECK(calib[2][0] == "P2:");
  CHECK(calib[4][0] == "R_rect");
  CHECK(calib[5][0] == "Tr_velo_cam");
  CHECK(std::stod(calib[2][4]) == 44.85728);

  const auto oxts = rows(dir / "oxts" / "0007.txt", ' ');
  REQUIRE(oxts.size() == static_cast<std::size_t>(config.frames));
  for (const auto& r : oxts) CHECK(r.size() == 30);
  // Successive IMU positions (KITTI's Mercator convention) are speed * dt apart.
  const double scale = std::cos(49.011212804408 * M_PI / 180.0);
  auto mercator = [&](const std::vector<std::string>& r, double& mx, double& my) {
    const double lat = std::stod(r[0]), lon = std::stod(r[1]);
    mx = scale * lon * M_PI * 6378137.0 / 180.0;
    my = scale * 6378137.0 * std::log(std::tan((90.0 + lat) * M_PI / 360.0));
  };
  for (std::size_t i = 1; i < oxts.size(); ++i) {
    double x0, y0, x1, y1;
    mercator(oxts[i - 1], x0, y0);
    mercator(oxts[i], x1, y1);
    CHECK(std::hypot(x1 - x0, y1 - y0) == Approx(frames[i].ego_speed_mps * 0.1).margin(2e-3));
    CHECK(std::stod(oxts[i][8]) == Approx(frames[i].ego_speed_mps).margin(1e-9));  // vf
  }
  CHECK(std::stod(oxts[0][0]) == Approx(49.011212804408).margin(2e-5));

  const auto yolo = rows(dir / "detections" / "yolo_coco" / "0007.txt", ',');
  const auto kitti = rows(dir / "detections" / "kitti_2d" / "0007.txt", ' ');
  std::size_t expected_dets = 0;
  for (const auto& f : frames) expected_dets += f.detections.size();
  REQUIRE(yolo.size() == expected_dets);
  REQUIRE(kitti.size() == expected_dets);
  row = 0;
  for (const auto& f : frames) {
    for (const Detection& d : f.detections) {
      const auto& y = yolo[row];
      const auto& k = kitti[row++];
      REQUIRE(y.size() == 8);
      REQUIRE(k.size() == 18);
      CHECK(std::stoi(y[0]) == f.frame);
      CHECK(y[1] == "-1");
      CHECK(std::stod(y[2]) == Approx(d.x1).margin(1e-9));
      CHECK(std::stod(y[6]) == Approx(d.score).margin(1e-9));
      CHECK(std::stoi(y[7]) == coco_id(d.cls));
      CHECK(k[2] == kitti_type(d.cls));
      CHECK(std::stod(k[17]) == Approx(d.score).margin(1e-9));
    }
  }
  const std::string scene = slurp(dir / "scene.json");
  CHECK(scene.find("\"seed\": 11,") != std::string::npos);
  CHECK(scene.find("\"sequence\": \"0007\"") != std::string::npos);
  CHECK(scene.find("\"azimuth_step_deg\": 0.17") != std::string::npos);
  CHECK(scene.find("\"car_recall\": 0.8706") != std::string::npos);
  CHECK(stats.frames == config.frames);
  fs::remove_all(dir);
}

TEST_CASE("same seed writes byte-identical drives and the checksum is golden", "[synth][output][determinism]") {
  const SynthConfig config = small_config();
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  DriveStats sa, sb;
  std::string error;
  REQUIRE(write_drive(config, a.string(), nullptr, sa, error));
  REQUIRE(write_drive(config, b.string(), nullptr, sb, error));
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    CHECK(slurp(entry.path()) == slurp(b / rel));
    ++files;
  }
  CHECK(files == static_cast<std::size_t>(config.frames) + 6);
  CHECK(sa.crc32 == sb.crc32);
  // Golden value: every byte of the drive (velodyne, labels, calib, oxts, detections).
  // It must be the same natively and under qemu-aarch64: all generator arithmetic is
  // IEEE + - * / sqrt with -ffp-contract=off and otl's own trigonometry/exp/log.
  constexpr std::uint32_t kGoldenCrc = 0x30fc0ad5;
  CHECK(sa.crc32 == kGoldenCrc);
  INFO("crc32 " << std::hex << sa.crc32 << " bytes " << std::dec << sa.bytes);
  CHECK(sa.bytes > 4u * 1500000u);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("write_drive reports a bad config and an unwritable directory", "[synth][output]") {
  SynthConfig config = small_config();
  config.frames = 0;
  DriveStats stats;
  std::string error;
  CHECK_FALSE(write_drive(config, temp_dir("bad").string(), nullptr, stats, error));
  CHECK(error.find("frames") != std::string::npos);
  config = small_config();
  CHECK_FALSE(write_drive(config, "/proc/otl_synth_cannot_be_here", nullptr, stats, error));
  CHECK(error.find("cannot") != std::string::npos);
}

#include <catch2/catch.hpp>

#include "otl/kitti/oxts.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

TEST_CASE("oxts: tracking 0000 has 154 records near Karlsruhe", "[kitti][oxts][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto oxts = otl::kitti::read_oxts(data + "/tracking/training/oxts/0000.txt");
  REQUIRE(oxts.ok());
  REQUIRE(oxts.value().size() == 154);
  for (const otl::kitti::OxtsRecord& record : oxts.value()) {
    CHECK(record.latitude_deg() == Approx(49.0).margin(0.1));
    CHECK(record.longitude_deg() == Approx(8.4).margin(0.1));
  }
}

TEST_CASE("oxts: round trip and malformed lines", "[kitti][oxts]") {
  otl::kitti::OxtsRecord record;
  for (std::size_t i = 0; i < record.values.size(); ++i) record.values[i] = 0.5 * static_cast<double>(i) - 3.0;
  const std::string line = otl::kitti::format_oxts(record);
  auto parsed = otl::kitti::parse_oxts(line + line, "o.txt");
  REQUIRE(parsed.ok());
  REQUIRE(parsed.value().size() == 2);
  CHECK(parsed.value()[1].values == record.values);
  ScratchDir dir;
  const std::string short_path = dir.write("short.txt", line + "1 2 3\n");
  auto short_line = otl::kitti::read_oxts(short_path);
  REQUIRE_FALSE(short_line.ok());
  check_error(short_line.error(), short_path, 2, "3 values, expected 30");
  std::string bad = line;
  bad.replace(0, bad.find(' '), "north");
  const std::string bad_path = dir.write("bad.txt", "\r\n" + bad);
  auto bad_value = otl::kitti::read_oxts(bad_path);
  REQUIRE_FALSE(bad_value.ok());
  check_error(bad_value.error(), bad_path, 2, "column 1 (oxts): 'north' is not a finite number");
}

TEST_CASE("timestamps: raw format to seconds", "[kitti][oxts]") {
  auto stamps = otl::kitti::parse_timestamps("2011-09-26 13:02:25.964389445\r\n2011-09-26 13:02:26.064  \n"
                                             "1970-01-01 00:00:00\n",
                                             "timestamps.txt");
  REQUIRE(stamps.ok());
  REQUIRE(stamps.value().size() == 3);
  // 2011-09-26 13:02:25 UTC is 1317042145 s after the epoch.
  CHECK(stamps.value()[0] == Approx(1317042145.964389445).margin(1e-6));
  CHECK(stamps.value()[1] - stamps.value()[0] == Approx(0.099610555).margin(1e-6));
  CHECK(stamps.value()[2] == 0.0);
  ScratchDir dir;
  for (const char* bad : {"2011-09-26 13:02", "2011-13-26 13:02:25.9", "2011-09-26T13:02:25.9", "2011-09-26 13:02:25.9x"}) {
    const std::string path = dir.write("t.txt", std::string("2011-09-26 13:02:25.964389445\n") + bad + "\n");
    auto parsed = otl::kitti::read_timestamps(path);
    REQUIRE_FALSE(parsed.ok());
    check_error(parsed.error(), path, 2, "bad timestamp");
  }
}

TEST_CASE("oxts: velodyne poses of tracking 0000 follow the recorded speed", "[kitti][oxts][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto oxts = otl::kitti::read_oxts(data + "/tracking/training/oxts/0000.txt");
  auto calib = otl::kitti::read_calibration(data + "/tracking/training/calib/0000.txt");
  REQUIRE(oxts.ok());
  REQUIRE(calib.ok());
  const std::vector<otl::RigidTransform> poses = otl::kitti::velodyne_poses(oxts.value(), calib.value(), 100);
  REQUIRE(poses.size() == oxts.value().size());
  CHECK(poses[100].translation.norm() < 1e-3F);
  CHECK((poses[100].rotation - otl::Mat3f::Identity()).norm() < 1e-5F);
  for (std::size_t i = 101; i < 130; ++i) {
    // 10 Hz: the sensor moves forward_speed * 0.1 s between records.
    const float step = (poses[i].translation - poses[i - 1].translation).norm();
    const double expected = 0.1 * oxts.value()[i].forward_speed_mps();
    CHECK(step == Approx(expected).margin(0.05 + 0.1 * expected));
  }
  CHECK(otl::kitti::velodyne_poses(oxts.value(), calib.value(), oxts.value().size()).empty());
}

#include <catch2/catch.hpp>

#include "otl/kitti/calibration.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

namespace {

/// A valid object-layout calibration whose line `replace_line` (1-based) is swapped for
/// replacement (an empty replacement drops the line).
std::string object_calib(int replace_line = 0, const std::string& replacement = "") {
  const char* lines[] = {
      "P0: 700 0 600 0 0 700 180 0 0 0 1 0",
      "P1: 700 0 600 -380 0 700 180 0 0 0 1 0",
      "P2: 700 0 600 45 0 700 180 0.2 0 0 1 0.003",
      "P3: 700 0 600 -330 0 700 180 2 0 0 1 0.003",
      "R0_rect: 1 0 0 0 1 0 0 0 1",
      "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27",
      "Tr_imu_to_velo: 1 0 0 -0.8 0 1 0 0.3 0 0 1 -0.8",
  };
  std::string text;
  for (int i = 0; i < 7; ++i) {
    if (i + 1 == replace_line) {
      if (!replacement.empty()) text += replacement + "\n";
    } else {
      text += std::string(lines[i]) + "\n";
    }
  }
  return text;
}

}  // namespace

TEST_CASE("calibration: tracking, object and raw layouts of the real data", "[kitti][calib][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto tracking = otl::kitti::read_calibration(data + "/tracking/training/calib/0000.txt");
  REQUIRE(tracking.ok());
  auto raw = otl::kitti::read_raw_calibration(data + "/raw/2011_09_26");
  REQUIRE(raw.ok());
  auto raw_from_drive = otl::kitti::read_raw_calibration(data + "/raw/2011_09_26/2011_09_26_drive_unknown_sync");
  REQUIRE(raw_from_drive.ok());
  // Tracking 0000 is drive 2011_09_26_0005: both layouts must give the same calibration.
  CHECK(tracking.value().has_imu_to_velo);
  CHECK(raw.value().has_imu_to_velo);
  CHECK(tracking.value().projection[2].isApprox(raw.value().projection[2], 1e-5));
  CHECK(tracking.value().rect_rotation.isApprox(raw.value().rect_rotation, 1e-5));
  CHECK(tracking.value().velo_to_cam.isApprox(raw.value().velo_to_cam, 1e-5));
  CHECK(tracking.value().imu_to_velo.isApprox(raw.value().imu_to_velo, 1e-5));
  CHECK(raw_from_drive.value().velo_to_cam == raw.value().velo_to_cam);
  for (const char* id : {"000000", "000001", "000002", "000134"}) {
    auto object = otl::kitti::read_calibration(data + "/object/training/calib/" + id + ".txt");
    REQUIRE(object.ok());
    CHECK(object.value().has_projection[0]);
    CHECK(object.value().has_projection[3]);
    CHECK(object.value().projection[2](0, 0) > 700.0);
  }
}

TEST_CASE("calibration: velodyne->image projects a point ahead near the principal point", "[kitti][calib][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  auto calib = otl::kitti::read_calibration(data + "/tracking/training/calib/0000.txt");
  REQUIRE(calib.ok());
  const otl::Projection projection = calib.value().velo_to_image();
  otl::Vec2f pixel;
  REQUIRE(projection.project(otl::Vec3f(20.0F, 0.0F, 0.0F), pixel));
  const auto& p2 = calib.value().projection[2];
  CHECK(std::abs(static_cast<double>(pixel.x()) - p2(0, 2)) < 30.0);
  CHECK(std::abs(static_cast<double>(pixel.y()) - p2(1, 2)) < 60.0);
  CHECK_FALSE(projection.project(otl::Vec3f(-20.0F, 0.0F, 0.0F), pixel));  // behind the camera
  const otl::RigidTransform round_trip = calib.value().rect_to_velo() * calib.value().velo_to_rect();
  CHECK(round_trip.apply(otl::Vec3f(5.0F, -3.0F, 1.0F)).isApprox(otl::Vec3f(5.0F, -3.0F, 1.0F), 1e-4F));
}

TEST_CASE("calibration: hand-made object and tracking layouts, CRLF and trailing spaces", "[kitti][calib]") {
  auto object = otl::kitti::parse_calibration(object_calib(), "object.txt");
  REQUIRE(object.ok());
  CHECK(object.value().projection[2](0, 3) == 45.0);
  CHECK(object.value().velo_to_cam(1, 3) == -0.08);
  CHECK(object.value().imu_to_velo(0, 3) == -0.8);
  std::string tracking = "P2: 700 0 600 45 0 700 180 0.2 0 0 1 0.003  \r\n\r\n"
                         "R_rect 1 0 0 0 1 0 0 0 1 \t\r\n"
                         "Tr_velo_cam 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\r\n";
  auto parsed = otl::kitti::parse_calibration(tracking, "tracking.txt");
  REQUIRE(parsed.ok());
  CHECK(parsed.value().has_projection[2]);
  CHECK_FALSE(parsed.value().has_projection[0]);
  CHECK_FALSE(parsed.value().has_imu_to_velo);
  CHECK(parsed.value().velo_to_cam(2, 0) == 1.0);
  // Written and read back (the sample writer's path).
  auto again = otl::kitti::parse_calibration(otl::kitti::format_tracking_calibration(object.value()), "again");
  REQUIRE(again.ok());
  CHECK(again.value().projection[3].isApprox(object.value().projection[3]));
  CHECK(again.value().velo_to_cam.isApprox(object.value().velo_to_cam));
}

TEST_CASE("calibration: malformed files name the file and the line", "[kitti][calib]") {
  ScratchDir dir;
  SECTION("missing key") {
    const std::string path = dir.write("no_p2.txt", object_calib(3));
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 0, "missing key P2");
  }
  SECTION("missing key with two spellings") {
    const std::string path = dir.write("no_rect.txt", object_calib(5));
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 0, "missing key R0_rect (or R_rect)");
  }
  SECTION("wrong value count") {
    const std::string path = dir.write("short.txt", object_calib(6, "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0"));
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 6, "Tr_velo_to_cam has 11 values, expected 12");
  }
  SECTION("non-numeric token") {
    const std::string path = dir.write("nan.txt", object_calib(3, "P2: 700 0 600 45 0 abc 180 0.2 0 0 1 0"));
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 3, "P2 value 6: 'abc' is not a finite number");
  }
  SECTION("NaN text and huge numbers are not finite numbers") {
    for (const char* bad : {"nan", "inf", "1e999"}) {
      const std::string path = dir.write("bad.txt", object_calib(5, std::string("R0_rect: 1 0 0 0 ") + bad + " 0 0 0 1"));
      auto calib = otl::kitti::read_calibration(path);
      REQUIRE_FALSE(calib.ok());
      check_error(calib.error(), path, 5, "is not a finite number");
    }
  }
  SECTION("duplicate key") {
    const std::string path = dir.write("dup.txt", object_calib() + "P2: 1 2 3 4 5 6 7 8 9 10 11 12\n");
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 8, "duplicate key 'P2' (first on line 3)");
  }
  SECTION("empty file") {
    const std::string path = dir.write("empty.txt", "");
    auto calib = otl::kitti::read_calibration(path);
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), path, 0, "missing key P2");
  }
  SECTION("raw layout: velo_to_cam without T") {
    const std::string cam = dir.write("calib_cam_to_cam.txt",
                                      "calib_time: 09-Jan-2012 13:57:47\nR_rect_00: 1 0 0 0 1 0 0 0 1\n"
                                      "P_rect_02: 700 0 600 45 0 700 180 0.2 0 0 1 0.003\n");
    const std::string velo = dir.write("calib_velo_to_cam.txt", "calib_time: 15-Mar-2012 11:37:16\nR: 1 0 0 0 1 0 0 0 1\n");
    auto calib = otl::kitti::read_raw_calibration(dir.path());
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), velo, 0, "missing key T");
    dir.write("calib_velo_to_cam.txt", "R: 1 0 0 0 1 0 0 0 1\nT: 1 2 x\n");
    calib = otl::kitti::read_raw_calibration(dir.path());
    REQUIRE_FALSE(calib.ok());
    check_error(calib.error(), velo, 2, "T value 3: 'x' is not a finite number");
    dir.write("calib_velo_to_cam.txt", "R: 1 0 0 0 1 0 0 0 1\r\nT: 1 2 3  \r\n");
    calib = otl::kitti::read_raw_calibration(dir.path());
    REQUIRE(calib.ok());
    CHECK_FALSE(calib.value().has_imu_to_velo);
    CHECK(calib.value().velo_to_cam(2, 3) == 3.0);
    CHECK(cam.find("calib_cam_to_cam.txt") != std::string::npos);
  }
}

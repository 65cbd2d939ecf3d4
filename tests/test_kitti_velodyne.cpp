#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "otl/kitti/velodyne.hpp"
#include "test_kitti_support.hpp"

using otl::kitti::test::check_error;
using otl::kitti::test::ScratchDir;

namespace {

std::string bin_path(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%06d.bin", frame);
  return dir + name;
}

}  // namespace

TEST_CASE("velodyne: all 30 tracking sweeps have 118,371..122,624 finite points", "[kitti][velodyne][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  std::size_t smallest = std::numeric_limits<std::size_t>::max();
  std::size_t largest = 0;
  for (int frame = 100; frame <= 129; ++frame) {
    auto cloud = otl::kitti::read_velodyne(bin_path(data + "/tracking/training/velodyne/0000", frame));
    REQUIRE(cloud.ok());
    CHECK(cloud.value().non_finite == 0);
    smallest = std::min(smallest, cloud.value().points.size());
    largest = std::max(largest, cloud.value().points.size());
    for (const otl::PointXYZI& p : cloud.value().points) {
      if (p.intensity < 0.0F || p.intensity > 1.0F) FAIL("reflectance out of [0, 1]");
    }
  }
  CHECK(smallest == 118371);
  CHECK(largest == 122624);
}

TEST_CASE("velodyne: object and raw frames", "[kitti][velodyne][data]") {
  OTL_KITTI_DATA_OR_SKIP(data);
  const std::string object = data + "/object/training";
  auto frame0 = otl::kitti::read_velodyne(object + "/velodyne/000000.bin");
  REQUIRE(frame0.ok());
  CHECK(frame0.value().points.size() == 115384);
  auto reduced = otl::kitti::read_velodyne(object + "/velodyne_reduced/000134.bin");
  REQUIRE(reduced.ok());
  CHECK(reduced.value().points.size() == 19097);
  for (const char* id : {"000001", "000002"}) {
    auto cloud = otl::kitti::read_velodyne(object + "/velodyne/" + id + ".bin");
    REQUIRE(cloud.ok());
    CHECK(cloud.value().points.size() > 100000);
  }
  for (int frame = 0; frame < 3; ++frame) {
    char name[64];
    std::snprintf(name, sizeof(name), "/%010d.bin", frame);
    auto cloud = otl::kitti::read_velodyne(data + "/raw/2011_09_26/2011_09_26_drive_unknown_sync/velodyne_points/data" + name);
    REQUIRE(cloud.ok());
    CHECK(cloud.value().points.size() >= 114048);
    CHECK(cloud.value().points.size() <= 114278);
    CHECK(cloud.value().non_finite == 0);
  }
}

TEST_CASE("velodyne: a truncated .bin is a whole-file error naming the size", "[kitti][velodyne]") {
  ScratchDir dir;
  const std::string path = dir.write("cut.bin", std::string(16 * 3 + 5, '\0'));
  auto cloud = otl::kitti::read_velodyne(path);
  REQUIRE_FALSE(cloud.ok());
  check_error(cloud.error(), path, 0, "size 53 bytes is not a multiple of 16");
}

TEST_CASE("velodyne: an empty file is a sweep of 0 points", "[kitti][velodyne]") {
  ScratchDir dir;
  auto cloud = otl::kitti::read_velodyne(dir.write("empty.bin", ""));
  REQUIRE(cloud.ok());
  CHECK(cloud.value().points.empty());
  CHECK(cloud.value().non_finite == 0);
}

TEST_CASE("velodyne: a missing file is an error naming the path", "[kitti][velodyne]") {
  auto cloud = otl::kitti::read_velodyne("/nonexistent/000000.bin");
  REQUIRE_FALSE(cloud.ok());
  CHECK(cloud.error().message.find("/nonexistent/000000.bin") == 0);
}

TEST_CASE("velodyne: non-finite points are kept and counted, encode round-trips", "[kitti][velodyne]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<otl::PointXYZI> points = {{1.0F, -2.0F, 0.5F, 0.25F}, {nan, 0.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.0F, inf}};
  const std::vector<std::uint8_t> bytes = otl::kitti::encode_velodyne(points);
  REQUIRE(bytes.size() == 48);
  CHECK(bytes[0] == 0x00);  // 1.0f little-endian: 00 00 80 3f
  CHECK(bytes[2] == 0x80);
  CHECK(bytes[3] == 0x3f);
  auto cloud = otl::kitti::parse_velodyne(bytes.data(), bytes.size(), "mem");
  REQUIRE(cloud.ok());
  REQUIRE(cloud.value().points.size() == 3);
  CHECK(cloud.value().non_finite == 2);
  CHECK(cloud.value().points[0].y == -2.0F);
  CHECK(std::isnan(cloud.value().points[1].x));
}

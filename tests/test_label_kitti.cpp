// The annotator's projection with the real KITTI tracking calibration (sequence 0000):
// SKIPs with a message when the shared sample is absent.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "otl/kitti/calibration.hpp"
#include "otl/label/camera.hpp"
#include "test_label_support.hpp"

using namespace otl;
using namespace otl::label;
using otl::label::test::check_rect;
using otl::label::test::make_box;

namespace {

std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  return env != nullptr ? std::string(env) : std::string(OTL_DEFAULT_DATA_DIR);
}

}  // namespace

TEST_CASE("the real KITTI sequence 0000 calibration projects like P2 * R_rect * Tr_velo_cam", "[label][camera][kitti]") {
  const std::string path = data_dir() + "/tracking/training/calib/0000.txt";
  const auto calib = kitti::read_calibration(path);
  if (!calib.ok()) {
    WARN("SKIPPED: KITTI calibration not found at " << path << " (set OTL_DATA_DIR): " << calib.error().message);
    return;
  }
  CameraModel camera;
  camera.velo_to_camera = calib.value().velo_to_rect();
  camera.projection = calib.value().projection[2].cast<float>();
  REQUIRE(camera.validate() == Status::ok);
  const Projection full = calib.value().velo_to_image();
  const Box3 boxes[] = {make_box(Vec3f(15.0F, 2.0F, -0.9F), Vec3f(4.0F, 1.7F, 1.5F), 0.3F),
                        make_box(Vec3f(8.0F, -3.0F, -0.8F), Vec3f(0.8F, 0.7F, 1.7F), -0.5F),
                        make_box(Vec3f(25.0F, 0.5F, -1.0F), Vec3f(1.8F, 0.6F, 1.7F), 1.2F)};
  for (const Box3& box : boxes) {
    Box2 got;
    REQUIRE(project_box(box, camera, 0.1F, got));
    Vec3f corners[8];
    box.corners(corners);
    float u0 = 1e9F, v0 = 1e9F, u1 = -1e9F, v1 = -1e9F;
    for (const Vec3f& c : corners) {
      Vec2f px;
      REQUIRE(full.project(c, px));
      u0 = std::min(u0, px.x());
      u1 = std::max(u1, px.x());
      v0 = std::min(v0, px.y());
      v1 = std::max(v1, px.y());
    }
    check_rect(got, std::max(u0, 0.0F), std::max(v0, 0.0F), std::min(u1, 1242.0F), std::min(v1, 375.0F), 0.05F);
  }
  // Behind the car: not annotated.
  Box2 r;
  CHECK(project_box_visibility(make_box(Vec3f(-10.0F, 0.0F, -0.9F), Vec3f(4.0F, 1.7F, 1.5F)), camera, 0.1F, r) ==
        BoxVisibility::behind_camera);
}

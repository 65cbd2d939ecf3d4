// Projection of 3D boxes into the image: hand-computed pinhole cases, near-plane clipping
// against a brute-force surface sampling, image clipping, the real KITTI calibration.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "otl/label/camera.hpp"
#include "otl/label/classes.hpp"
#include "test_label_support.hpp"

using namespace otl;
using namespace otl::label;
using otl::label::test::cube;
using otl::label::test::check_rect;
using otl::label::test::make_box;
using otl::label::test::pinhole;

namespace {

/// Bounding rectangle (clipped to the image) of the projections of points sampled on the
/// box's 6 faces (an n x n grid each, edges included) that lie at z >= near in the camera frame.
bool brute_force_rect(const Box3& box, const CameraModel& camera, float near_m, int n, Box2& out) {
  Vec3f corners[8];
  box.corners(corners);
  const Vec3f origin = corners[0];
  const Vec3f axis[3] = {corners[1] - origin, corners[2] - origin, corners[4] - origin};
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  bool any = false;
  for (int fixed = 0; fixed < 3; ++fixed) {
    const Vec3f& a = axis[(fixed + 1) % 3];
    const Vec3f& b = axis[(fixed + 2) % 3];
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          const Vec3f p = origin + static_cast<float>(side) * axis[fixed] + (static_cast<float>(i) / static_cast<float>(n)) * a +
                          (static_cast<float>(j) / static_cast<float>(n)) * b;
          const Vec3f c = camera.velo_to_camera.apply(p);
          if (c.z() < near_m) continue;
          const Eigen::Vector3d h = camera.projection.cast<double>().leftCols<3>() * c.cast<double>() +
                                    camera.projection.cast<double>().col(3);
          const double u = h.x() / h.z();
          const double v = h.y() / h.z();
          u0 = std::min(u0, u);
          u1 = std::max(u1, u);
          v0 = std::min(v0, v);
          v1 = std::max(v1, v);
          any = true;
        }
      }
    }
  }
  if (!any) return false;
  out.x1 = static_cast<float>(std::clamp(u0, 0.0, static_cast<double>(camera.image_width_px)));
  out.x2 = static_cast<float>(std::clamp(u1, 0.0, static_cast<double>(camera.image_width_px)));
  out.y1 = static_cast<float>(std::clamp(v0, 0.0, static_cast<double>(camera.image_height_px)));
  out.y2 = static_cast<float>(std::clamp(v1, 0.0, static_cast<double>(camera.image_height_px)));
  return out.x2 > out.x1 && out.y2 > out.y1;
}


}  // namespace

TEST_CASE("class names and the unknown id", "[label][classes]") {
  CHECK(std::string(class_name(kCarClass)) == "car");
  CHECK(std::string(class_name(kPedestrianClass)) == "pedestrian");
  CHECK(std::string(class_name(kCyclistClass)) == "cyclist");
  CHECK(std::string(class_name(kUnknownClass)) == "unknown");
  CHECK(std::string(class_name(7)) == "unknown");
  CHECK(is_known_class(2));
  CHECK_FALSE(is_known_class(3));
  CHECK_FALSE(is_known_class(kUnknownClass));
}

TEST_CASE("camera model validation", "[label][camera]") {
  CameraModel camera = pinhole();
  CHECK(camera.validate() == Status::ok);
  CameraModel bad = camera;
  bad.projection(2, 0) = 0.5F;  // depth no longer s z + t
  CHECK(bad.validate() == Status::invalid_config);
  bad = camera;
  bad.velo_to_camera.rotation(0, 0) = 2.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = camera;
  bad.image_width_px = 0.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = camera;
  bad.velo_to_camera.translation.x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(bad.validate() == Status::invalid_config);
}

TEST_CASE("a cube in front of the camera projects to the hand-computed rectangle", "[label][camera]") {
  // 2 m cube centred 10 m ahead: the near face (x = 9 m) spans y, z in [-1, 1]:
  // u, v = 50 -+ 100 / 9.  Shifted 1 m left (y = +1): u = 50 - 100 y / x over y in [0, 2]:
  // [50 - 200/9, 50].
  Box2 r;
  REQUIRE(project_box(cube(10.0F, 0.0F, 0.0F, 2.0F), pinhole(), 0.1F, r));
  const float e = 100.0F / 9.0F;
  check_rect(r, 50.0F - e, 50.0F - e, 50.0F + e, 50.0F + e, 1e-3F);
  REQUIRE(project_box(cube(10.0F, 1.0F, 0.0F, 2.0F), pinhole(), 0.1F, r));
  check_rect(r, 50.0F - 2.0F * e, 50.0F - e, 50.0F, 50.0F + e, 1e-3F);
}

TEST_CASE("a yawed box matches the projection of its 8 corners when all are in front", "[label][camera]") {
  const CameraModel camera = pinhole(300.0F, 500.0F, 500.0F, 1000.0F, 1000.0F);
  const Box3 box = make_box(Vec3f(12.0F, -1.5F, -0.7F), Vec3f(4.2F, 1.8F, 1.5F), 0.6F);
  Box2 got;
  REQUIRE(project_box(box, camera, 0.1F, got));
  Vec3f corners[8];
  box.corners(corners);
  Projection p;
  p.matrix = camera.projection * camera.velo_to_camera.matrix();
  float u0 = 1e9F, v0 = 1e9F, u1 = -1e9F, v1 = -1e9F;
  for (const Vec3f& c : corners) {
    Vec2f px;
    REQUIRE(p.project(c, px));
    u0 = std::min(u0, px.x());
    u1 = std::max(u1, px.x());
    v0 = std::min(v0, px.y());
    v1 = std::max(v1, px.y());
  }
  check_rect(got, u0, v0, u1, v1, 1e-2F);
}

TEST_CASE("a box wholly behind the camera is not projected", "[label][camera]") {
  Box2 r = otl::label::test::rect(1, 2, 3, 4);
  CHECK(project_box_visibility(cube(-10.0F, 0.0F, 0.0F, 2.0F), pinhole(), 0.1F, r) == BoxVisibility::behind_camera);
  CHECK(r.x1 == 1.0F);  // untouched
  // Just behind the near plane: its far face is at x = 0.05 < 0.1.
  CHECK(project_box_visibility(cube(-0.95F, 0.0F, 0.0F, 2.0F), pinhole(), 0.1F, r) == BoxVisibility::behind_camera);
  CHECK_FALSE(project_box(cube(-10.0F, 0.0F, 0.0F, 2.0F), pinhole(), 0.1F, r));
}

TEST_CASE("a box partly behind the camera is clipped at the near plane (brute-force oracle)", "[label][camera]") {
  const CameraModel camera = pinhole(100.0F, 1000.0F, 1000.0F, 2000.0F, 2000.0F);
  const float near_m = 0.5F;
  struct Case {
    Box3 box;
    const char* name;
  };
  const Case cases[] = {
      {make_box(Vec3f(0.5F, 0.0F, 0.0F), Vec3f(2.0F, 1.0F, 1.0F)), "axis-aligned, straddling"},
      {make_box(Vec3f(0.8F, 0.4F, -0.3F), Vec3f(2.5F, 1.2F, 1.0F), 0.4F), "yawed, off-centre"},
      {make_box(Vec3f(1.0F, -0.6F, 0.2F), Vec3f(3.0F, 0.8F, 0.6F), -1.1F), "steep yaw"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Box2 got;
    REQUIRE(project_box_visibility(c.box, camera, near_m, got) == BoxVisibility::in_image);
    Box2 oracle;
    REQUIRE(brute_force_rect(c.box, camera, near_m, 400, oracle));
    // The exact rectangle contains the sampled one and exceeds it by at most the sampling
    // resolution next to the near plane (1/400 of an edge at z ~ near: ~1% of the offset).
    CHECK(got.x1 <= oracle.x1 + 1e-3F);
    CHECK(got.y1 <= oracle.y1 + 1e-3F);
    CHECK(got.x2 >= oracle.x2 - 1e-3F);
    CHECK(got.y2 >= oracle.y2 - 1e-3F);
    check_rect(got, oracle.x1, oracle.y1, oracle.x2, oracle.y2, 3.0F);
  }
  // The hand case: clipped part x in [0.5, 1.5], its near face (x = 0.5, |y|, |z| <= 0.5) is
  // the widest: u, v = 1000 -+ 100 * 0.5 / 0.5.
  Box2 got;
  REQUIRE(project_box(cases[0].box, camera, near_m, got));
  check_rect(got, 900.0F, 900.0F, 1100.0F, 1100.0F, 1e-3F);
}

TEST_CASE("a box half out of the image gets the clipped rectangle", "[label][camera]") {
  // Cube y in [-6, -4], x in [9, 11]: u = 50 + 100 |y| / x in [50 + 400/11, 50 + 600/9],
  // clipped at the image's right edge (100).
  Box2 r;
  REQUIRE(project_box(cube(10.0F, -5.0F, 0.0F, 2.0F), pinhole(), 0.1F, r));
  check_rect(r, 50.0F + 400.0F / 11.0F, 50.0F - 100.0F / 9.0F, 100.0F, 50.0F + 100.0F / 9.0F, 1e-3F);
  // Wholly right of the image: in front, but outside.
  CHECK(project_box_visibility(cube(10.0F, -20.0F, 0.0F, 2.0F), pinhole(), 0.1F, r) == BoxVisibility::outside_image);
}

TEST_CASE("non-finite boxes and near planes are reported, not projected", "[label][camera]") {
  Box2 r;
  Box3 box = cube(10.0F, 0.0F, 0.0F, 2.0F);
  box.yaw_rad = std::numeric_limits<float>::quiet_NaN();
  CHECK(project_box_visibility(box, pinhole(), 0.1F, r) == BoxVisibility::non_finite);
  box = cube(10.0F, 0.0F, 0.0F, 2.0F);
  box.size.z() = std::numeric_limits<float>::infinity();
  CHECK(project_box_visibility(box, pinhole(), 0.1F, r) == BoxVisibility::non_finite);
  CHECK(project_box_visibility(cube(10.0F, 0.0F, 0.0F, 2.0F), pinhole(), 0.0F, r) == BoxVisibility::non_finite);
  CHECK(project_box_visibility(cube(10.0F, 0.0F, 0.0F, 2.0F), pinhole(), std::nanf(""), r) ==
        BoxVisibility::non_finite);
}

TEST_CASE("the reference box is centred on the centroid and axis-aligned", "[label][camera]") {
  const Box3 ref = reference_box(Vec3f(10.0F, 1.0F, 0.0F), Vec3f(2.0F, 2.0F, 2.0F));
  CHECK(ref.yaw_rad == 0.0F);
  Box2 a;
  Box2 b;
  REQUIRE(project_reference_box(Vec3f(10.0F, 1.0F, 0.0F), Vec3f(2.0F, 2.0F, 2.0F), pinhole(), 0.1F, a));
  REQUIRE(project_box(cube(10.0F, 1.0F, 0.0F, 2.0F), pinhole(), 0.1F, b));
  check_rect(a, b.x1, b.y1, b.x2, b.y2, 0.0F);
}

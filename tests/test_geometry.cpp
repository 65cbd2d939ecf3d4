#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "otl/core/geometry.hpp"


TEST_CASE("IoU of hand-computed box pairs", "[core][geometry]") {
  const otl::Box2 a{0, 0, 10, 10};
  const otl::Box2 b{5, 5, 15, 15};
  CHECK(otl::iou(a, a) == Approx(1.0));
  CHECK(otl::iou(a, b) == Approx(25.0 / 175.0));
  CHECK(otl::iou(a, otl::Box2{20, 20, 30, 30}) == 0.0F);
  CHECK(otl::iou(a, otl::Box2{10, 0, 20, 10}) == 0.0F);  // touching edges
  CHECK(otl::iou(a, otl::Box2{5, 5, 4, 4}) == 0.0F);    // inverted box
  const float nan = std::numeric_limits<float>::quiet_NaN();
  CHECK(otl::iou(a, otl::Box2{nan, 0, 1, 1}) == 0.0F);
}

TEST_CASE("Box3 corners of a rotated box", "[core][geometry]") {
  otl::Box3 box;
  box.center = otl::Vec3f(1, 2, 3);
  box.size = otl::Vec3f(4, 2, 1);
  box.yaw_rad = static_cast<float>(M_PI / 2);
  otl::Vec3f c[8];
  box.corners(c);
  // length axis now points along +y: corner 1 (+l, -w, -h) = centre + (1, 2, -0.5)
  CHECK(c[1].x() == Approx(2.0).margin(1e-5));
  CHECK(c[1].y() == Approx(4.0).margin(1e-5));
  CHECK(c[1].z() == Approx(2.5).margin(1e-5));
  CHECK(box.volume() == Approx(8.0));
}

TEST_CASE("RigidTransform composes and inverts", "[core][geometry]") {
  otl::RigidTransform t;
  t.rotation = Eigen::AngleAxisf(0.3F, otl::Vec3f::UnitZ()).toRotationMatrix();
  t.translation = otl::Vec3f(1, -2, 0.5F);
  const otl::Vec3f p(3, 4, 5);
  const otl::Vec3f back = t.inverse().apply(t.apply(p));
  CHECK((back - p).norm() < 1e-5F);
  const otl::RigidTransform tt = t * t;
  CHECK((tt.apply(p) - t.apply(t.apply(p))).norm() < 1e-5F);
  const otl::Mat4f m = t.matrix();
  CHECK((m.topRightCorner<3, 1>() - t.translation).norm() == 0.0F);
  const otl::RigidTransform from = otl::RigidTransform::from_matrix(m.topRows<3>());
  CHECK((from.apply(p) - t.apply(p)).norm() < 1e-6F);
}

TEST_CASE("Projection rejects points behind the camera", "[core][geometry]") {
  otl::Projection cam;
  cam.matrix << 700, 0, 600, 0,  //
      0, 700, 180, 0,            //
      0, 0, 1, 0;
  otl::Vec2f px(-1, -1);
  REQUIRE(cam.project(otl::Vec3f(1, 0.5F, 10), px));
  CHECK(px.x() == Approx(670.0));
  CHECK(px.y() == Approx(215.0));
  otl::Vec2f untouched(-1, -1);
  CHECK_FALSE(cam.project(otl::Vec3f(1, 0.5F, -10), untouched));
  CHECK(untouched.x() == -1.0F);
  CHECK_FALSE(cam.project(otl::Vec3f(1, 0.5F, 0), untouched));
}

TEST_CASE("is_finite sees every field", "[core][geometry]") {
  const float inf = std::numeric_limits<float>::infinity();
  CHECK(otl::is_finite(otl::PointXYZI{1, 2, 3, 0.5F}));
  CHECK_FALSE(otl::is_finite(otl::PointXYZI{inf, 2, 3, 0.5F}));
  CHECK_FALSE(otl::is_finite(otl::PointXYZI{1, 2, 3, std::nanf("")}));
}

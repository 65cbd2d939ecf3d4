// Cluster geometry (centroid, boxes, minimum-area rectangle) and the volumetric filter.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "otl/cluster/detail/cluster_geometry.hpp"
#include "otl/cluster/volumetric.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;

namespace {

/// Points filling a length x width rectangle centred at (cx, cy), rotated by yaw.
std::vector<PointXYZI> rectangle(float cx, float cy, float length, float width, float yaw, float z0, float z1) {
  std::vector<PointXYZI> points;
  const float c = std::cos(yaw), s = std::sin(yaw);
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 8; ++j) {
      const float u = length * (static_cast<float>(i) / 20.0F - 0.5F);
      const float v = width * (static_cast<float>(j) / 8.0F - 0.5F);
      const float z = z0 + (z1 - z0) * static_cast<float>((i + j) % 5) / 4.0F;
      points.push_back(PointXYZI{cx + c * u - s * v, cy + s * u + c * v, z, 0.0F});
    }
  }
  return points;
}

Cluster describe(const std::vector<PointXYZI>& points) {
  std::vector<std::uint32_t> idx(points.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::vector<Vec2f> scratch(cluster::detail::geometry_scratch_size(points.size()));
  Cluster c;
  cluster::detail::describe_cluster(PointView(points.data(), points.size()), Span<const std::uint32_t>(idx.data(), idx.size()),
                           scratch.data(), c);
  return c;
}

}  // namespace

TEST_CASE("minimum-area rectangle of rotated rectangles", "[cluster][geometry]") {
  for (const float yaw : {0.0F, 0.3F, -0.7F, 1.2F, 1.5707F}) {
    const auto points = rectangle(25.0F, -12.0F, 4.2F, 1.8F, yaw, -1.6F, -0.2F);
    const Cluster c = describe(points);
    CHECK(c.count == points.size());
    CHECK(c.box.size.x() == Approx(4.2F).margin(1e-3));
    CHECK(c.box.size.y() == Approx(1.8F).margin(1e-3));
    CHECK(c.box.size.z() == Approx(1.4F).margin(1e-5));
    CHECK(c.height_m == Approx(1.4F).margin(1e-5));
    CHECK(c.box.center.x() == Approx(25.0F).margin(1e-3));
    CHECK(c.box.center.y() == Approx(-12.0F).margin(1e-3));
    CHECK(c.box.center.z() == Approx(-0.9F).margin(1e-5));
    // Yaw of the long side, modulo pi, in [-pi/2, pi/2).
    float expected = yaw;
    if (expected >= 1.5707964F) expected -= 3.1415927F;
    CHECK(std::fabs(std::sin(c.box.yaw_rad - expected)) < 1e-3F);
    CHECK(c.box.yaw_rad >= -1.5707964F);
    CHECK(c.box.yaw_rad < 1.5707964F);
  }
}

TEST_CASE("centroid and axis-aligned box against a direct computation", "[cluster][geometry]") {
  const auto points = oracle::uniform_cloud(4, 500, 3.0F);
  const Cluster c = describe(points);
  double sx = 0, sy = 0, sz = 0;
  float min_x = points[0].x, max_x = points[0].x, min_z = points[0].z, max_z = points[0].z;
  for (const auto& p : points) {
    sx += static_cast<double>(p.x);
    sy += static_cast<double>(p.y);
    sz += static_cast<double>(p.z);
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_z = std::min(min_z, p.z);
    max_z = std::max(max_z, p.z);
  }
  CHECK(c.centroid.x() == Approx(sx / 500.0).margin(1e-4));
  CHECK(c.centroid.y() == Approx(sy / 500.0).margin(1e-4));
  CHECK(c.centroid.z() == Approx(sz / 500.0).margin(1e-4));
  CHECK(c.min.x() == min_x);
  CHECK(c.max.x() == max_x);
  CHECK(c.height_m == max_z - min_z);
  // The rectangle contains every point and its area is at most the axis-aligned one.
  const float cs = std::cos(c.box.yaw_rad), sn = std::sin(c.box.yaw_rad);
  for (const auto& p : points) {
    const float dx = p.x - c.box.center.x(), dy = p.y - c.box.center.y();
    CHECK(std::fabs(cs * dx + sn * dy) <= 0.5F * c.box.size.x() + 1e-4F);
    CHECK(std::fabs(-sn * dx + cs * dy) <= 0.5F * c.box.size.y() + 1e-4F);
  }
  CHECK(c.box.size.x() * c.box.size.y() <= (c.max.x() - c.min.x()) * (c.max.y() - c.min.y()) + 1e-4F);
}

TEST_CASE("degenerate clusters: one point, duplicates, collinear", "[cluster][geometry]") {
  const Cluster single = describe({PointXYZI{3.0F, 4.0F, -1.0F, 0.0F}});
  CHECK(single.box.size.x() == 0.0F);
  CHECK(single.box.size.y() == 0.0F);
  CHECK(single.box.center.x() == Approx(3.0F));
  const Cluster dup = describe(std::vector<PointXYZI>(5, PointXYZI{1.0F, 1.0F, 0.0F, 0.0F}));
  CHECK(dup.box.size.x() == 0.0F);
  std::vector<PointXYZI> line;
  for (int k = 0; k < 10; ++k) line.push_back(PointXYZI{static_cast<float>(k) * 0.3F, static_cast<float>(k) * 0.4F, 0.0F, 0.0F});
  const Cluster c = describe(line);
  CHECK(c.box.size.x() == Approx(4.5F).margin(1e-4));
  CHECK(c.box.size.y() == Approx(0.0F).margin(1e-4));
  CHECK(std::tan(c.box.yaw_rad) == Approx(4.0F / 3.0F).margin(1e-3));
}

TEST_CASE("volumetric filter keeps paper-sized boxes and counts the rest", "[cluster][volumetric]") {
  VolumetricConfig config;
  REQUIRE(config.validate() == Status::ok);
  std::vector<PointXYZI> scene;
  const auto car = rectangle(10.0F, 0.0F, 4.0F, 1.7F, 0.2F, -1.7F, -0.2F);   // keep
  const auto wall = rectangle(10.0F, 20.0F, 9.0F, 0.5F, 0.0F, -1.7F, 0.0F);  // too long
  const auto flat = rectangle(-10.0F, 0.0F, 2.0F, 1.0F, 0.0F, -1.7F, -1.5F); // too low
  const auto pole = rectangle(-10.0F, 20.0F, 0.3F, 0.3F, 0.0F, -1.7F, 1.0F); // keep
  for (const auto* part : {&car, &wall, &flat, &pole}) scene.insert(scene.end(), part->begin(), part->end());
  ClusterConfig cc;
  oracle::Harness h(cc);
  REQUIRE(h.run(scene) == Status::ok);
  REQUIRE(h.set.size() == 4);
  const auto before = oracle::partition_of(h.set);
  CHECK(apply_volumetric_filter(config, h.set) == 2);
  REQUIRE(h.set.size() == 2);
  CHECK(h.set.stats().volumetric_dropped == 2);
  CHECK(oracle::partition_of(h.set) == oracle::Partition{before[0], before[3]});
  CHECK(h.set.stats().clustered_points == car.size() + pole.size());
  // The reference's height bound (0.1 m) keeps the flat box too.
  VolumetricConfig reference = config;
  reference.min_height_m = 0.1F;
  oracle::Harness h2(cc);
  h2.run(scene);
  CHECK(apply_volumetric_filter(reference, h2.set) == 1);
  VolumetricConfig bad = config;
  bad.min_side_m = 6.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = config;
  bad.max_height_m = std::nanf("");
  CHECK(bad.validate() == Status::invalid_config);
}

// Cluster geometry (centroid, boxes, minimum-area rectangle) and the volumetric filter.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "otl/cluster/detail/cluster_geometry.hpp"
#include "otl/cluster/volumetric.hpp"
#include "otl/core/random.hpp"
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
  std::vector<Vec2f> scratch_points(cluster::detail::GeometryScratch::points_for(points.size()));
  std::vector<std::uint64_t> scratch_keys(cluster::detail::GeometryScratch::keys_for(points.size()));
  cluster::detail::GeometryScratch scratch;
  scratch.points = scratch_points.data();
  scratch.keys = scratch_keys.data();
  Cluster c;
  cluster::detail::describe_cluster(PointView(points.data(), points.size()), Span<const std::uint32_t>(idx.data(), idx.size()),
                                    scratch, c);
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

namespace {

/// Brute-force minimum-area rectangle, in double: a minimum-area enclosing rectangle has a
/// side on a hull edge, and every hull edge is a pair of input points, so trying the
/// direction of every point pair finds it (O(n^3)).
double brute_force_min_area(const std::vector<PointXYZI>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const double dx = static_cast<double>(points[j].x) - static_cast<double>(points[i].x);
      const double dy = static_cast<double>(points[j].y) - static_cast<double>(points[i].y);
      const double norm = std::sqrt(dx * dx + dy * dy);
      if (norm == 0.0) continue;
      const double ux = dx / norm, uy = dy / norm;
      double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u, lo_v = lo_u, hi_v = -lo_u;
      for (const auto& p : points) {
        const double u = ux * static_cast<double>(p.x) + uy * static_cast<double>(p.y);
        const double v = -uy * static_cast<double>(p.x) + ux * static_cast<double>(p.y);
        lo_u = std::min(lo_u, u);
        hi_u = std::max(hi_u, u);
        lo_v = std::min(lo_v, v);
        hi_v = std::max(hi_v, v);
      }
      best = std::min(best, (hi_u - lo_u) * (hi_v - lo_v));
    }
  }
  return best;
}

/// A dense blob near the centre first (whole 16-point chunks strictly inside the octagon:
/// the prefilter drops them without testing a point), then an outline: points on a rotated
/// ellipse, a rotated rectangle's border or a random convex-ish spread.
std::vector<PointXYZI> interior_first_cloud(std::uint64_t seed, int shape) {
  Pcg32 rng(seed);
  const float cx = rng.uniform_float(-40.0F, 40.0F), cy = rng.uniform_float(-40.0F, 40.0F);
  const float yaw = rng.uniform_float(-3.0F, 3.0F), c = std::cos(yaw), s = std::sin(yaw);
  const float a = rng.uniform_float(1.0F, 4.0F), b = rng.uniform_float(0.3F, 2.0F);
  std::vector<PointXYZI> points;
  const auto place = [&](float u, float v) {
    points.push_back(PointXYZI{cx + c * u - s * v, cy + s * u + c * v, rng.uniform_float(-1.5F, 0.0F), 0.0F});
  };
  const int interior = 160 + static_cast<int>(rng.uniform_u32(160));
  for (int k = 0; k < interior; ++k) place(0.3F * a * rng.uniform_float(-1.0F, 1.0F), 0.3F * b * rng.uniform_float(-1.0F, 1.0F));
  const int outline = 24 + static_cast<int>(rng.uniform_u32(60));
  for (int k = 0; k < outline; ++k) {
    const float t = rng.uniform_float(0.0F, 6.2831853F);
    if (shape == 0) {
      place(a * std::cos(t), b * std::sin(t));
    } else if (shape == 1) {
      const float side = rng.uniform_float(-1.0F, 1.0F);
      if (k % 2 == 0) place(a * side, k % 4 == 0 ? b : -b);
      else place(k % 4 == 1 ? a : -a, b * side);
    } else {
      const float r = std::sqrt(rng.uniform_float(0.5F, 1.0F));
      place(a * r * std::cos(t), b * r * std::sin(t));
    }
  }
  return points;
}

}  // namespace

TEST_CASE("minimum-area rectangle against brute force with interior chunks dropped whole", "[cluster][geometry]") {
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 36; ++seed) {
    const int shape = static_cast<int>(seed % 3);
    auto points = interior_first_cloud(seed, shape);
    // Shuffled, the outline points fall into most chunks and the prefilter tests points one
    // by one: the same rectangle must come out.
    const Cluster c = describe(points);
    const double oracle_area = brute_force_min_area(points);
    const double area = static_cast<double>(c.box.size.x()) * static_cast<double>(c.box.size.y());
    CHECK(area == Approx(oracle_area).epsilon(2e-4).margin(1e-6));
    CHECK(c.box.size.x() >= c.box.size.y());
    // Every point lies in the rectangle (float slack).
    const float cs = std::cos(c.box.yaw_rad), sn = std::sin(c.box.yaw_rad);
    bool inside = true;
    for (const auto& p : points) {
      const float dx = p.x - c.box.center.x(), dy = p.y - c.box.center.y();
      inside = inside && std::fabs(cs * dx + sn * dy) <= 0.5F * c.box.size.x() + 2e-4F &&
               std::fabs(-sn * dx + cs * dy) <= 0.5F * c.box.size.y() + 2e-4F;
    }
    CHECK(inside);
    Pcg32 rng(seed + 1000);
    for (std::size_t k = points.size() - 1; k > 0; --k) std::swap(points[k], points[rng.uniform_u32(static_cast<std::uint32_t>(k + 1))]);
    const Cluster shuffled = describe(points);
    const double shuffled_area = static_cast<double>(shuffled.box.size.x()) * static_cast<double>(shuffled.box.size.y());
    CHECK(shuffled_area == Approx(oracle_area).epsilon(2e-4).margin(1e-6));
    ++cases;
  }
  CHECK(cases == 36);
}

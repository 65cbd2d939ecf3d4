// Grid = KD-tree = brute force, on random and adversarial clouds, in both modes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;
using otl::cluster::oracle::brute_force;
using otl::cluster::oracle::Harness;
using otl::cluster::oracle::Partition;
using otl::cluster::oracle::partition_of;

namespace {

/// Runs the grid and (when built) the KD-tree method and checks both against the oracle.
void check_all_methods(const std::vector<PointXYZI>& points, const ClusterConfig& config) {
  const Partition expected = brute_force(points, config);
  Harness grid(oracle::with_method(config, Method::grid));
  REQUIRE(grid.init_status == Status::ok);
  grid.run(points);
  CHECK(partition_of(grid.set) == expected);
  if (!kdtree_available()) return;
  Harness kdtree(oracle::with_method(config, Method::kdtree));
  REQUIRE(kdtree.init_status == Status::ok);
  kdtree.run(points);
  CHECK(partition_of(kdtree.set) == expected);
  CHECK(kdtree.set.stats().components == grid.set.stats().components);
}

ClusterConfig all_components(float tolerance) {
  ClusterConfig c;
  c.tolerance_m = tolerance;
  c.min_points = 1;
  c.max_points = 1000000;
  c.max_clusters = 8192;
  return c;
}

std::vector<PointXYZI> clumped_cloud(std::uint64_t seed, int clumps, int per_clump, float sigma) {
  Pcg32 rng(seed);
  std::vector<PointXYZI> points;
  for (int c = 0; c < clumps; ++c) {
    const float cx = rng.uniform_float(-30.0F, 30.0F);
    const float cy = rng.uniform_float(-30.0F, 30.0F);
    for (int k = 0; k < per_clump; ++k) {
      points.push_back(PointXYZI{cx + sigma * static_cast<float>(rng.normal()),
                                 cy + sigma * static_cast<float>(rng.normal()), rng.uniform_float(-2.0F, 0.0F), 0.0F});
    }
  }
  return points;
}

}  // namespace

TEST_CASE("uniform clouds: grid = kdtree = brute force", "[cluster][partition]") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const float tol = 0.2F + 0.15F * static_cast<float>(seed);
    check_all_methods(oracle::uniform_cloud(seed, 2500, 15.0F), all_components(tol));
    ClusterConfig filtered = all_components(tol);
    filtered.min_points = 3;
    filtered.max_points = 40;
    check_all_methods(oracle::uniform_cloud(seed + 100, 2500, 15.0F), filtered);
  }
}

TEST_CASE("clumped clouds: grid = kdtree = brute force", "[cluster][partition]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    check_all_methods(clumped_cloud(seed, 25, 80, 0.4F), all_components(0.5F));
    ClusterConfig paper;  // min 20, max 100000
    check_all_methods(clumped_cloud(seed + 10, 25, 80, 0.3F), paper);
  }
}

TEST_CASE("collinear and duplicated points", "[cluster][partition]") {
  Pcg32 rng(7);
  std::vector<PointXYZI> line;
  float x = -20.0F;
  for (int k = 0; k < 1500; ++k) {  // gaps around the tolerance along a slanted line
    x += rng.uniform_float(0.3F, 0.7F);
    line.push_back(PointXYZI{x, 0.25F * x + 1.0F, -1.0F, 0.0F});
  }
  check_all_methods(line, all_components(0.5F));
  std::vector<PointXYZI> duplicated;
  for (int k = 0; k < 300; ++k) {
    const PointXYZI p{rng.uniform_float(-5.0F, 5.0F), rng.uniform_float(-5.0F, 5.0F), -1.0F, 0.0F};
    const int copies = 1 + static_cast<int>(rng.uniform_u32(6));
    for (int c = 0; c < copies; ++c) duplicated.push_back(p);
  }
  check_all_methods(duplicated, all_components(0.3F));
}

TEST_CASE("pairs at exactly tol and at tol (1 +- 1e-6)", "[cluster][partition]") {
  const float tol = 0.5F;
  Pcg32 rng(11);
  std::vector<PointXYZI> points;
  int exact_pairs = 0;
  for (int k = 0; k < 400; ++k) {
    const float x0 = rng.uniform_float(-40.0F, 40.0F);
    const float y0 = rng.uniform_float(-40.0F, 40.0F);
    const int kind = k % 3;
    const float scale = kind == 0 ? 1.0F : (kind == 1 ? 1.0F - 1e-6F : 1.0F + 1e-6F);
    if (k % 2 == 0) {  // axis-aligned: dx exactly tol * scale
      points.push_back(PointXYZI{x0, y0, -1.0F, 0.0F});
      points.push_back(PointXYZI{x0 + tol * scale, y0, -1.0F, 0.0F});
      exact_pairs += kind == 0 && (x0 + tol) - x0 == tol ? 1 : 0;
    } else {  // a random direction
      const float angle = rng.uniform_float(0.0F, 6.2831853F);
      points.push_back(PointXYZI{x0, y0, -1.0F, 0.0F});
      points.push_back(
          PointXYZI{x0 + tol * scale * std::cos(angle), y0 + tol * scale * std::sin(angle), -1.0F, 0.0F});
    }
  }
  CHECK(exact_pairs > 10);  // the exact-tol case really occurs
  check_all_methods(points, all_components(tol));
  // Points at exactly tol never connect: (0,0) and (0.5,0).
  std::vector<PointXYZI> two{{0.0F, 0.0F, 0.0F, 0.0F}, {0.5F, 0.0F, 0.0F, 0.0F}};
  Harness grid(all_components(0.5F));
  grid.run(two);
  CHECK(grid.set.size() == 2);
}

TEST_CASE("points on grid-cell borders and far from the sensor", "[cluster][partition]") {
  // Points at multiples of the grid's cell side and a tolerance that makes the coordinate
  // to tolerance ratio the largest validate() allows.
  ClusterConfig config = all_components(0.01F);
  config.max_abs_coordinate_m = 1000.0F;
  REQUIRE(config.validate() == Status::ok);
  Pcg32 rng(3);
  std::vector<PointXYZI> points;
  const float side = 0.01F * 0.70710678F * 15.0F / 16.0F;
  for (int k = 0; k < 1500; ++k) {
    const float base_x = 999.0F * (rng.uniform_float() < 0.5F ? -1.0F : 1.0F);
    const float cx = std::floor(base_x / side) * side + static_cast<float>(rng.uniform_u32(20)) * side;
    const float cy = static_cast<float>(rng.uniform_u32(20)) * side - 500.0F;
    points.push_back(PointXYZI{cx + rng.uniform_float(-1e-4F, 1e-4F), cy, -1.0F, 0.0F});
  }
  check_all_methods(points, config);
}

TEST_CASE("rings mode with the centroid merge: grid = kdtree = brute force", "[cluster][partition][rings]") {
  ClusterConfig config;
  config.use_rings = true;
  config.min_points = 5;
  Pcg32 rng(5);
  for (int round = 0; round < 3; ++round) {
    std::vector<PointXYZI> points;
    // Clumps centred on and around the ring limits, so objects straddle rings.
    const float centres[] = {5.0F, 14.8F, 15.2F, 29.5F, 30.4F, 44.9F, 45.3F, 59.7F, 60.6F, 75.0F};
    for (const float r : centres) {
      const float angle = rng.uniform_float(0.0F, 6.2831853F);
      for (int k = 0; k < 40; ++k) {
        const float rr = r + rng.uniform_float(-0.8F, 0.8F);
        const float aa = angle + rng.uniform_float(-0.02F, 0.02F);
        points.push_back(PointXYZI{rr * std::cos(aa), rr * std::sin(aa), -1.0F, 0.0F});
      }
    }
    const auto noise = oracle::uniform_cloud(100 + static_cast<std::uint64_t>(round), 1500, 70.0F);
    points.insert(points.end(), noise.begin(), noise.end());
    check_all_methods(points, config);
    ClusterConfig single_pass = config;
    single_pass.merge_passes = 1;
    check_all_methods(points, single_pass);
  }
}

TEST_CASE("the merge includes the seed cluster (reference bug fixed)", "[cluster][rings]") {
  // Two 20-point pieces either side of the 15 m ring limit, centroids 1 m apart: the
  // reference merge leaves the seed out; ours makes one cluster.
  std::vector<PointXYZI> points;
  for (int k = 0; k < 20; ++k) {
    points.push_back(PointXYZI{14.5F + 0.02F * static_cast<float>(k % 5), 0.1F * static_cast<float>(k / 5), -1.0F, 0.0F});
    points.push_back(PointXYZI{15.5F + 0.02F * static_cast<float>(k % 5), 0.1F * static_cast<float>(k / 5), -1.0F, 0.0F});
  }
  ClusterConfig config;
  config.use_rings = true;
  Harness grid(config);
  REQUIRE(grid.run(points) == Status::ok);
  REQUIRE(grid.set.size() == 1);
  CHECK(grid.set[0].count == 40);
  CHECK(grid.set.stats().merges == 1);
  ClusterConfig no_merge = config;
  no_merge.merge_passes = 0;
  Harness split(no_merge);
  split.run(points);
  CHECK(split.set.size() == 2);
}

TEST_CASE("all points in one cell, and one cluster of 30000 points", "[cluster][partition]") {
  std::vector<PointXYZI> one_cell = oracle::uniform_cloud(9, 20000, 0.05F);
  Harness grid(all_components(0.5F));
  REQUIRE(grid.run(one_cell) == Status::ok);
  REQUIRE(grid.set.size() == 1);
  CHECK(grid.set[0].count == 20000);
  CHECK(grid.clusterer.method() == Method::grid);
  check_all_methods(oracle::uniform_cloud(10, 6000, 4.0F), all_components(0.5F));
  const std::vector<PointXYZI> disc = oracle::uniform_cloud(11, 30000, 8.0F);
  Harness big(all_components(0.5F));
  REQUIRE(big.run(disc) == Status::ok);
  REQUIRE(big.set.size() == 1);
  CHECK(big.set[0].count == 30000);
  if (kdtree_available()) {
    Harness kdtree(oracle::with_method(all_components(0.5F), Method::kdtree));
    kdtree.run(disc);
    CHECK(partition_of(kdtree.set) == partition_of(big.set));
  }
}

TEST_CASE("a frame with rejected points clusters the others exactly as the usual frame", "[cluster][partition]") {
  // Every point admitted takes the grid's fast path (no index table, extents from one vector
  // pass); one NaN, infinite or out-of-range point sends the frame down the general path.
  // Appended at the end, the rejected point leaves the others' indices unchanged, so the two
  // outputs must agree to the bit: clusters, indices and geometry.
  const std::vector<PointXYZI> usual = clumped_cloud(31, 20, 60, 0.35F);
  ClusterConfig config = all_components(0.5F);
  config.max_abs_coordinate_m = 500.0F;
  Harness reference(config);
  REQUIRE(reference.init_status == Status::ok);
  REQUIRE(reference.run(usual) == Status::ok);
  const float nan = std::nanf("");
  const float inf = std::numeric_limits<float>::infinity();
  for (const PointXYZI bad : {PointXYZI{nan, 0.0F, 0.0F, 0.0F}, PointXYZI{1.0F, 1.0F, -inf, 0.0F},
                              PointXYZI{600.0F, 0.0F, 0.0F, 0.0F}, PointXYZI{0.0F, 0.0F, -501.0F, 0.0F}}) {
    std::vector<PointXYZI> frame = usual;
    frame.push_back(bad);
    Harness h(config);
    REQUIRE(h.init_status == Status::ok);
    CHECK(h.run(frame) != Status::ok);  // non_finite_input or out_of_bounds
    REQUIRE(h.set.size() == reference.set.size());
    CHECK(partition_of(h.set) == partition_of(reference.set));
    for (std::size_t k = 0; k < h.set.size(); ++k) {
      const Cluster& a = h.set[k];
      const Cluster& b = reference.set[k];
      CHECK(a.centroid == b.centroid);
      CHECK(a.min == b.min);
      CHECK(a.max == b.max);
      CHECK(a.box.center == b.box.center);
      CHECK(a.box.size == b.box.size);
      CHECK(a.box.yaw_rad == b.box.yaw_rad);
    }
  }
}

TEST_CASE("zeros and denormal coordinates: grid = kdtree = brute force", "[cluster][partition]") {
  // The grid's cell extent comes from vector min / max over the frame, which ARMv7 NEON flushes
  // to zero for denormals; the partition must not notice (one cell of slack per side).
  const float tiny = 1.0e-39F;  // denormal
  std::vector<PointXYZI> points;
  for (const float x : {-tiny, -0.0F, 0.0F, tiny, -1.0e-45F, 0.26F}) {
    for (const float y : {-tiny, 0.0F, tiny, -0.26F}) points.push_back(PointXYZI{x, y, -1.0F, 0.0F});
  }
  for (int k = 0; k < 6; ++k) points.push_back(PointXYZI{-0.6F - 0.3F * static_cast<float>(k), -tiny, -1.0F, 0.0F});
  check_all_methods(points, all_components(0.5F));
  check_all_methods(points, all_components(0.3F));
}

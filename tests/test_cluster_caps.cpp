// Capacities, bad input, config validation and the no-allocation proof.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "otl/cluster/preprocess.hpp"
#include "otl/cluster/volumetric.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;
using otl::cluster::oracle::Harness;

namespace {

/// count separated clumps of per points each on a line (5 m apart).
std::vector<PointXYZI> clumps(int count, int per) {
  std::vector<PointXYZI> points;
  for (int c = 0; c < count; ++c) {
    for (int k = 0; k < per; ++k) {
      points.push_back(PointXYZI{5.0F * static_cast<float>(c % 100) - 250.0F + 0.01F * static_cast<float>(k),
                                 5.0F * static_cast<float>(c / 100), -1.0F, 0.0F});
    }
  }
  return points;
}

std::vector<Method> methods() {
  std::vector<Method> m{Method::grid};
  if (kdtree_available()) m.push_back(Method::kdtree);
  return m;
}

}  // namespace

TEST_CASE("more clusters than max_clusters: the first ones kept, the rest counted", "[cluster][caps]") {
  for (const Method method : methods()) {
    ClusterConfig config;
    config.method = method;
    config.min_points = 3;
    config.max_clusters = 10;
    const auto points = clumps(25, 4);
    Harness h(config);
    REQUIRE(h.init_status == Status::ok);
    CHECK(h.run(points) == Status::capacity_exceeded);
    CHECK(h.set.status() == Status::capacity_exceeded);
    REQUIRE(h.set.size() == 10);
    CHECK(h.set.stats().capacity_clusters == 15);
    CHECK(h.set.stats().capacity_cluster_points == 60);
    CHECK(h.set.indices(h.set[9])[0] == 36);  // the 10th clump by smallest index
    CHECK(oracle::partition_of(h.set) == oracle::brute_force(points, config));
  }
}

TEST_CASE("output storage smaller than the config: whole clusters that fit", "[cluster][caps]") {
  ClusterConfig config;
  config.min_points = 3;
  const auto points = clumps(6, 10);
  Harness few_records(config, 4, 0);
  CHECK(few_records.run(points) == Status::capacity_exceeded);
  CHECK(few_records.set.size() == 4);
  CHECK(few_records.set.stats().capacity_clusters == 2);
  Harness few_indices(config, 0, 25);
  CHECK(few_indices.run(points) == Status::capacity_exceeded);
  CHECK(few_indices.set.size() == 2);
  CHECK(few_indices.set.stats().clustered_points == 20);
  CHECK(few_indices.set.stats().capacity_cluster_points == 40);
}

TEST_CASE("more points than max_input_points: the first ones clustered, the rest counted", "[cluster][caps]") {
  for (const Method method : methods()) {
    ClusterConfig config;
    config.method = method;
    config.min_points = 1;
    config.max_input_points = 100;
    const auto points = clumps(30, 5);  // 150 points
    Harness h(config);
    CHECK(h.run(points) == Status::capacity_exceeded);
    CHECK(h.set.stats().input_points == 150);
    CHECK(h.set.stats().over_capacity_points == 50);
    CHECK(h.set.size() == 20);
    for (const Cluster& c : h.set.clusters()) {
      for (const auto i : h.set.indices(c)) CHECK(i < 100);
    }
  }
}

TEST_CASE("min_points and max_points drop and count components", "[cluster][caps]") {
  ClusterConfig config;
  config.min_points = 5;
  config.max_points = 8;
  std::vector<PointXYZI> points = clumps(1, 4);  // too small
  for (const auto& p : clumps(2, 6)) points.push_back(PointXYZI{p.x, p.y + 50.0F, p.z, 0.0F});
  for (const auto& p : clumps(1, 9)) points.push_back(PointXYZI{p.x, p.y - 50.0F, p.z, 0.0F});  // too large
  Harness h(config);
  CHECK(h.run(points) == Status::ok);
  CHECK(h.set.size() == 2);
  CHECK(h.set.stats().components == 4);
  CHECK(h.set.stats().small_clusters == 1);
  CHECK(h.set.stats().small_cluster_points == 4);
  CHECK(h.set.stats().large_clusters == 1);
  CHECK(h.set.stats().large_cluster_points == 9);
}

TEST_CASE("bad input: NaN, Inf, 1e30 and empty frames", "[cluster][bad-input]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (const Method method : methods()) {
    ClusterConfig config;
    config.method = method;
    config.min_points = 3;
    std::vector<PointXYZI> points = clumps(2, 5);
    Harness reference(config);
    reference.run(points);
    const auto expected = oracle::partition_of(reference.set);
    // Poison points appended at the end: indices of the clean points do not change.
    points.push_back(PointXYZI{nan, 0.0F, 0.0F, 0.0F});
    points.push_back(PointXYZI{0.0F, inf, 0.0F, 0.0F});
    points.push_back(PointXYZI{0.0F, 0.0F, -inf, 0.0F});
    Harness h(config);
    CHECK(h.run(points) == Status::non_finite_input);
    CHECK(h.set.stats().non_finite_points == 3);
    CHECK(oracle::partition_of(h.set) == expected);
    points.resize(10);
    points.push_back(PointXYZI{1e30F, 0.0F, 0.0F, 0.0F});
    points.push_back(PointXYZI{0.0F, -1e30F, 0.0F, 0.0F});
    points.push_back(PointXYZI{0.0F, 0.0F, 1e30F, 0.0F});
    Harness far(config);
    CHECK(far.run(points) == Status::out_of_bounds);
    CHECK(far.set.stats().out_of_range_points == 3);
    CHECK(oracle::partition_of(far.set) == expected);
    Harness empty(config);
    CHECK(empty.run({}) == Status::empty_input);
    CHECK(empty.set.empty());
  }
}

TEST_CASE("validate() rejects bad configs, init() refuses them", "[cluster][config]") {
  CHECK(ClusterConfig{}.validate() == Status::ok);
  const float nan = std::nanf("");
  auto expect_invalid = [](ClusterConfig c) {
    CHECK(c.validate() == Status::invalid_config);
    std::vector<unsigned char> buffer(1 << 16);
    Arena arena(buffer.data(), buffer.size());
    GridClusterer g;
    CHECK(g.init(c, arena) == Status::invalid_config);
  };
  for (const float tol : {0.0F, -0.5F, nan, std::numeric_limits<float>::infinity(), 1e-4F}) {
    ClusterConfig c;
    c.tolerance_m = tol;
    expect_invalid(c);
  }
  ClusterConfig c;
  c.use_rings = true;
  c.ring_tolerances_m[2] = nan;
  expect_invalid(c);
  c = ClusterConfig{};
  c.ring_limits_m[1] = 10.0F;  // not increasing
  expect_invalid(c);
  c = ClusterConfig{};
  c.min_points = 0;
  expect_invalid(c);
  c = ClusterConfig{};
  c.max_points = 10;  // < min_points
  expect_invalid(c);
  c = ClusterConfig{};
  c.max_input_points = static_cast<std::uint32_t>(kMaxPointsPerFrame + 1);
  expect_invalid(c);
  c = ClusterConfig{};
  c.max_clusters = 0;
  expect_invalid(c);
  c = ClusterConfig{};
  c.tolerance_m = 0.005F;  // 1000 m / 0.005 m exceeds the grid's exactness bound
  expect_invalid(c);
  c = ClusterConfig{};
  c.merge_distance_m = -1.0F;
  expect_invalid(c);
  c = ClusterConfig{};
  c.method = Method::kdtree;
  CHECK(c.validate() == (kdtree_available() ? Status::ok : Status::invalid_config));
  // Not initialised / too small an arena.
  GridClusterer g;
  ClusterSet set;
  CHECK(g.cluster(PointView(), set) == Status::not_initialized);
  std::vector<unsigned char> small(1024);
  Arena arena(small.data(), small.size());
  CHECK(g.init(ClusterConfig{}, arena) == Status::capacity_exceeded);
  CHECK(set.init(arena, 1024, 131072) == Status::capacity_exceeded);
}

TEST_CASE("no heap allocation per frame after init()", "[cluster][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  std::vector<PointXYZI> frame = oracle::uniform_cloud(21, 20000, 30.0F);
  const auto clumped = clumps(40, 25);
  frame.insert(frame.end(), clumped.begin(), clumped.end());
  frame.push_back(PointXYZI{std::nanf(""), 0.0F, 0.0F, 0.0F});
  ClusterConfig single;
  single.min_points = 5;
  ClusterConfig rings = single;
  rings.use_rings = true;
  for (const ClusterConfig& config : {single, rings}) {
    Harness h(config);
    REQUIRE(h.init_status == Status::ok);
    oracle::PreprocessHarness pre{PreprocessConfig{}};
    REQUIRE(pre.init_status == Status::ok);
    pre.origin.resize(frame.size());
    std::size_t allocations = 0;
    {
      otl::test::AllocRegion region;
      for (int repeat = 0; repeat < 3; ++repeat) {
        pre.pre.run(PointView(frame.data(), frame.size()), pre.out, Span<std::uint32_t>(pre.origin.data(), pre.origin.size()));
        h.clusterer.cluster(PointView(frame.data(), frame.size()), h.set);
        apply_volumetric_filter(VolumetricConfig{}, h.set);
        h.clusterer.cluster(pre.out.span(), h.set);
      }
      allocations = region.allocations();
    }
    CHECK(allocations == 0);
    CHECK(h.set.size() > 0);
  }
}

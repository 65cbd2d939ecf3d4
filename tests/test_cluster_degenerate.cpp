// Degenerate clouds (issue 17): tens of thousands of identical points, or all within 1 cm.
// Every radius search in such a blob reports the whole blob, so the KD-tree method's region
// growing, which searched around every point, did n² work (40 k points 3.9 s, 120 k > 60 s).
// It must stay exact (the grid's output, bit for bit, which the oracle tests establish on
// ordinary clouds) with work near-linear in n: checked on its count of reported points,
// never on time (the timings are in docs/benchmarks.md, from otl_bench_cluster).
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "otl/cluster/kdtree_clusterer.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;
using otl::cluster::oracle::partition_of;

namespace {

std::vector<PointXYZI> identical(std::size_t n, float x, float y) {
  return std::vector<PointXYZI>(n, PointXYZI{x, y, -1.0F, 0.5F});
}

/// n points uniform in a side x side square at (x, y).
std::vector<PointXYZI> square(std::uint64_t seed, std::size_t n, float x, float y, float side) {
  Pcg32 rng(seed);
  std::vector<PointXYZI> points(n);
  for (auto& p : points) p = PointXYZI{x + rng.uniform_float(0.0F, side), y + rng.uniform_float(0.0F, side), -1.0F, 0.5F};
  return points;
}

void append(std::vector<PointXYZI>& to, const std::vector<PointXYZI>& from) { to.insert(to.end(), from.begin(), from.end()); }

/// The KD-tree method on its own (not behind Clusterer), for its work counter.
struct KdTreeHarness {
  explicit KdTreeHarness(const ClusterConfig& config)
      : bytes(KdTreeClusterer::required_bytes(config) +
              ClusterSet::required_bytes(config.max_clusters, config.max_input_points)),
        buffer(new unsigned char[bytes]),
        arena(buffer.get(), bytes) {
    status = clusterer.init(config, arena);
    if (status == Status::ok) status = set.init(arena, config.max_clusters, config.max_input_points);
  }
  std::size_t bytes;
  std::unique_ptr<unsigned char[]> buffer;
  Arena arena;
  KdTreeClusterer clusterer;
  ClusterSet set;
  Status status = Status::not_initialized;
};

/// Clusters points with the grid and the KD-tree: same status, partition and statistics.
/// Returns the KD-tree's reported points per input point.
double check_kdtree_equals_grid(const std::vector<PointXYZI>& points, const ClusterConfig& config) {
  oracle::Harness grid(oracle::with_method(config, Method::grid));
  REQUIRE(grid.init_status == Status::ok);
  const Status grid_status = grid.run(points);
  KdTreeHarness kdtree(oracle::with_method(config, Method::kdtree));
  REQUIRE(kdtree.status == Status::ok);
  CHECK(kdtree.clusterer.cluster(PointView(points.data(), points.size()), kdtree.set) == grid_status);
  CHECK(partition_of(kdtree.set) == partition_of(grid.set));
  const ClusterStats& a = kdtree.set.stats();
  const ClusterStats& b = grid.set.stats();
  CHECK(a.components == b.components);
  CHECK(a.small_clusters == b.small_clusters);
  CHECK(a.small_cluster_points == b.small_cluster_points);
  CHECK(a.large_clusters == b.large_clusters);
  CHECK(a.large_cluster_points == b.large_cluster_points);
  CHECK(a.clustered_points == b.clustered_points);
  return static_cast<double>(kdtree.clusterer.last_reported_points()) / static_cast<double>(points.size());
}

}  // namespace

TEST_CASE("degenerate: 20 000 identical points are one cluster, KD-tree = grid, near-linear work", "[cluster][degenerate]") {
  if (!kdtree_available()) {
    WARN("SKIPPED: KD-tree method not built (OTL_ENABLE_KDTREE=OFF)");
    return;
  }
  const auto points = identical(20000, 10.0F, 5.0F);
  const ClusterConfig config;  // 20 .. 100 000 points
  KdTreeHarness kdtree(oracle::with_method(config, Method::kdtree));
  REQUIRE(kdtree.clusterer.cluster(PointView(points.data(), points.size()), kdtree.set) == Status::ok);
  REQUIRE(kdtree.set.size() == 1);
  CHECK(kdtree.set[0].count == 20000);
  CHECK(kdtree.set.stats().components == 1);
  const double per_point = check_kdtree_equals_grid(points, config);
  INFO("reported points per input point " << per_point);
  CHECK(per_point <= 4.0);  // the seed's search and one covering search (was 20 000)
}

TEST_CASE("degenerate: 20 000 points within 1 cm are one cluster, KD-tree = grid, near-linear work", "[cluster][degenerate]") {
  if (!kdtree_available()) {
    WARN("SKIPPED: KD-tree method not built (OTL_ENABLE_KDTREE=OFF)");
    return;
  }
  const auto points = square(1, 20000, 10.0F, 5.0F, 0.01F);
  const double per_point = check_kdtree_equals_grid(points, ClusterConfig{});
  INFO("reported points per input point " << per_point);
  CHECK(per_point <= 4.0);
}

TEST_CASE("degenerate: blobs above max_points are dropped and counted (caps reported, not silent)", "[cluster][degenerate]") {
  if (!kdtree_available()) {
    WARN("SKIPPED: KD-tree method not built (OTL_ENABLE_KDTREE=OFF)");
    return;
  }
  std::vector<PointXYZI> points = identical(20000, 10.0F, 5.0F);
  append(points, square(2, 20000, 20.0F, 5.0F, 0.01F));
  append(points, square(3, 50, 30.0F, 5.0F, 1.0F));  // an ordinary cluster
  ClusterConfig config;
  config.max_points = 10000;
  KdTreeHarness kdtree(oracle::with_method(config, Method::kdtree));
  REQUIRE(kdtree.clusterer.cluster(PointView(points.data(), points.size()), kdtree.set) == Status::ok);
  const ClusterStats& stats = kdtree.set.stats();
  CHECK(stats.large_clusters == 2);
  CHECK(stats.large_cluster_points == 40000);
  CHECK(stats.clustered_points + stats.small_cluster_points == 50);
  REQUIRE(kdtree.set.size() >= 1);
  for (const Cluster& c : kdtree.set.clusters()) CHECK(kdtree.set.indices(c)[0] >= 40000);
  const double per_point = check_kdtree_equals_grid(points, config);
  CHECK(per_point <= 4.0);
}

TEST_CASE("degenerate: a blob with a point just out of reach, a dense 1 m line, 120 000 points: exact and bounded",
          "[cluster][degenerate]") {
  if (!kdtree_available()) {
    WARN("SKIPPED: KD-tree method not built (OTL_ENABLE_KDTREE=OFF)");
    return;
  }
  const ClusterConfig config;  // tolerance 0.5 m
  SECTION("identical points and a lone point 0.5001 m away (never labelled while the blob grows)") {
    std::vector<PointXYZI> points = identical(20000, 10.0F, 5.0F);
    points.push_back(PointXYZI{10.5001F, 5.0F, -1.0F, 0.5F});
    const double per_point = check_kdtree_equals_grid(points, config);
    INFO("reported points per input point " << per_point);
    CHECK(per_point <= 6.0);  // the blob's two searches, and the lone point's two (they report the blob)
  }
  SECTION("a line of 20 000 points 1 m long") {
    std::vector<PointXYZI> points;
    for (std::size_t k = 0; k < 20000; ++k) points.push_back(PointXYZI{10.0F + 5e-5F * static_cast<float>(k), 5.0F, -1.0F, 0.5F});
    const double per_point = check_kdtree_equals_grid(points, config);
    INFO("reported points per input point " << per_point);
    CHECK(per_point <= 40.0);  // was ~10 000
  }
  SECTION("120 000 points within 1 cm, max_points 100 000: one large component, counted") {
    const auto points = square(4, 120000, -20.0F, 3.0F, 0.01F);
    const double per_point = check_kdtree_equals_grid(points, config);
    CHECK(per_point <= 4.0);
  }
}

#include "otl/cluster/self_test.hpp"

#include <cmath>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/grid_clusterer.hpp"
#include "otl/cluster/preprocess.hpp"

namespace otl::cluster {
namespace {

constexpr std::uint32_t kScenePoints = 48;

// Scene: a 1.0 x 0.4 m rectangle grid of 33 points (11 x 3, 0.1 m and 0.2 m steps) at
// x = 10 m, a clump of 12 points 5 m away, and 3 isolated points.
std::uint32_t make_scene(PointXYZI* points) noexcept {
  std::uint32_t n = 0;
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 3; ++j) {
      points[n++] = PointXYZI{10.0F + 0.1F * static_cast<float>(i), 2.0F + 0.2F * static_cast<float>(j),
                              -1.0F + 0.05F * static_cast<float>(j), 0.5F};
    }
  }
  for (int i = 0; i < 12; ++i) {
    points[n++] = PointXYZI{10.0F + 0.02F * static_cast<float>(i), 7.0F, -1.5F, 0.1F};
  }
  points[n++] = PointXYZI{20.0F, 0.0F, -1.0F, 0.0F};
  points[n++] = PointXYZI{30.0F, 0.0F, -1.0F, 0.0F};
  points[n++] = PointXYZI{40.0F, 0.0F, -1.0F, 0.0F};
  return n;
}

bool near(float a, float b, float tol) noexcept { return std::fabs(a - b) <= tol; }

alignas(16) unsigned char g_arena_buffer[96 * 1024];  // the grid's radix histograms take 32 KiB
PointXYZI g_scene[kScenePoints];

}  // namespace

std::uint32_t self_test() noexcept {
  std::uint32_t failures = 0;
  Arena arena(g_arena_buffer, sizeof(g_arena_buffer));
  ClusterConfig config;
  config.max_input_points = kScenePoints;
  config.max_clusters = 8;
  config.min_points = 5;
  GridClusterer clusterer;
  ClusterSet set;
  if (clusterer.init(config, arena) != Status::ok || set.init(arena, 8, kScenePoints) != Status::ok) {
    return kClusterSelfTestInit;
  }
  const std::uint32_t n = make_scene(g_scene);
  const Status status = clusterer.cluster(PointView(g_scene, n), set);
  if (status != Status::ok || set.size() != 2 || set[0].count != 33 || set[1].count != 12 ||
      set.indices(set[1])[0] != 33 || set.stats().small_clusters != 3) {
    failures |= kClusterSelfTestPartition;
  } else if (!near(set[0].box.size.x(), 1.0F, 1e-4F) || !near(set[0].box.size.y(), 0.4F, 1e-4F) ||
             !near(set[0].height_m, 0.1F, 1e-4F) || !near(set[0].centroid.x(), 10.5F, 1e-4F)) {
    failures |= kClusterSelfTestGeometry;
  }
  // Preprocessing: range crop 2..25 m keeps 33 + 12 + 1 points; z clip [-1.2, 0] drops the clump.
  PreprocessConfig pre = PreprocessConfig::minimal();
  pre.max_input_points = kScenePoints;
  pre.range_crop = true;
  pre.max_range_m = 25.0F;
  pre.z_clip = true;
  pre.z_min_m = -1.2F;
  Preprocessor preprocessor;
  BoundedVector<PointXYZI> kept;
  if (preprocessor.init(pre, arena) != Status::ok || kept.init(arena, kScenePoints) != Status::ok) {
    return failures | kClusterSelfTestInit;
  }
  if (preprocessor.run(PointView(g_scene, n), kept, Span<std::uint32_t>()) != Status::ok || kept.size() != 34 ||
      preprocessor.stats().range_cropped != 2 || preprocessor.stats().z_clipped != 12) {
    failures |= kClusterSelfTestPreprocess;
  }
  return failures;
}

}  // namespace otl::cluster

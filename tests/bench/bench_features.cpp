// Features hot path: the 61-value descriptor of every cluster of a real KITTI frame, for
// three sources of clusters (tests/test_features_pipeline.hpp, tests/test_features_frames.hpp):
//   - pipeline: otl::cluster's paper preprocessing and segmentor (what the learner describes);
//   - otl cluster defaults: the CLI's crop without voxel grid (about twice the points);
//   - test grouping: the TEST-ONLY 0.1 m voxel average + 0.5 m grid flood fill, which keeps
//     every point of its height band, small groups included (more than the pipeline).
// Baselines, timed in the same run:
//   - one pass summing every clustered point (the memory-traffic floor);
//   - the double-precision Eigen oracle of the tests (straightforward implementation).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "../test_features_frames.hpp"
#include "../test_features_pipeline.hpp"
#include "../test_features_support.hpp"
#include "bench.hpp"

namespace {

using namespace otl::features;

volatile float g_sink = 0.0F;

struct Frame {
  std::string name;
  std::vector<otl::PointXYZI> points;
  test::Clusters clusters;
  std::size_t clustered_points = 0;
};

float sum_pass(const Frame& frame) {
  float s = 0.0F;
  for (std::uint32_t i : frame.clusters.indices) s += frame.points[i].x + frame.points[i].z;
  return s;
}

float oracle_pass(const Frame& frame, Convention convention) {
  float s = 0.0F;
  std::vector<otl::PointXYZI> cluster;
  for (std::size_t k = 0; k < frame.clusters.count(); ++k) {
    cluster.clear();
    for (std::uint32_t i = frame.clusters.offsets[k]; i < frame.clusters.offsets[k + 1]; ++i) {
      cluster.push_back(frame.points[frame.clusters.indices[i]]);
    }
    if (cluster.size() < 5) continue;
    s += static_cast<float>(test::oracle_features(cluster, convention)[kIndexCovariance]);
  }
  return s;
}

void bench_frame(const Frame& frame, const otl::bench::Options& options) {
  std::printf("%s: %zu points to cluster, %zu clusters, %zu clustered points\n", frame.name.c_str(),
              frame.points.size(), frame.clusters.count(), frame.clustered_points);
  std::vector<float> rows(frame.clusters.count() * kFeatureCount);
  std::vector<otl::Status> status(frame.clusters.count());
  const otl::PointView view(frame.points.data(), frame.points.size());
  const otl::Span<const std::uint32_t> indices(frame.clusters.indices.data(), frame.clusters.indices.size());
  const otl::Span<const std::uint32_t> offsets(frame.clusters.offsets.data(), frame.clusters.offsets.size());

  const auto floor_time = otl::bench::time_runs(options.repeat, [&] { g_sink = sum_pass(frame); });
  otl::bench::report("  one pass over clustered points (baseline)", floor_time);
  for (Convention convention : {Convention::paper, Convention::reference}) {
    FeatureConfig config;
    config.convention = convention;
    const int oracle_repeat = options.smoke ? 1 : std::max(5, options.repeat / 4);  // slow: fewer runs
    const auto oracle_time = otl::bench::time_runs(oracle_repeat, [&] { g_sink = oracle_pass(frame, convention); });
    const auto batch_time = otl::bench::time_runs(options.repeat, [&] {
      extract_batch(config, view, indices, offsets, otl::Vec3f::Zero(), otl::Span<float>(rows.data(), rows.size()),
                    otl::Span<otl::Status>(status.data(), status.size()));
      g_sink = rows[0];
    });
    const std::string name = std::string("  ") + to_string(convention);
    otl::bench::report(name + ": double Eigen oracle (baseline)", oracle_time);
    otl::bench::report(name + ": extract_batch, whole frame", batch_time, &oracle_time);
    otl::bench::report(name + ": extract_batch vs one pass", batch_time, &floor_time);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const otl::bench::Options options = otl::bench::parse_options(argc, argv);
  const std::string dir = test::data_dir();
  if (dir.empty()) {
    std::printf("SKIP: KITTI sample not found (set OTL_DATA_DIR)\n");
    return 0;
  }
  const auto paths = test::frame_paths(dir);
  for (std::size_t f : {std::size_t{0}, std::size_t{15}, std::size_t{30}}) {
    const std::string name = paths[f].substr(dir.size() + 1);
    const std::vector<otl::PointXYZI> scan = test::read_velodyne(paths[f]);
    test::Segmented pipeline;
    test::Segmented cli_default;
    if (!test::segment_paper(scan, pipeline) || !test::segment_cli_default(scan, cli_default)) {
      std::printf("%s: segmentation failed\n", name.c_str());
      return 1;
    }
    Frame frames[3];
    frames[0] = Frame{name + " [pipeline: paper preprocessing + segmentor]", pipeline.points, pipeline.clusters, 0};
    frames[1] = Frame{name + " [otl cluster defaults: crop, no voxel grid]", cli_default.points, cli_default.clusters, 0};
    frames[2].name = name + " [test grouping: voxel + 0.5 m flood fill]";
    frames[2].points = test::crop_and_voxelize(scan);
    frames[2].clusters = test::group_cells(frames[2].points);
    for (Frame& frame : frames) {
      frame.clustered_points = frame.clusters.indices.size();
      bench_frame(frame, options);
      if (options.smoke) break;
    }
    if (options.smoke) break;
  }
  return 0;
}

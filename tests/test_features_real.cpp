// The real shared KITTI frames: every cluster of every frame, both conventions, has only
// finite values and agrees with the double oracle.  Clusters come from the TEST-ONLY
// grouping in test_features_frames.hpp (not the otl segmentor).  SKIPs without the data.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "test_features_frames.hpp"
#include "test_features_support.hpp"

using namespace otl::features;
using otl::Status;

namespace {

struct FrameRun {
  std::vector<otl::PointXYZI> points;
  test::Clusters clusters;
  std::vector<float> rows;
  std::vector<Status> status;
  BatchSummary summary;
};

FrameRun describe_frame(const std::string& path, Convention convention) {
  FrameRun run;
  run.points = test::crop_and_voxelize(test::read_velodyne(path));
  run.clusters = test::group_cells(run.points);
  run.rows.assign(run.clusters.count() * kFeatureCount, 0.0F);
  run.status.assign(run.clusters.count(), Status::ok);
  FeatureConfig config;
  config.convention = convention;
  run.summary = extract_batch(
      config, otl::PointView(run.points.data(), run.points.size()),
      otl::Span<const std::uint32_t>(run.clusters.indices.data(), run.clusters.indices.size()),
      otl::Span<const std::uint32_t>(run.clusters.offsets.data(), run.clusters.offsets.size()), otl::Vec3f::Zero(),
      otl::Span<float>(run.rows.data(), run.rows.size()), otl::Span<Status>(run.status.data(), run.status.size()));
  return run;
}

std::vector<otl::PointXYZI> cluster_points(const FrameRun& run, std::size_t k) {
  std::vector<otl::PointXYZI> out;
  for (std::uint32_t i = run.clusters.offsets[k]; i < run.clusters.offsets[k + 1]; ++i) {
    out.push_back(run.points[run.clusters.indices[i]]);
  }
  return out;
}

double block_scale(const test::Oracle& o, std::size_t first, std::size_t count) {
  double scale = 0.0;
  for (std::size_t i = first; i < first + count; ++i) scale = std::max(scale, std::fabs(o[i]));
  return scale;
}

/// One described cluster against the oracle; returns the number of values compared.
int check_against_oracle(const std::vector<otl::PointXYZI>& cluster, const float* f, Convention convention) {
  const test::Oracle o = test::oracle_features(cluster, convention);
  const test::SlicesD slices = test::slices_d(cluster);
  int compared = 0;
  const auto expect = [&](std::size_t i, double tolerance) {
    INFO(kFeatureNames[i] << ": " << f[i] << " vs oracle " << o[i] << " (N = " << cluster.size() << ")");
    CHECK(std::fabs(double{f[i]} - o[i]) <= tolerance);
    ++compared;
  };
  expect(kIndexNumPoints, 0.0);
  expect(kIndexMinRange, 1e-5 * o[kIndexMinRange]);
  for (std::size_t block : {kIndexCovariance, kIndexInertia}) {
    const double scale = block_scale(o, block, kSymmetricValues);
    for (std::size_t i = block; i < block + kSymmetricValues; ++i) expect(i, 1e-4 * scale + 1e-6);
  }
  const double extent_scale = block_scale(o, kIndexSlices, 2 * kSliceCount);
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    if (!slices.well_conditioned[k]) continue;  // axes not a function of the points
    expect(kIndexSlices + 2 * k, 1e-3 * extent_scale + 1e-4);
    expect(kIndexSlices + 2 * k + 1, 1e-3 * extent_scale + 1e-4);
  }
  for (std::size_t b = 0; b < kHistogramBins; ++b) expect(kIndexHistogram + b, 1e-6);
  expect(kIndexIntensityStd, 1e-4 * o[kIndexIntensityStd] + 1e-6);
  expect(kIndexIntensityMean, 1e-5 * o[kIndexIntensityMean] + 1e-6);
  return compared;
}

/// The data directory, or "" after a WARN saying the test is skipped.
std::string data_dir_or_warn() {
  const std::string dir = test::data_dir();
  if (dir.empty()) WARN("SKIP: KITTI sample not found (set OTL_DATA_DIR)");
  return dir;
}

}  // namespace

TEST_CASE("real frames: every value of every cluster is finite, in both conventions") {
  const std::string dir = data_dir_or_warn();
  if (dir.empty()) return;
  std::size_t described = 0;
  for (const std::string& path : test::frame_paths(dir)) {
    for (Convention convention : {Convention::paper, Convention::reference}) {
      const FrameRun run = describe_frame(path, convention);
      INFO(path << " (" << to_string(convention) << "): " << run.points.size() << " points, "
                << run.clusters.count() << " clusters");
      REQUIRE(run.points.size() > 1000);
      CHECK(run.summary.status == Status::ok);
      CHECK(run.summary.rejected == 0);
      CHECK(run.summary.described + run.summary.too_few_points == run.clusters.count());
      CHECK(run.summary.described >= 20);
      std::size_t non_finite = 0;
      for (std::size_t k = 0; k < run.clusters.count(); ++k) {
        if (run.status[k] != Status::ok) continue;
        for (std::size_t i = 0; i < kFeatureCount; ++i) non_finite += std::isfinite(run.rows[k * kFeatureCount + i]) ? 0U : 1U;
      }
      CHECK(non_finite == 0);
      described += run.summary.described;
    }
  }
  CHECK(described > 1000);
}

TEST_CASE("real frames: descriptors agree with the double oracle") {
  const std::string dir = data_dir_or_warn();
  if (dir.empty()) return;
  const auto paths = test::frame_paths(dir);
  int compared = 0;
  for (const std::string& path : {paths[0], paths[30], paths.back()}) {
    for (Convention convention : {Convention::paper, Convention::reference}) {
      const FrameRun run = describe_frame(path, convention);
      for (std::size_t k = 0; k < run.clusters.count(); ++k) {
        if (run.status[k] != Status::ok) continue;
        INFO(path << " cluster " << k << " (" << to_string(convention) << ")");
        compared += check_against_oracle(cluster_points(run, k), &run.rows[k * kFeatureCount], convention);
      }
    }
  }
  CHECK(compared > 10000);
}

TEST_CASE("real frames: the same frame twice gives the same bits") {
  const std::string dir = data_dir_or_warn();
  if (dir.empty()) return;
  const std::string path = test::frame_paths(dir)[5];
  for (Convention convention : {Convention::paper, Convention::reference}) {
    const FrameRun first = describe_frame(path, convention);
    const FrameRun second = describe_frame(path, convention);
    CHECK(first.rows == second.rows);
  }
}

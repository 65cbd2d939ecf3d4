// Zero allocations on the per-frame path: extract() and extract_batch() over every
// cluster of a real frame (or synthetic clusters without the data), both conventions.
#include <catch2/catch.hpp>

#include <vector>

#include "otl/core/random.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_features_frames.hpp"
#include "test_features_support.hpp"

using namespace otl::features;
using otl::Status;

namespace {

/// The real frame's clusters when the data is there, else 50 random blobs.
void frame_and_clusters(std::vector<otl::PointXYZI>& points, test::Clusters& clusters) {
  const std::string dir = test::data_dir();
  if (!dir.empty()) {
    points = test::crop_and_voxelize(test::read_velodyne(test::frame_paths(dir)[0]));
    clusters = test::group_cells(points);
    return;
  }
  otl::Pcg32 rng(5U);
  for (int c = 0; c < 50; ++c) {
    const float cx = 40.0F * rng.uniform_float() - 20.0F;
    for (int i = 0; i < 40; ++i) {
      points.push_back({cx + rng.uniform_float(), rng.uniform_float(), rng.uniform_float(), rng.uniform_float()});
      clusters.indices.push_back(static_cast<std::uint32_t>(points.size() - 1));
    }
    clusters.offsets.push_back(static_cast<std::uint32_t>(clusters.indices.size()));
  }
}

}  // namespace

TEST_CASE("alloc: describing a whole frame allocates nothing, in both conventions") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  std::vector<otl::PointXYZI> points;
  test::Clusters clusters;
  frame_and_clusters(points, clusters);
  std::vector<float> rows(clusters.count() * kFeatureCount);
  std::vector<Status> status(clusters.count());
  const otl::PointView view(points.data(), points.size());
  const otl::Span<const std::uint32_t> indices(clusters.indices.data(), clusters.indices.size());
  const otl::Span<const std::uint32_t> offsets(clusters.offsets.data(), clusters.offsets.size());
  for (Convention convention : {Convention::paper, Convention::reference}) {
    FeatureConfig config;
    config.convention = convention;
    otl::test::AllocRegion region;
    const BatchSummary summary = extract_batch(config, view, indices, offsets, otl::Vec3f::Zero(),
                                               otl::Span<float>(rows.data(), rows.size()),
                                               otl::Span<Status>(status.data(), status.size()));
    Status single = Status::ok;
    for (std::size_t k = 0; k < clusters.count(); ++k) {
      single = extract(config, view, indices.subspan(clusters.offsets[k], clusters.offsets[k + 1] - clusters.offsets[k]),
                       otl::Vec3f::Zero(), otl::Span<float>(rows.data() + k * kFeatureCount, kFeatureCount));
    }
    const std::size_t allocations = region.allocations();  // before any Catch2 macro
    CHECK(allocations == 0);
    CHECK(summary.described > 0);
    CHECK((single == Status::ok || single == Status::empty_input));
  }
}

// The real shared KITTI frames through the real chain: otl::cluster's paper preprocessing
// and segmentor, then the descriptor of every cluster, both conventions.  SKIPs without data.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "test_features_pipeline.hpp"
#include "test_features_support.hpp"

using namespace otl::features;
using otl::Status;

TEST_CASE("segmentor frames: every cluster of the otl segmentor is described, all values finite") {
  const std::string dir = test::data_dir();
  if (dir.empty()) {
    WARN("SKIP: KITTI sample not found (set OTL_DATA_DIR)");
    return;
  }
  std::size_t described = 0;
  for (const std::string& path : test::frame_paths(dir)) {
    test::Segmented s;
    REQUIRE(test::segment_paper(test::read_velodyne(path), s));
    for (Convention convention : {Convention::paper, Convention::reference}) {
      FeatureConfig config;
      config.convention = convention;
      std::vector<float> rows(s.clusters.count() * kFeatureCount);
      std::vector<Status> status(s.clusters.count());
      const BatchSummary summary = extract_batch(
          config, otl::PointView(s.points.data(), s.points.size()),
          otl::Span<const std::uint32_t>(s.clusters.indices.data(), s.clusters.indices.size()),
          otl::Span<const std::uint32_t>(s.clusters.offsets.data(), s.clusters.offsets.size()), otl::Vec3f::Zero(),
          otl::Span<float>(rows.data(), rows.size()), otl::Span<Status>(status.data(), status.size()));
      INFO(path << " (" << to_string(convention) << "): " << s.clusters.count() << " clusters");
      CHECK(summary.status == Status::ok);
      CHECK(summary.described == s.clusters.count());  // the segmentor keeps >= 20 points
      std::size_t non_finite = 0;
      for (float v : rows) non_finite += std::isfinite(v) ? 0U : 1U;
      CHECK(non_finite == 0);
      described += summary.described;
    }
  }
  CHECK(described > 100);
}

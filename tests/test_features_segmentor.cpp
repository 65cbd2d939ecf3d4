// The real shared KITTI frames through the real chain: otl::cluster's paper preprocessing
// and segmentor, then the descriptor of every cluster, both conventions.  SKIPs without data.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "test_features_frames.hpp"
#include "test_features_support.hpp"

using namespace otl::features;
using otl::Status;

namespace {

/// The paper's preprocessing and clustering of one frame, as CSR clusters.
struct Segmented {
  std::vector<otl::PointXYZI> points;
  test::Clusters clusters;
};

Segmented segment(const std::vector<otl::PointXYZI>& frame) {
  const otl::cluster::PreprocessConfig pre_config = otl::cluster::PreprocessConfig::paper();
  const otl::cluster::ClusterConfig cluster_config;
  std::vector<unsigned char> buffer(otl::cluster::Preprocessor::required_bytes(pre_config) +
                                    otl::Arena::bytes_for<otl::PointXYZI>(pre_config.max_input_points) +
                                    otl::cluster::Clusterer::required_bytes(cluster_config) +
                                    otl::cluster::ClusterSet::required_bytes(cluster_config.max_clusters,
                                                                              cluster_config.max_input_points));
  otl::Arena arena(buffer.data(), buffer.size());
  otl::cluster::Preprocessor preprocessor;
  otl::BoundedVector<otl::PointXYZI> prepared;
  otl::cluster::Clusterer clusterer;
  otl::cluster::ClusterSet set;
  REQUIRE(preprocessor.init(pre_config, arena) == Status::ok);
  REQUIRE(prepared.init(arena, pre_config.max_input_points) == Status::ok);
  REQUIRE(clusterer.init(cluster_config, arena) == Status::ok);
  REQUIRE(set.init(arena, cluster_config.max_clusters, cluster_config.max_input_points) == Status::ok);
  std::vector<std::uint32_t> origin(frame.size());
  preprocessor.run(otl::PointView(frame.data(), frame.size()), prepared,
                   otl::Span<std::uint32_t>(origin.data(), origin.size()));
  Segmented out;
  out.points.assign(prepared.begin(), prepared.end());
  clusterer.cluster(otl::PointView(out.points.data(), out.points.size()), set);
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (std::uint32_t i : set.indices(set[k])) out.clusters.indices.push_back(i);
    out.clusters.offsets.push_back(static_cast<std::uint32_t>(out.clusters.indices.size()));
  }
  return out;
}

}  // namespace

TEST_CASE("segmentor frames: every cluster of the otl segmentor is described, all values finite") {
  const std::string dir = test::data_dir();
  if (dir.empty()) {
    WARN("SKIP: KITTI sample not found (set OTL_DATA_DIR)");
    return;
  }
  std::size_t described = 0;
  for (const std::string& path : test::frame_paths(dir)) {
    const Segmented s = segment(test::read_velodyne(path));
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

#pragma once
// TEST-ONLY: the clusters the otl pipeline gives for one velodyne frame, as CSR clusters for
// extract_batch (used by the segmentor test and the features bench):
//   - segment_paper: otl::cluster's paper preprocessing (2-100 m crop, 0.1 m voxel means,
//     height clip, RANSAC ground removal) and the segmentor with its paper defaults;
//   - segment_cli_default: what `otl cluster FRAME.bin` clusters without flags (the crop:
//     finite, z >= -1.5 m, horizontal range <= 50 m, no voxel grid; 10..25000 points).

#include <utility>
#include <vector>

#include "otl/cluster/clusterer.hpp"
#include "otl/cluster/preprocess.hpp"
#include "test_features_frames.hpp"

namespace otl::features::test {

struct Segmented {
  std::vector<PointXYZI> points;  ///< the points handed to the clusterer
  Clusters clusters;
};

/// Clusters `points` with `config` into out.clusters (out.points = points); false on a failure.
inline bool cluster_points(std::vector<PointXYZI> points, const cluster::ClusterConfig& config, Segmented& out) {
  std::vector<unsigned char> buffer(cluster::Clusterer::required_bytes(config) +
                                    cluster::ClusterSet::required_bytes(config.max_clusters, config.max_input_points));
  Arena arena(buffer.data(), buffer.size());
  cluster::Clusterer clusterer;
  cluster::ClusterSet set;
  if (clusterer.init(config, arena) != Status::ok) return false;
  if (set.init(arena, config.max_clusters, config.max_input_points) != Status::ok) return false;
  out.points = std::move(points);
  out.clusters = Clusters{};
  // The status reports drops and caps; the kept clusters are what the pipeline describes.
  static_cast<void>(clusterer.cluster(PointView(out.points.data(), out.points.size()), set));
  for (std::size_t k = 0; k < set.size(); ++k) {
    for (std::uint32_t i : set.indices(set[k])) out.clusters.indices.push_back(i);
    out.clusters.offsets.push_back(static_cast<std::uint32_t>(out.clusters.indices.size()));
  }
  return true;
}

inline bool segment_paper(const std::vector<PointXYZI>& frame, Segmented& out) {
  const cluster::PreprocessConfig config = cluster::PreprocessConfig::paper();
  std::vector<unsigned char> buffer(cluster::Preprocessor::required_bytes(config) +
                                    Arena::bytes_for<PointXYZI>(config.max_input_points));
  Arena arena(buffer.data(), buffer.size());
  cluster::Preprocessor preprocessor;
  BoundedVector<PointXYZI> prepared;
  if (preprocessor.init(config, arena) != Status::ok) return false;
  if (prepared.init(arena, config.max_input_points) != Status::ok) return false;
  std::vector<std::uint32_t> origin(frame.size());
  preprocessor.run(PointView(frame.data(), frame.size()), prepared, Span<std::uint32_t>(origin.data(), origin.size()));
  return cluster_points(std::vector<PointXYZI>(prepared.begin(), prepared.end()), cluster::ClusterConfig{}, out);
}

inline bool segment_cli_default(const std::vector<PointXYZI>& frame, Segmented& out) {
  std::vector<PointXYZI> cropped;
  for (const PointXYZI& p : frame) {
    if (is_finite(p) && p.z >= -1.5F && !(p.x * p.x + p.y * p.y > 50.0F * 50.0F)) cropped.push_back(p);
  }
  cluster::ClusterConfig config;
  config.min_points = 10;
  config.max_points = 25000;
  return cluster_points(std::move(cropped), config, out);
}

}  // namespace otl::features::test

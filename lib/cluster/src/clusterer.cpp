#include "otl/cluster/clusterer.hpp"

namespace otl::cluster {

std::size_t Clusterer::required_bytes(const ClusterConfig& config) noexcept {
  Clusterer probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status Clusterer::init(const ClusterConfig& config, Arena& arena) noexcept {
  method_ = config.method;
  return method_ == Method::kdtree ? kdtree_.init(config, arena) : grid_.init(config, arena);
}

bool Clusterer::initialized() const noexcept {
  return method_ == Method::kdtree ? kdtree_.initialized() : grid_.initialized();
}

Status Clusterer::cluster(PointView points, ClusterSet& out) noexcept {
  return method_ == Method::kdtree ? kdtree_.cluster(points, out) : grid_.cluster(points, out);
}

}  // namespace otl::cluster

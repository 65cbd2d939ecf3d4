#include "otl/cluster/cluster_set.hpp"

namespace otl::cluster {

std::size_t ClusterSet::required_bytes(std::size_t max_clusters, std::size_t max_indices) noexcept {
  ClusterSet probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, max_clusters, max_indices); });
}

Status ClusterSet::init(Arena& arena, std::size_t max_clusters, std::size_t max_indices) noexcept {
  initialized_ = false;
  status_ = Status::not_initialized;
  if (max_clusters == 0 || max_indices == 0 || max_indices > 0xFFFFFFFFU) return Status::invalid_argument;
  if (clusters_.init(arena, max_clusters) != Status::ok || indices_.init(arena, max_indices) != Status::ok) {
    return Status::capacity_exceeded;
  }
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  clear();
  initialized_ = true;
  return Status::ok;
}

Span<const std::uint32_t> ClusterSet::indices(const Cluster& c) const noexcept {
  return indices_.span().subspan(c.first, c.count);
}

void ClusterSet::clear() noexcept {
  clusters_.clear();
  indices_.clear();
  stats_ = ClusterStats{};
  status_ = Status::ok;
}

}  // namespace otl::cluster

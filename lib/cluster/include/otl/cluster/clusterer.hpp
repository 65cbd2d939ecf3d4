#pragma once
// Clusterer: the method chosen in ClusterConfig::method behind one interface.

#include <cstddef>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/cluster/grid_clusterer.hpp"
#include "otl/cluster/kdtree_clusterer.hpp"

namespace otl::cluster {

class Clusterer {
 public:
  static std::size_t required_bytes(const ClusterConfig& config) noexcept;
  Status init(const ClusterConfig& config, Arena& arena) noexcept;
  bool initialized() const noexcept;
  /// See GridClusterer::cluster() (and KdTreeClusterer::cluster() for the KD-tree method).
  Status cluster(PointView points, ClusterSet& out) noexcept;
  Method method() const noexcept { return method_; }

 private:
  GridClusterer grid_;
  KdTreeClusterer kdtree_;
  Method method_ = Method::grid;
};

}  // namespace otl::cluster

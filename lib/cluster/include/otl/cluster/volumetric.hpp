#pragma once
// Volumetric filter (paper §IV-B.1, docs/design/cluster.md): keeps clusters whose oriented box
// length and width lie in [min_side, max_side] and whose height lies in
// [min_height, max_height] (bounds inclusive).

#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"

namespace otl::cluster {

/// True when c's box passes config.
bool passes_volumetric(const VolumetricConfig& config, const Cluster& c) noexcept;

/// Removes the clusters that fail config from set, keeping the order of the others and
/// their indices; adds the count to set.stats().volumetric_dropped and returns it.
std::uint32_t apply_volumetric_filter(const VolumetricConfig& config, ClusterSet& set) noexcept;

}  // namespace otl::cluster

#include "otl/cluster/volumetric.hpp"

namespace otl::cluster {
namespace {

bool in_bounds(float v, float lo, float hi) noexcept { return v >= lo && v <= hi; }

}  // namespace

bool passes_volumetric(const VolumetricConfig& config, const Cluster& c) noexcept {
  return in_bounds(c.box.size.x(), config.min_side_m, config.max_side_m) &&
         in_bounds(c.box.size.y(), config.min_side_m, config.max_side_m) &&
         in_bounds(c.height_m, config.min_height_m, config.max_height_m);
}

std::uint32_t apply_volumetric_filter(const VolumetricConfig& config, ClusterSet& set) noexcept {
  VectorRef<Cluster>& clusters = set.mutable_clusters();
  VectorRef<std::uint32_t>& indices = set.mutable_indices();
  std::size_t kept = 0;
  std::uint32_t write = 0;
  std::uint32_t points = 0;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    Cluster c = clusters[k];
    if (!passes_volumetric(config, c)) continue;
    // Compaction moves indices only towards the front, so a forward copy is safe.
    for (std::uint32_t j = 0; j < c.count; ++j) indices[write + j] = indices[c.first + j];
    c.first = write;
    write += c.count;
    points += c.count;
    clusters[kept++] = c;
  }
  const auto dropped = static_cast<std::uint32_t>(clusters.size() - kept);
  clusters.resize(kept);
  indices.resize(write);
  set.mutable_stats().volumetric_dropped += dropped;
  set.mutable_stats().clustered_points = points;
  return dropped;
}

}  // namespace otl::cluster

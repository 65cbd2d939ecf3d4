#pragma once
// ClusterSet: the caller-owned output of a clusterer.  Its storage (cluster records and
// point indices) is taken from an Arena at init(); a frame only fills it.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster {

/// One cluster.  Its points are ClusterSet::indices(cluster): indices into the clustered
/// input view, ascending.
struct Cluster {
  std::uint32_t first = 0;  ///< offset of its first index in ClusterSet's index storage
  std::uint32_t count = 0;  ///< number of points
  Vec3f centroid = Vec3f::Zero();  ///< mean of x, y, z (m)
  Vec3f min = Vec3f::Zero();       ///< axis-aligned box (m)
  Vec3f max = Vec3f::Zero();
  /// Minimum-area x-y rectangle of the points (length >= width along yaw), z axis-aligned:
  /// center.z = (min.z + max.z) / 2, size.z = height.
  Box3 box;
  float height_m = 0.0F;  ///< max.z - min.z
};

/// What a clustering call did with its input; every dropped point is counted once.
struct ClusterStats {
  std::uint32_t input_points = 0;        ///< size of the input view
  std::uint32_t over_capacity_points = 0;  ///< beyond max_input_points: not looked at
  std::uint32_t non_finite_points = 0;   ///< x, y or z NaN or infinite: not clustered
  std::uint32_t out_of_range_points = 0; ///< |x|, |y| or |z| > max_abs_coordinate_m: not clustered
  std::uint32_t components = 0;          ///< connected components found (all rings)
  std::uint32_t small_clusters = 0;      ///< components below min_points, dropped
  std::uint32_t small_cluster_points = 0;
  std::uint32_t large_clusters = 0;      ///< components above max_points, dropped
  std::uint32_t large_cluster_points = 0;
  std::uint32_t capacity_clusters = 0;   ///< kept components that did not fit max_clusters / the output
  std::uint32_t capacity_cluster_points = 0;
  std::uint32_t merges = 0;              ///< ring pieces absorbed by the centroid merge
  std::uint32_t clustered_points = 0;    ///< points in the output clusters
  std::uint32_t volumetric_dropped = 0;  ///< clusters removed by apply_volumetric_filter()
};

class ClusterSet {
 public:
  /// Arena bytes init() takes for these capacities.
  static std::size_t required_bytes(std::size_t max_clusters, std::size_t max_indices) noexcept;

  /// max_clusters records and max_indices point indices (normally the clusterer's
  /// max_clusters and max_input_points); capacity_exceeded when the arena is too small.
  Status init(Arena& arena, std::size_t max_clusters, std::size_t max_indices) noexcept;
  bool initialized() const noexcept { return initialized_; }

  std::size_t size() const noexcept { return clusters_.size(); }
  bool empty() const noexcept { return clusters_.empty(); }
  const Cluster& operator[](std::size_t i) const noexcept { return clusters_[i]; }
  Span<const Cluster> clusters() const noexcept { return clusters_.span(); }
  /// Indices (into the clustered view) of the points of c, ascending.
  Span<const std::uint32_t> indices(const Cluster& c) const noexcept;

  std::size_t cluster_capacity() const noexcept { return clusters_.capacity(); }
  std::size_t index_capacity() const noexcept { return indices_.capacity(); }

  const ClusterStats& stats() const noexcept { return stats_; }
  /// Status of the last call that filled this set (ok, capacity_exceeded, non_finite_input...).
  Status status() const noexcept { return status_; }

  /// Empties the set and its statistics (capacities stay).
  void clear() noexcept;

  // Writers used by the clusterers and filters of this module.
  VectorRef<Cluster>& mutable_clusters() noexcept { return clusters_; }
  VectorRef<std::uint32_t>& mutable_indices() noexcept { return indices_; }
  ClusterStats& mutable_stats() noexcept { return stats_; }
  void set_status(Status status) noexcept { status_ = status; }

 private:
  BoundedVector<Cluster> clusters_;
  BoundedVector<std::uint32_t> indices_;
  ClusterStats stats_;
  Status status_ = Status::not_initialized;
  bool initialized_ = false;
};

}  // namespace otl::cluster

#pragma once
// The part both clusterers share: from a per-point component label to the ClusterSet.
// Drops components outside [min_points, max_points], merges ring pieces by centroid
// distance, orders clusters by their smallest point index, writes ascending point indices
// and computes each cluster's geometry.  Internal to otl::cluster.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/cluster/detail/cluster_geometry.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster::detail {

constexpr std::uint32_t kNoLabel = 0xFFFFFFFFU;

/// Clears out, records the input size and the points beyond max_input_points; returns
/// how many leading points of the view are clustered.
std::uint32_t begin_frame(PointView points, const ClusterConfig& config, ClusterSet& out) noexcept;
/// True when p may be clustered (x, y, z finite and within max_abs_coordinate_m); counts
/// the reason in stats otherwise.  Inline: it runs once per point.
inline bool admit(const PointXYZI& p, const ClusterConfig& config, ClusterStats& stats) noexcept {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    ++stats.non_finite_points;
    return false;
  }
  const float limit = config.max_abs_coordinate_m;
  if (!(std::fabs(p.x) <= limit && std::fabs(p.y) <= limit && std::fabs(p.z) <= limit)) {
    ++stats.out_of_range_points;
    return false;
  }
  return true;
}
/// The status a clustering call reports: the most severe (otl::severity) of non_finite_input,
/// out_of_bounds (coordinates beyond max_abs_coordinate_m), capacity_exceeded, empty_input
/// (no points at all) and what assembling said.  Clusters of the valid points are produced
/// in every case.
Status frame_status(const ClusterStats& stats, Status assembled) noexcept;
/// Ring of p (0 .. kRingCount-1) by sqrt(x*x + y*y) against config.ring_limits_m; 0
/// when rings are off.
inline std::uint32_t ring_of(const PointXYZI& p, const ClusterConfig& config) noexcept {
  if (!config.use_rings) return 0;
  const float range = std::sqrt(p.x * p.x + p.y * p.y);
  std::uint32_t ring = 0;
  while (ring < kRingCount - 1 && !(range < config.ring_limits_m[ring])) ++ring;
  return ring;
}
/// Tolerance of a ring (config.tolerance_m when rings are off).
float ring_tolerance(const ClusterConfig& config, std::uint32_t ring) noexcept;
/// The exact neighbour predicate, float, no contraction (the TU is built with -ffp-contract=off).
inline bool are_neighbours(float xi, float yi, float xj, float yj, float tol_squared) noexcept {
  const float dx = xi - xj;
  const float dy = yi - yj;
  return dx * dx + dy * dy < tol_squared;
}

class Assembler {
 public:
  static std::size_t required_bytes(const ClusterConfig& config) noexcept;
  Status init(const ClusterConfig& config, Arena& arena) noexcept;

  /// labels[i] (i < n) is the component of point i, < label_count <= max_input_points, or
  /// kNoLabel.  Fills out (cleared first except for the stats the caller already set) and
  /// returns ok or capacity_exceeded.
  Status assemble(PointView points, const std::uint32_t* labels, std::uint32_t n, std::uint32_t label_count,
                  ClusterSet& out) noexcept;

 private:
  void classify_components(const std::uint32_t* labels, std::uint32_t n, std::uint32_t label_count,
                           ClusterStats& stats) noexcept;
  void piece_centroids(PointView points, const std::uint32_t* labels, std::uint32_t n) noexcept;
  void merge_pass(ClusterStats& stats) noexcept;
  std::uint32_t find_piece(std::uint32_t piece) noexcept;
  Status emit(PointView points, const std::uint32_t* labels, std::uint32_t n, ClusterSet& out) noexcept;

  ClusterConfig config_;
  // Per label (max_input_points): component size; its piece id or a drop marker, which
  // emit() turns into its output cluster or kNoOutput.
  std::uint32_t* label_size_ = nullptr;
  std::uint32_t* label_piece_ = nullptr;
  // The first point of each component, in ascending order (component_total_ of them).
  std::uint32_t* component_first_ = nullptr;
  std::uint32_t component_total_ = 0;
  // Per piece (max_clusters): union-find parent, point count, x-y centroid, output slot.
  std::uint32_t* piece_parent_ = nullptr;
  std::uint32_t* piece_count_ = nullptr;
  std::uint32_t* piece_first_ = nullptr;  // smallest point index
  float* piece_cx_ = nullptr;
  float* piece_cy_ = nullptr;
  float* group_sx_ = nullptr;  // merge-pass accumulators
  float* group_sy_ = nullptr;
  std::uint32_t* group_n_ = nullptr;
  std::uint32_t* piece_output_ = nullptr;
  std::uint32_t piece_total_ = 0;
  // Per output cluster (max_clusters): write cursor into the index storage.
  std::uint32_t* cursor_ = nullptr;
  // describe_cluster()'s working memory, for a cluster of up to max_input_points.
  GeometryScratch scratch_;
  bool initialized_ = false;
};

}  // namespace otl::cluster::detail

#pragma once
// KdTreeClusterer: the same clustering as GridClusterer (same partition, bit for bit) with
// nanoflann 1.4.3 radius searches and a breadth-first region growing, as PCL does, except
// that a point shown to have no unlabelled neighbour left is not searched around (see
// kdtree_index.cpp): degenerate clouds (identical points, a dense blob) stay near-linear
// instead of n² (docs/design/cluster.md, "KD-tree method").
//
// Host-side second method and cross-check, NOT allocation-free: building the nanoflann
// index uses the heap (bounded by the point count) on every call, because nanoflann 1.4.3
// cannot build into caller storage.  Everything else (region-growing queue, search
// results, labels) comes from the arena at init().
// nanoflann lives in one private translation unit built with exceptions; anything it
// throws is caught there and returned as a status (std::bad_alloc -> capacity_exceeded,
// anything else -> numerical_failure).  Non-finite points never reach nanoflann (it
// recurses without bound on NaN).  Absent when OTL_ENABLE_KDTREE is OFF (bare metal):
// kdtree_available() is false and init() returns invalid_config.

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/cluster/detail/assembler.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster {

namespace detail {
/// Region-growing buffers of the KD-tree method, caller-owned (from the arena at init).
struct KdTreeScratch {
  std::uint32_t* queue = nullptr;   ///< breadth-first queue of one component
  std::uint32_t* found = nullptr;   ///< exact neighbours of one query point (or cover candidates)
  std::uint8_t* covered = nullptr;  ///< per point: 1 when its own search would label nothing
};
}  // namespace detail

class KdTreeClusterer {
 public:
  static std::size_t required_bytes(const ClusterConfig& config) noexcept;
  Status init(const ClusterConfig& config, Arena& arena) noexcept;
  bool initialized() const noexcept { return initialized_; }
  const ClusterConfig& config() const noexcept { return config_; }

  /// Same contract as GridClusterer::cluster(), plus capacity_exceeded / numerical_failure
  /// (and an empty set) when nanoflann fails.
  Status cluster(PointView points, ClusterSet& out) noexcept;
  /// Points the radius searches of the last cluster() call reported, all rings: its work,
  /// which the cover rule keeps near-linear in the admitted points on degenerate clouds.
  std::uint64_t last_reported_points() const noexcept { return reported_points_; }

 private:
  ClusterConfig config_;
  detail::Assembler assembler_;
  std::uint32_t* labels_ = nullptr;      // per input point
  std::uint32_t* ring_order_ = nullptr;  // admitted points grouped by ring
  std::uint32_t* local_label_ = nullptr; // per entry of ring_order_
  float* xy_ = nullptr;                  // per entry of ring_order_
  detail::KdTreeScratch scratch_;        // region growing, max_input_points each
  std::uint64_t reported_points_ = 0;
  bool initialized_ = false;
};

namespace detail {
/// Connected components of the count points xy[2k], xy[2k+1] under the neighbour
/// predicate; component[k] = smallest k of its component.  scratch holds count entries
/// in each buffer.  Adds the number of points its searches reported to `reported`.
/// Defined in the nanoflann TU.
Status kdtree_components(const float* xy, std::uint32_t count, float tolerance, const KdTreeScratch& scratch,
                         std::uint32_t* component, std::uint64_t& reported) noexcept;
}  // namespace detail

}  // namespace otl::cluster

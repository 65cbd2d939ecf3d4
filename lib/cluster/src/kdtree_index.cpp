// The only translation unit that sees nanoflann (1.4.3).  Built with -fexceptions (and
// RTTI): nanoflann throws, and its index build allocates (1.4.3 cannot build into caller
// storage); everything is caught here and becomes a status.  The region-growing buffers
// are the caller's, taken at init().  The caller passes finite points only (nanoflann
// recurses without bound on NaN).

#include <cstdint>
#include <exception>
#include <new>

#include <nanoflann.hpp>

#include "otl/cluster/detail/assembler.hpp"
#include "otl/cluster/kdtree_clusterer.hpp"

namespace otl::cluster {

bool kdtree_available() noexcept { return true; }

namespace detail {
namespace {

struct XyCloud {
  const float* xy = nullptr;
  std::size_t count = 0;
  std::size_t kdtree_get_point_count() const { return count; }
  float kdtree_get_pt(std::uint32_t idx, std::size_t dim) const { return xy[2 * static_cast<std::size_t>(idx) + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, XyCloud, float, std::uint32_t>,
                                                 XyCloud, 2, std::uint32_t>;

/// Result set that applies the exact predicate itself.  The search radius handed to
/// nanoflann is slightly larger than tol^2 so that rounding in its bounding-box pruning can
/// never drop a true neighbour; the final decision is are_neighbours().
class ExactNeighbours {
 public:
  /// found has room for every point of the cloud: one search reports a point at most once.
  ExactNeighbours(const float* xy, float qx, float qy, float tol_squared, std::uint32_t* found)
      : xy_(xy), qx_(qx), qy_(qy), tol_squared_(tol_squared), search_radius_(tol_squared * 1.001F), found_(found) {}
  bool full() const { return true; }
  float worstDist() const { return search_radius_; }
  std::size_t size() const { return size_; }
  bool addPoint(float /*dist*/, std::uint32_t index) {
    if (are_neighbours(qx_, qy_, xy_[2 * static_cast<std::size_t>(index)], xy_[2 * static_cast<std::size_t>(index) + 1],
                       tol_squared_)) {
      found_[size_++] = index;
    }
    return true;
  }

 private:
  const float* xy_;
  float qx_, qy_, tol_squared_, search_radius_;
  std::uint32_t* found_;
  std::size_t size_ = 0;
};

/// Breadth-first region growing; a point enters the queue once (when it gets its
/// component), so queue and found never hold more than count entries.
void grow_regions(const Tree& tree, const float* xy, std::uint32_t count, float tol_squared,
                  const KdTreeScratch& scratch, std::uint32_t* component) {
  const nanoflann::SearchParams params(32, 0.0F, false);
  for (std::uint32_t k = 0; k < count; ++k) component[k] = kNoLabel;
  for (std::uint32_t seed = 0; seed < count; ++seed) {
    if (component[seed] != kNoLabel) continue;
    component[seed] = seed;
    std::size_t queued = 0;
    scratch.queue[queued++] = seed;
    for (std::size_t head = 0; head < queued; ++head) {
      const std::uint32_t q = scratch.queue[head];
      const float query[2] = {xy[2 * static_cast<std::size_t>(q)], xy[2 * static_cast<std::size_t>(q) + 1]};
      ExactNeighbours result(xy, query[0], query[1], tol_squared, scratch.found);
      tree.findNeighbors(result, query, params);
      for (std::size_t f = 0; f < result.size(); ++f) {
        const std::uint32_t j = scratch.found[f];
        if (component[j] != kNoLabel) continue;
        component[j] = seed;
        scratch.queue[queued++] = j;
      }
    }
  }
}

}  // namespace

Status kdtree_components(const float* xy, std::uint32_t count, float tolerance, const KdTreeScratch& scratch,
                         std::uint32_t* component) noexcept {
  try {
    XyCloud cloud;
    cloud.xy = xy;
    cloud.count = count;
    const Tree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    grow_regions(tree, xy, count, tolerance * tolerance, scratch, component);
    return Status::ok;
  } catch (const std::bad_alloc&) {
    return Status::capacity_exceeded;
  } catch (...) {
    return Status::numerical_failure;
  }
}

}  // namespace detail
}  // namespace otl::cluster

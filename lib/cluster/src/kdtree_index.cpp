// The only translation unit that sees nanoflann (1.4.3).  Built with -fexceptions (and
// RTTI): nanoflann throws, and its index build allocates (1.4.3 cannot build into caller
// storage); everything is caught here and becomes a status.  The region-growing buffers
// are the caller's, taken at init().  The caller passes finite points only (nanoflann
// recurses without bound on NaN).

#include <cmath>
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

/// Radii handed to nanoflann are r²·1.001, so that rounding in its bounding-box pruning can
/// never drop a point nearer than r; the decisions are taken on the reported points.
constexpr float kPruneSlack = 1.001F;
/// A searched point q whose search reported at least this many points also runs the cover
/// search (below); sparse neighbourhoods never need it.
constexpr std::size_t kDenseReports = 32;
/// The cover search reaches tol·(1 + kCoverFraction) and covers points within
/// tol·kCoverFraction of q.
constexpr float kCoverFraction = 0.5F;
/// Relative slack of the cover rule's distance comparisons: a computed distance, and the
/// predicate's tol, are within 5e-7 of the exact values, 20 times inside it.
constexpr float kCoverSlack = 1e-5F;

float squared_distance(const float* xy, std::uint32_t a, float qx, float qy) noexcept {
  const float dx = xy[2 * static_cast<std::size_t>(a)] - qx;
  const float dy = xy[2 * static_cast<std::size_t>(a) + 1] - qy;
  return dx * dx + dy * dy;
}

/// Result set that applies the exact predicate itself.
class ExactNeighbours {
 public:
  /// found has room for every point of the cloud: one search reports a point at most once.
  ExactNeighbours(const float* xy, float qx, float qy, float tol_squared, std::uint32_t* found)
      : xy_(xy), qx_(qx), qy_(qy), tol_squared_(tol_squared), search_radius_(tol_squared * kPruneSlack), found_(found) {}
  bool full() const { return true; }
  float worstDist() const { return search_radius_; }
  std::size_t size() const { return size_; }
  std::size_t reported() const { return reported_; }
  bool addPoint(float /*dist*/, std::uint32_t index) {
    ++reported_;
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
  std::size_t reported_ = 0;
};

/// Result set of the cover search around a searched point q, radius tol·(1 + kCoverFraction):
/// the labelled, not yet covered points within tol·kCoverFraction of q (candidates), and the
/// squared distance of the nearest point that has no label yet.
class CoverCandidates {
 public:
  CoverCandidates(const float* xy, const std::uint32_t* component, const std::uint8_t* covered, float qx, float qy,
                  float cover_squared, float radius_squared, std::uint32_t* found)
      : xy_(xy), component_(component), covered_(covered), qx_(qx), qy_(qy), cover_squared_(cover_squared),
        search_radius_(radius_squared * kPruneSlack), found_(found) {}
  bool full() const { return true; }
  float worstDist() const { return search_radius_; }
  std::size_t size() const { return size_; }
  std::size_t reported() const { return reported_; }
  float nearest_unlabelled_squared() const { return nearest_unlabelled_; }
  bool addPoint(float /*dist*/, std::uint32_t index) {
    ++reported_;
    const float d = squared_distance(xy_, index, qx_, qy_);
    if (component_[index] == kNoLabel) {
      nearest_unlabelled_ = d < nearest_unlabelled_ ? d : nearest_unlabelled_;
    } else if (covered_[index] == 0U && d <= cover_squared_) {
      found_[size_++] = index;
    }
    return true;
  }

 private:
  const float* xy_;
  const std::uint32_t* component_;
  const std::uint8_t* covered_;
  float qx_, qy_, cover_squared_, search_radius_;
  std::uint32_t* found_;
  std::size_t size_ = 0;
  std::size_t reported_ = 0;
  float nearest_unlabelled_ = INFINITY;
};

/// Region growing from each unlabelled seed: search around a labelled point, label its
/// unlabelled neighbours, repeat until no labelled point is left to search.  A point is
/// pushed once (when it gets its component), so the stack and found never hold more than
/// count entries.  The stack takes the newest point first: the last points a search reports
/// are its farthest, so the labels spread to the component's edge early, which lets the
/// cover rule below skip most of a dense component.
///
/// Searching around every point costs Σ |reported|, n² in a blob where every search reports
/// every point.  So a point whose search would label nothing is not searched:
///   - a point with q's exact coordinates has exactly q's neighbours, all labelled by q's
///     search;
///   - after the search around a dense q, a cover search finds the nearest point u still
///     without a label; every labelled j with |q − j| + tol < |q − u| has all its neighbours
///     within |q − u| of q (triangle inequality), hence labelled, now and at any later time.
/// Such a j is marked covered and not searched.  Only which searches run changes, never
/// which points get labelled: the components are exact.
class RegionGrower {
 public:
  RegionGrower(const Tree& tree, const float* xy, std::uint32_t count, float tolerance, const KdTreeScratch& scratch,
               std::uint32_t* component)
      : tree_(tree), xy_(xy), count_(count), tolerance_(tolerance), tol_squared_(tolerance * tolerance),
        scratch_(scratch), component_(component) {}

  std::uint64_t run() {
    for (std::uint32_t k = 0; k < count_; ++k) {
      component_[k] = kNoLabel;
      scratch_.covered[k] = 0;
    }
    for (std::uint32_t seed = 0; seed < count_; ++seed) {
      if (component_[seed] == kNoLabel) grow(seed);
    }
    return reported_;
  }

 private:
  void grow(std::uint32_t seed) {
    component_[seed] = seed;
    std::size_t pending = 0;
    scratch_.queue[pending++] = seed;
    while (pending > 0) {
      const std::uint32_t q = scratch_.queue[--pending];
      if (scratch_.covered[q] != 0U) continue;
      const float query[2] = {xy_[2 * static_cast<std::size_t>(q)], xy_[2 * static_cast<std::size_t>(q) + 1]};
      ExactNeighbours result(xy_, query[0], query[1], tol_squared_, scratch_.found);
      tree_.findNeighbors(result, query, params_);
      reported_ += result.reported();
      for (std::size_t f = 0; f < result.size(); ++f) {
        const std::uint32_t j = scratch_.found[f];
        const bool duplicate =
            xy_[2 * static_cast<std::size_t>(j)] == query[0] && xy_[2 * static_cast<std::size_t>(j) + 1] == query[1];
        if (duplicate) scratch_.covered[j] = 1U;  // (+0 and -0 give the same predicate)
        if (component_[j] != kNoLabel) continue;
        component_[j] = seed;
        if (!duplicate) scratch_.queue[pending++] = j;
      }
      if (result.reported() >= kDenseReports) cover(query);
    }
  }

  /// The cover search around a searched point q (see the class comment).
  void cover(const float* query) {
    const float cover = tolerance_ * kCoverFraction;
    const float radius = tolerance_ + cover;  // every point nearer than this is reported
    CoverCandidates result(xy_, component_, scratch_.covered, query[0], query[1], cover * cover, radius * radius,
                           scratch_.found);
    tree_.findNeighbors(result, query, params_);
    reported_ += result.reported();
    const float nearest = std::sqrt(result.nearest_unlabelled_squared());
    const float bound = nearest < radius ? nearest : radius;
    // With the slack: a neighbour k of a marked j is strictly nearer to q than u, so labelled.
    const float reach = bound * (1.0F - kCoverSlack) - tolerance_ * (1.0F + kCoverSlack);
    if (!(reach > 0.0F)) return;
    const float limit = reach * reach / ((1.0F + kCoverSlack) * (1.0F + kCoverSlack));
    for (std::size_t f = 0; f < result.size(); ++f) {
      const std::uint32_t j = scratch_.found[f];
      if (squared_distance(xy_, j, query[0], query[1]) < limit) scratch_.covered[j] = 1U;
    }
  }

  const Tree& tree_;
  const float* xy_;
  std::uint32_t count_;
  float tolerance_;
  float tol_squared_;
  const KdTreeScratch& scratch_;
  std::uint32_t* component_;
  const nanoflann::SearchParams params_{32, 0.0F, false};
  std::uint64_t reported_ = 0;
};

}  // namespace

Status kdtree_components(const float* xy, std::uint32_t count, float tolerance, const KdTreeScratch& scratch,
                         std::uint32_t* component, std::uint64_t& reported) noexcept {
  try {
    XyCloud cloud;
    cloud.xy = xy;
    cloud.count = count;
    const Tree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    reported += RegionGrower(tree, xy, count, tolerance, scratch, component).run();
    return Status::ok;
  } catch (const std::bad_alloc&) {
    return Status::capacity_exceeded;
  } catch (...) {
    return Status::numerical_failure;
  }
}

}  // namespace detail
}  // namespace otl::cluster

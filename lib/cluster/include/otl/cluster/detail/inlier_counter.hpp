#pragma once
// Exact RANSAC scoring for the Preprocessor's ground plane: the number of points with
// |a x + b y + c z + d| < distance, evaluated as the float expression ((a*x + b*y) + c*z) + d
// (no contraction), the same bits as a point-by-point loop, but cheaper:
//  * the points are copied once per frame into x / y / z arrays (vectorisable scoring) in
//    blocks of kBlock consecutive points, each with its bounding box; scan order keeps a
//    block's points close together;
//  * per hypothesis, a block whose box lies entirely inside the inlier slab, by more than a
//    rounding margin, counts all its points; one entirely outside counts none; only blocks
//    that straddle the slab boundary are tested point by point;
//  * scoring stops once the hypothesis can no longer beat the best count so far.
// The margin bounds the float rounding of both the per-point expression and the box bound
// (see docs/design/cluster.md, "Preprocessing speed"), so the count is exact.
// Internal to otl::cluster.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"

namespace otl::cluster::detail {

class InlierCounter {
 public:
  static constexpr std::uint32_t kBlock = 32;

  static std::size_t required_bytes(std::size_t max_points) noexcept;
  Status init(Arena& arena, std::size_t max_points) noexcept;

  /// Copies points (at most max_points) and computes the block boxes.
  void prepare(const VectorRef<PointXYZI>& points) noexcept;

  /// The number of prepared points with |plane . (p, 1)| < distance when it exceeds
  /// to_beat; otherwise some value <= to_beat (the caller only keeps a strictly larger count).
  std::uint32_t count(const Vec4f& plane, float distance, std::uint32_t to_beat) const noexcept;

  /// Whether block b may hold an inlier (false: certainly none).
  bool block_may_hold_inliers(std::uint32_t b, const Vec4f& plane, float distance) const noexcept;
  std::uint32_t blocks() const noexcept { return blocks_; }

 private:
  struct Box {
    float min_x, min_y, min_z, max_x, max_y, max_z;
  };
  /// Bound of plane . (p, 1) over box b as [lo, hi], before the margin.
  void bound(const Box& box, const Vec4f& plane, float& lo, float& hi) const noexcept;
  float margin(const Vec4f& plane) const noexcept;
  std::uint32_t count_points(std::uint32_t begin, std::uint32_t end, const Vec4f& plane, float distance) const noexcept;

  float* x_ = nullptr;
  float* y_ = nullptr;
  float* z_ = nullptr;
  Box* boxes_ = nullptr;
  std::uint32_t size_ = 0;
  std::uint32_t blocks_ = 0;
  std::uint32_t max_points_ = 0;
  float max_abs_x_ = 0.0F, max_abs_y_ = 0.0F, max_abs_z_ = 0.0F;
};

}  // namespace otl::cluster::detail

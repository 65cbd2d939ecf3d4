#include "otl/cluster/detail/inlier_counter.hpp"

#include <cmath>

namespace otl::cluster::detail {
namespace {

float max_of(float a, float b) noexcept { return a > b ? a : b; }
float min_of(float a, float b) noexcept { return a < b ? a : b; }

/// Adds the range of c * v over v in [lo, hi] to [sum_lo, sum_hi].
void add_range(float c, float lo, float hi, float& sum_lo, float& sum_hi) noexcept {
  const float a = c * lo;
  const float b = c * hi;
  sum_lo += min_of(a, b);
  sum_hi += max_of(a, b);
}

}  // namespace

std::size_t InlierCounter::required_bytes(std::size_t max_points) noexcept {
  InlierCounter probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(arena, max_points); });
}

Status InlierCounter::init(Arena& arena, std::size_t max_points) noexcept {
  x_ = arena.allocate<float>(max_points);
  y_ = arena.allocate<float>(max_points);
  z_ = arena.allocate<float>(max_points);
  boxes_ = arena.allocate<Box>((max_points + kBlock - 1) / kBlock);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (x_ == nullptr || y_ == nullptr || z_ == nullptr || boxes_ == nullptr) return Status::capacity_exceeded;
  max_points_ = static_cast<std::uint32_t>(max_points);
  return Status::ok;
}

void InlierCounter::prepare(const VectorRef<PointXYZI>& points) noexcept {
  size_ = static_cast<std::uint32_t>(points.size() < max_points_ ? points.size() : max_points_);
  blocks_ = (size_ + kBlock - 1) / kBlock;
  float ax = 0.0F, ay = 0.0F, az = 0.0F;
  for (std::uint32_t b = 0; b < blocks_; ++b) {
    const std::uint32_t begin = b * kBlock;
    const std::uint32_t end = begin + kBlock < size_ ? begin + kBlock : size_;
    Box box{points[begin].x, points[begin].y, points[begin].z, points[begin].x, points[begin].y, points[begin].z};
    for (std::uint32_t k = begin; k < end; ++k) {
      const PointXYZI& p = points[k];
      x_[k] = p.x;
      y_[k] = p.y;
      z_[k] = p.z;
      box = Box{min_of(box.min_x, p.x), min_of(box.min_y, p.y), min_of(box.min_z, p.z),
                max_of(box.max_x, p.x), max_of(box.max_y, p.y), max_of(box.max_z, p.z)};
    }
    boxes_[b] = box;
    ax = max_of(ax, max_of(std::fabs(box.min_x), std::fabs(box.max_x)));
    ay = max_of(ay, max_of(std::fabs(box.min_y), std::fabs(box.max_y)));
    az = max_of(az, max_of(std::fabs(box.min_z), std::fabs(box.max_z)));
  }
  max_abs_x_ = ax;
  max_abs_y_ = ay;
  max_abs_z_ = az;
}

float InlierCounter::margin(const Vec4f& plane) const noexcept {
  // Both the per-point expression (four roundings) and the box bound (five) are within
  // 6 u S of the exact value, S = |a| X + |b| Y + |c| Z + |d| over the frame's largest
  // coordinates, u = 2^-24 (6e-8); 1e-6 S is more than twice their sum.  The absolute
  // term covers products that underflow.
  const float s = std::fabs(plane.x()) * max_abs_x_ + std::fabs(plane.y()) * max_abs_y_ +
                  std::fabs(plane.z()) * max_abs_z_ + std::fabs(plane.w());
  return 1.0e-6F * s + 1.0e-30F;
}

void InlierCounter::bound(const Box& box, const Vec4f& plane, float& lo, float& hi) const noexcept {
  lo = plane.w();
  hi = plane.w();
  add_range(plane.x(), box.min_x, box.max_x, lo, hi);
  add_range(plane.y(), box.min_y, box.max_y, lo, hi);
  add_range(plane.z(), box.min_z, box.max_z, lo, hi);
}

bool InlierCounter::block_may_hold_inliers(std::uint32_t b, const Vec4f& plane, float distance) const noexcept {
  float lo = 0.0F, hi = 0.0F;
  bound(boxes_[b], plane, lo, hi);
  const float outside = distance + margin(plane);
  return lo < outside && hi > -outside;
}

std::uint32_t InlierCounter::count_points(std::uint32_t begin, std::uint32_t end, const Vec4f& plane,
                                          float distance) const noexcept {
  // The Preprocessor's is_inlier() expression, term for term.
  const float a = plane.x(), b = plane.y(), c = plane.z(), d = plane.w();
  std::uint32_t inliers = 0;
  for (std::uint32_t k = begin; k < end; ++k) {
    const float signed_distance = a * x_[k] + b * y_[k] + c * z_[k] + d;
    inliers += std::fabs(signed_distance) < distance ? 1U : 0U;
  }
  return inliers;
}

std::uint32_t InlierCounter::count(const Vec4f& plane, float distance, std::uint32_t to_beat) const noexcept {
  const float m = margin(plane);
  const float inside = distance - m;
  const float outside = distance + m;
  std::uint32_t inliers = 0;
  for (std::uint32_t b = 0; b < blocks_; ++b) {
    const std::uint32_t begin = b * kBlock;
    if (inliers + (size_ - begin) <= to_beat) return inliers;  // cannot win any more
    const std::uint32_t end = begin + kBlock < size_ ? begin + kBlock : size_;
    float lo = 0.0F, hi = 0.0F;
    bound(boxes_[b], plane, lo, hi);
    if (lo >= outside || hi <= -outside) continue;  // every point certainly outside
    if (lo > -inside && hi < inside) {              // every point certainly inside
      inliers += end - begin;
      continue;
    }
    inliers += count_points(begin, end, plane, distance);
  }
  return inliers;
}

}  // namespace otl::cluster::detail

#include "otl/cluster/detail/cluster_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace otl::cluster::detail {
namespace {

constexpr float kPi = 3.14159265358979323846F;

float cross(const Vec2f& o, const Vec2f& a, const Vec2f& b) noexcept {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Andrew's monotone chain on sorted points; counter-clockwise, collinear points dropped.
std::size_t convex_hull(const Vec2f* sorted, std::size_t n, Vec2f* hull) noexcept {
  if (n < 3) {
    std::copy(sorted, sorted + n, hull);
    return (n == 2 && sorted[0] == sorted[1]) ? 1 : n;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], sorted[i]) <= 0.0F) --k;
    hull[k++] = sorted[i];
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = n - 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], sorted[i - 1]) <= 0.0F) --k;
    hull[k++] = sorted[i - 1];
  }
  return k > 1 ? k - 1 : k;  // the last point repeats the first
}

float wrap_half_turn(float yaw) noexcept {
  if (yaw >= 0.5F * kPi) yaw -= kPi;
  if (yaw < -0.5F * kPi) yaw += kPi;
  return yaw;
}

float dot(const Vec2f& a, const Vec2f& b) noexcept { return a.x() * b.x() + a.y() * b.y(); }

/// Advances index i around the hull while the projection on axis does not decrease.
std::size_t advance_max(const Vec2f* hull, std::size_t h, std::size_t i, const Vec2f& axis) noexcept {
  for (std::size_t steps = 0; steps < h; ++steps) {
    const std::size_t next = (i + 1) % h;
    if (dot(hull[next], axis) < dot(hull[i], axis)) break;
    i = next;
  }
  return i;
}

struct Rectangle {
  float area = 0.0F;
  Vec2f axis = Vec2f(1.0F, 0.0F);  // along the edge
  float lo_u = 0.0F, hi_u = 0.0F, lo_v = 0.0F, hi_v = 0.0F;
};

void finish(const Rectangle& r, Vec2f& center, float& length, float& width, float& yaw_rad) noexcept {
  const Vec2f normal(-r.axis.y(), r.axis.x());
  const float u_mid = 0.5F * (r.lo_u + r.hi_u);
  const float v_mid = 0.5F * (r.lo_v + r.hi_v);
  center = Vec2f(r.axis.x() * u_mid + normal.x() * v_mid, r.axis.y() * u_mid + normal.y() * v_mid);
  const float side_u = r.hi_u - r.lo_u;
  const float side_v = r.hi_v - r.lo_v;
  const Vec2f& long_axis = side_u >= side_v ? r.axis : normal;
  length = std::max(side_u, side_v);
  width = std::min(side_u, side_v);
  yaw_rad = wrap_half_turn(std::atan2(long_axis.y(), long_axis.x()));
}

/// Akl-Toussaint: drops the points strictly inside the octagon of the extreme points in
/// x, y, x + y and x - y (they cannot be hull vertices); returns the count kept, in place.
/// Keeps the sort below O(h log h) for dense clusters instead of O(n log n).
std::size_t drop_interior(Vec2f* xy, std::size_t n) noexcept {
  if (n < 32) return n;
  // Extremes in counter-clockwise order: left, lower left, bottom, lower right, right,
  // upper right, top, upper left.
  std::size_t e[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  float best[8];
  const auto keys = [](const Vec2f& p, float* k) {
    k[0] = -p.x();
    k[1] = -(p.x() + p.y());
    k[2] = -p.y();
    k[3] = p.x() - p.y();
    k[4] = p.x();
    k[5] = p.x() + p.y();
    k[6] = p.y();
    k[7] = p.y() - p.x();
  };
  keys(xy[0], best);
  for (std::size_t i = 1; i < n; ++i) {
    float k[8];
    keys(xy[i], k);
    for (int j = 0; j < 8; ++j) {
      if (k[j] > best[j]) {
        best[j] = k[j];
        e[j] = i;
      }
    }
  }
  // Edges of the octagon as (origin, direction); degenerate ones skipped.
  Vec2f origin[8], direction[8];
  int edges = 0;
  for (int j = 0; j < 8; ++j) {
    const Vec2f a = xy[e[j]];
    const Vec2f b = xy[e[(j + 1) % 8]];
    if (a == b) continue;
    origin[edges] = a;
    direction[edges] = b - a;
    ++edges;
  }
  if (edges < 3) return n;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2f p = xy[i];
    bool inside = true;
    for (int j = 0; j < edges; ++j) {
      const float c = direction[j].x() * (p.y() - origin[j].y()) - direction[j].y() * (p.x() - origin[j].x());
      inside = inside && c > 0.0F;
    }
    if (!inside) xy[kept++] = p;
  }
  return kept;
}

}  // namespace

void min_area_rectangle(Vec2f* xy, std::size_t n, Vec2f* hull, Vec2f& center, float& length, float& width,
                        float& yaw_rad) noexcept {
  n = drop_interior(xy, n);
  std::sort(xy, xy + n, [](const Vec2f& a, const Vec2f& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const std::size_t h = convex_hull(xy, n, hull);
  Rectangle best;
  if (h <= 2) {  // a point or a segment: zero width
    const Vec2f d = h == 2 ? Vec2f(hull[1] - hull[0]) : Vec2f(0.0F, 0.0F);
    const float norm = d.norm();
    best.axis = norm > 0.0F ? Vec2f(d / norm) : Vec2f(1.0F, 0.0F);
    best.lo_u = dot(hull[0], best.axis);
    best.hi_u = h == 2 ? dot(hull[1], best.axis) : best.lo_u;
    best.lo_v = best.hi_v = dot(hull[0], Vec2f(-best.axis.y(), best.axis.x()));
    finish(best, center, length, width, yaw_rad);
    return;
  }
  std::size_t i_max_u = 0, i_max_v = 0, i_min_u = 0;
  bool first = true;
  bool have_best = false;
  for (std::size_t e = 0; e < h; ++e) {
    const Vec2f d = hull[(e + 1) % h] - hull[e];
    const float norm = d.norm();
    if (!(norm > 0.0F)) continue;
    const Vec2f axis = d / norm;
    const Vec2f normal(-axis.y(), axis.x());
    const Vec2f neg_axis = -axis;
    if (first) i_max_u = i_max_v = i_min_u = e;
    i_max_u = advance_max(hull, h, first ? e : i_max_u, axis);
    i_max_v = advance_max(hull, h, first ? i_max_u : i_max_v, normal);
    i_min_u = advance_max(hull, h, first ? i_max_v : i_min_u, neg_axis);
    first = false;
    Rectangle r;
    r.axis = axis;
    r.lo_u = dot(hull[i_min_u], axis);
    r.hi_u = dot(hull[i_max_u], axis);
    r.lo_v = dot(hull[e], normal);
    r.hi_v = dot(hull[i_max_v], normal);
    r.area = (r.hi_u - r.lo_u) * (r.hi_v - r.lo_v);
    if (!have_best || r.area < best.area) {
      best = r;
      have_best = true;
    }
  }
  finish(best, center, length, width, yaw_rad);
}

void describe_cluster(PointView points, Span<const std::uint32_t> indices, Vec2f* scratch, Cluster& c) noexcept {
  const std::size_t n = indices.size();
  c.count = static_cast<std::uint32_t>(n);
  if (n == 0) return;
  // Sums relative to the first point keep float precision for clusters far from the sensor.
  const PointXYZI& ref = points[indices[0]];
  Vec3f lo(ref.x, ref.y, ref.z), hi = lo, sum = Vec3f::Zero();
  for (const std::uint32_t i : indices) {
    const PointXYZI& p = points[i];
    const Vec3f v(p.x, p.y, p.z);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    sum += Vec3f(p.x - ref.x, p.y - ref.y, p.z - ref.z);
  }
  const float inv_n = 1.0F / static_cast<float>(n);
  c.centroid = Vec3f(ref.x + sum.x() * inv_n, ref.y + sum.y() * inv_n, ref.z + sum.z() * inv_n);
  c.min = lo;
  c.max = hi;
  c.height_m = hi.z() - lo.z();
  for (std::size_t k = 0; k < n; ++k) {
    const PointXYZI& p = points[indices[k]];
    scratch[k] = Vec2f(p.x - c.centroid.x(), p.y - c.centroid.y());
  }
  Vec2f center;
  float length = 0.0F, width = 0.0F, yaw = 0.0F;
  min_area_rectangle(scratch, n, scratch + n, center, length, width, yaw);
  c.box.center = Vec3f(c.centroid.x() + center.x(), c.centroid.y() + center.y(), 0.5F * (lo.z() + hi.z()));
  c.box.size = Vec3f(length, width, c.height_m);
  c.box.yaw_rad = yaw;
}

}  // namespace otl::cluster::detail

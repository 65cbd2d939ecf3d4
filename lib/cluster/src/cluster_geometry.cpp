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

// Akl-Toussaint prefilter.  The octagon's vertices are the first points (in input order)
// extreme in x, y, s = x + y and d = x - y, counter-clockwise: left (min x), lower left
// (min s), bottom (min y), lower right (max d), right (max x), upper right (max s), top
// (max y), upper left (min d).  Points strictly inside it cannot be hull vertices.
//
// The points are taken in chunks of kChunk consecutive ones with the range of x, y, s and d
// of each chunk.  The edge predicate c(x, y) = dir.x (y - o.y) - dir.y (x - o.x) is, in
// float, monotone in x and in y separately (every step is a monotone rounding), so its
// value at the chunk-box corner chosen by the signs of dir bounds it below for every point
// of the chunk: a chunk whose corner is inside for every edge is dropped whole, without
// changing which points are kept.  Chunks of one cluster are contiguous scan runs, so
// nearly all interior chunks go this way and only chunks near the outline test points.
constexpr std::size_t kChunk = 16;
constexpr std::size_t kMinPrefilterPoints = 32;

struct Extremes {
  float lo_x, hi_x, lo_y, hi_y, lo_s, hi_s, lo_d, hi_d;
};

Extremes extremes_of(float x, float y) noexcept {
  const float s = x + y;
  const float d = x - y;
  return Extremes{x, x, y, y, s, s, d, d};
}

void extend(Extremes& e, const Extremes& p) noexcept {
  e.lo_x = p.lo_x < e.lo_x ? p.lo_x : e.lo_x;
  e.hi_x = p.hi_x > e.hi_x ? p.hi_x : e.hi_x;
  e.lo_y = p.lo_y < e.lo_y ? p.lo_y : e.lo_y;
  e.hi_y = p.hi_y > e.hi_y ? p.hi_y : e.hi_y;
  e.lo_s = p.lo_s < e.lo_s ? p.lo_s : e.lo_s;
  e.hi_s = p.hi_s > e.hi_s ? p.hi_s : e.hi_s;
  e.lo_d = p.lo_d < e.lo_d ? p.lo_d : e.lo_d;
  e.hi_d = p.hi_d > e.hi_d ? p.hi_d : e.hi_d;
}

struct VertexValues {
  float v[8];
};

/// The 8 extreme values of e in the octagon's vertex order (see above).
VertexValues vertex_values(const Extremes& e) noexcept {
  return VertexValues{{e.lo_x, e.lo_s, e.lo_y, e.hi_d, e.hi_x, e.hi_s, e.hi_y, e.lo_d}};
}

std::size_t chunk_count(std::size_t n) noexcept { return (n + kChunk - 1) / kChunk; }

/// Chunk extremes live at the end of the scratch, as 4 Vec2f (lo, hi) pairs per chunk.
void store(Vec2f* at, const Extremes& e) noexcept {
  at[0] = Vec2f(e.lo_x, e.hi_x);
  at[1] = Vec2f(e.lo_y, e.hi_y);
  at[2] = Vec2f(e.lo_s, e.hi_s);
  at[3] = Vec2f(e.lo_d, e.hi_d);
}

Extremes load(const Vec2f* at) noexcept {
  return Extremes{at[0].x(), at[0].y(), at[1].x(), at[1].y(), at[2].x(), at[2].y(), at[3].x(), at[3].y()};
}

/// xy[k] = points[indices[k]] - origin (x, y), with the extremes of every chunk of kChunk
/// points stored at chunks; returns the extremes of all points (indices not empty).
Extremes relative_points(PointView points, Span<const std::uint32_t> indices, const Vec2f& origin, Vec2f* xy,
                         Vec2f* chunks) noexcept {
  const std::size_t n = indices.size();
  const PointXYZI* const data = points.data();  // the clusterer's indices are < points.size()
  const std::uint32_t* const index = indices.data();
  const auto relative = [&](std::size_t k) {
    const PointXYZI& p = data[index[k]];
    xy[k] = Vec2f(p.x - origin.x(), p.y - origin.y());
    return extremes_of(xy[k].x(), xy[k].y());
  };
  Extremes all = relative(0);
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    Extremes chunk = relative(begin);
    for (std::size_t k = begin + 1; k < end; ++k) extend(chunk, relative(k));
    store(chunks + 4 * (begin / kChunk), chunk);
    extend(all, chunk);
  }
  return all;
}

/// Index of the first point whose vertex value `vertex` equals `value` (the global extreme):
/// the first chunk reaching it, then the first point of that chunk.
std::size_t first_extreme(const Vec2f* xy, std::size_t n, const Vec2f* chunks, int vertex, float value) noexcept {
  std::size_t begin = 0;
  while (begin < n && !(vertex_values(load(chunks + 4 * (begin / kChunk))).v[vertex] == value)) begin += kChunk;
  for (std::size_t i = begin; i < n; ++i) {
    if (vertex_values(extremes_of(xy[i].x(), xy[i].y())).v[vertex] == value) return i;
  }
  return 0;  // not reached: value is the extreme of some point
}

struct Octagon {
  Vec2f origin[8];
  Vec2f direction[8];
  int edges = 0;
};

Octagon octagon_of(const Vec2f* xy, std::size_t n, const Vec2f* chunks, const Extremes& all) noexcept {
  const VertexValues value = vertex_values(all);
  std::size_t vertex[8];
  for (int j = 0; j < 8; ++j) vertex[j] = first_extreme(xy, n, chunks, j, value.v[j]);
  Octagon o;
  for (int j = 0; j < 8; ++j) {
    const Vec2f a = xy[vertex[j]];
    const Vec2f b = xy[vertex[(j + 1) % 8]];
    if (a == b) continue;
    o.origin[o.edges] = a;
    o.direction[o.edges] = b - a;
    ++o.edges;
  }
  return o;
}

float edge_value(const Octagon& o, int edge, float x, float y) noexcept {
  return o.direction[edge].x() * (y - o.origin[edge].y()) - o.direction[edge].y() * (x - o.origin[edge].x());
}

/// Edges whose predicate the box's minimising corner (see above) fails: the only edges a
/// point of the box can fail.  Returns their count, the edge ids in `failing`.
int edges_failed_by_box(const Octagon& o, const Extremes& box, int* failing) noexcept {
  int count = 0;
  for (int j = 0; j < o.edges; ++j) {
    const float x = o.direction[j].y() > 0.0F ? box.hi_x : box.lo_x;
    const float y = o.direction[j].x() > 0.0F ? box.lo_y : box.hi_y;
    failing[count] = j;
    count += edge_value(o, j, x, y) > 0.0F ? 0 : 1;
  }
  return count;
}

/// Drops the points of xy[0, n) strictly inside the octagon, keeping the others in order in
/// place; chunks and all are relative_points()'s.  Returns the count kept.
std::size_t drop_interior(Vec2f* xy, std::size_t n, const Vec2f* chunks, const Extremes& all) noexcept {
  if (n < kMinPrefilterPoints) return n;
  const Octagon o = octagon_of(xy, n, chunks, all);
  if (o.edges < 3) return n;
  std::size_t kept = 0;
  int failing[8];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const int count = edges_failed_by_box(o, load(chunks + 4 * (begin / kChunk)), failing);
    if (count == 0) continue;  // the whole chunk is strictly inside
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec2f p = xy[i];
      bool inside = true;
      for (int k = 0; k < count; ++k) inside = inside & (edge_value(o, failing[k], p.x(), p.y()) > 0.0F);
      xy[kept] = p;
      kept += inside ? 0U : 1U;
    }
  }
  return kept;
}

/// a before b in (x, y) order; branch-free (the sort's comparisons are data-dependent and
/// would mispredict about every other time).
bool before(const Vec2f& a, const Vec2f& b) noexcept {
  const int less_x = a.x() < b.x() ? 1 : 0;
  const int equal_x = a.x() == b.x() ? 1 : 0;
  const int less_y = a.y() < b.y() ? 1 : 0;
  return (less_x | (equal_x & less_y)) != 0;
}

/// Merges the sorted runs a[0, na) and b[0, nb) into out.
void merge_runs(const Vec2f* a, std::size_t na, const Vec2f* b, std::size_t nb, Vec2f* out) noexcept {
  std::size_t i = 0, j = 0, k = 0;
  while (i < na && j < nb) {
    // Select through a two-entry table: the compiler keeps this branch-free.
    const std::size_t take_b = before(b[j], a[i]) ? 1U : 0U;
    const Vec2f* const next[2] = {a + i, b + j};
    out[k++] = *next[take_b];
    j += take_b;
    i += 1U - take_b;
  }
  while (i < na) out[k++] = a[i++];
  while (j < nb) out[k++] = b[j++];
}

constexpr std::size_t kInsertionRun = 8;

/// Sorts xy[0, n) by (x, y) with a bottom-up merge sort (runs of kInsertionRun by insertion,
/// then branch-free merges), tmp holding n points.  Points equal in this order are equal
/// values (x and y are differences to the centroid: never -0 unless an input coordinate is
/// -0 and the centroid's +0), so the result is the array std::sort gives.
void sort_points(Vec2f* xy, std::size_t n, Vec2f* tmp) noexcept {
  for (std::size_t begin = 0; begin < n; begin += kInsertionRun) {
    const std::size_t end = begin + kInsertionRun < n ? begin + kInsertionRun : n;
    for (std::size_t i = begin + 1; i < end; ++i) {
      const Vec2f p = xy[i];
      std::size_t j = i;
      for (; j > begin && before(p, xy[j - 1]); --j) xy[j] = xy[j - 1];
      xy[j] = p;
    }
  }
  Vec2f* from = xy;
  Vec2f* to = tmp;
  for (std::size_t run = kInsertionRun; run < n; run *= 2) {
    for (std::size_t begin = 0; begin < n; begin += 2 * run) {
      const std::size_t mid = begin + run < n ? begin + run : n;
      const std::size_t end = begin + 2 * run < n ? begin + 2 * run : n;
      merge_runs(from + begin, mid - begin, from + mid, end - mid, to + begin);
    }
    Vec2f* const swap = from;
    from = to;
    to = swap;
  }
  if (from != xy) std::copy(from, from + n, xy);
}

/// Minimum-area rectangle of the n points in xy (reordered in place; chunks and all from
/// relative_points()); hull receives the convex hull (room for 2n + 2 points).  Ties keep
/// the first hull edge.  yaw in [-pi/2, pi/2).
void min_area_rectangle(Vec2f* xy, std::size_t n, const Vec2f* chunks, const Extremes& all, Vec2f* hull,
                        Vec2f& center, float& length, float& width, float& yaw_rad) noexcept {
  n = drop_interior(xy, n, chunks, all);
  sort_points(xy, n, hull);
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

}  // namespace

std::size_t geometry_scratch_size(std::size_t count) noexcept { return 3 * count + 2 + 4 * chunk_count(count); }

void describe_cluster(PointView points, Span<const std::uint32_t> indices, Vec2f* scratch, Cluster& c) noexcept {
  const std::size_t n = indices.size();
  c.count = static_cast<std::uint32_t>(n);
  if (n == 0) return;
  // Sums relative to the first point keep float precision for clusters far from the sensor.
  const PointXYZI& ref = points[indices[0]];
  Vec3f lo(ref.x, ref.y, ref.z), hi = lo, sum = Vec3f::Zero();
  const PointXYZI* const data = points.data();  // the clusterer's indices are < points.size()
  for (const std::uint32_t i : indices) {
    const PointXYZI& p = data[i];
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
  Vec2f* chunks = scratch + 3 * n + 2;
  const Extremes all = relative_points(points, indices, Vec2f(c.centroid.x(), c.centroid.y()), scratch, chunks);
  Vec2f center;
  float length = 0.0F, width = 0.0F, yaw = 0.0F;
  min_area_rectangle(scratch, n, chunks, all, scratch + n, center, length, width, yaw);
  c.box.center = Vec3f(c.centroid.x() + center.x(), c.centroid.y() + center.y(), 0.5F * (lo.z() + hi.z()));
  c.box.size = Vec3f(length, width, c.height_m);
  c.box.yaw_rad = yaw;
}

}  // namespace otl::cluster::detail

#include "otl/cluster/detail/cluster_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "otl/core/det_math.hpp"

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

/// The hull index after i (a compare, not a division: this runs several times per edge).
std::size_t next_vertex(std::size_t i, std::size_t h) noexcept { return i + 1 == h ? 0 : i + 1; }

/// Advances index i around the hull while the projection on axis does not decrease.
std::size_t advance_max(const Vec2f* hull, std::size_t h, std::size_t i, const Vec2f& axis) noexcept {
  float projection = dot(hull[i], axis);
  for (std::size_t steps = 0; steps < h; ++steps) {
    const std::size_t next = next_vertex(i, h);
    const float next_projection = dot(hull[next], axis);
    if (next_projection < projection) break;
    i = next;
    projection = next_projection;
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
  yaw_rad = wrap_half_turn(det_atan2f(long_axis.y(), long_axis.x()));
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

/// Ranges of x, y, s = x + y and d = x - y: lanes (x, y, s, d) of lo and hi.
struct Extremes {
  Eigen::Array4f lo, hi;
};

Extremes extremes_of(float x, float y) noexcept {
  const Eigen::Array4f v(x, y, x + y, x - y);
  return Extremes{v, v};
}

void extend(Extremes& e, const Extremes& p) noexcept {
  e.lo = e.lo.min(p.lo);
  e.hi = e.hi.max(p.hi);
}

struct VertexValues {
  float v[8];
};

/// The 8 extreme values of e in the octagon's vertex order (see above).
VertexValues vertex_values(const Extremes& e) noexcept {
  return VertexValues{{e.lo[0], e.lo[2], e.lo[1], e.hi[3], e.hi[0], e.hi[2], e.hi[1], e.lo[3]}};
}

std::size_t chunk_count(std::size_t n) noexcept { return (n + kChunk - 1) / kChunk; }

/// Chunk extremes live at the end of the scratch, as 4 Vec2f (lo, hi) pairs per chunk.
void store(Vec2f* at, const Extremes& e) noexcept {
  for (int k = 0; k < 4; ++k) at[k] = Vec2f(e.lo[k], e.hi[k]);
}

Extremes load(const Vec2f* at) noexcept {
  Extremes e;
  for (int k = 0; k < 4; ++k) {
    e.lo[k] = at[k].x();
    e.hi[k] = at[k].y();
  }
  return e;
}

/// xy[k] -= origin for the n > 0 points of xy, with the extremes of every chunk of kChunk
/// points stored at chunks; returns the extremes of all points.
Extremes relative_points(Vec2f* xy, std::size_t n, const Vec2f& origin, Vec2f* chunks) noexcept {
  const auto relative = [&](std::size_t k) {
    xy[k] = Vec2f(xy[k].x() - origin.x(), xy[k].y() - origin.y());
    return extremes_of(xy[k].x(), xy[k].y());
  };
  Extremes all = relative(0);  // in place: point 0 is made relative once, here
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    Extremes chunk = begin == 0 ? all : relative(begin);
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
  Vec2f end[8];
  Vec2f direction[8];  // end - origin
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
    o.end[o.edges] = b;
    o.direction[o.edges] = b - a;
    ++o.edges;
  }
  return o;
}

/// The edge predicate for the line from origin along direction: > 0 strictly to its left.
float side_value(const Vec2f& origin, const Vec2f& direction, const Vec2f& p) noexcept {
  return direction.x() * (p.y() - origin.y()) - direction.y() * (p.x() - origin.x());
}

float edge_value(const Octagon& o, int edge, float x, float y) noexcept {
  return side_value(o.origin[edge], o.direction[edge], Vec2f(x, y));
}

/// Edges whose predicate the box's minimising corner (see above) fails: the only edges a
/// point of the box can fail.  Returns their count, the edge ids in `failing`.
int edges_failed_by_box(const Octagon& o, const Extremes& box, int* failing) noexcept {
  int count = 0;
  for (int j = 0; j < o.edges; ++j) {
    const float x = o.direction[j].y() > 0.0F ? box.hi[0] : box.lo[0];
    const float y = o.direction[j].x() > 0.0F ? box.lo[1] : box.hi[1];
    failing[count] = j;
    count += edge_value(o, j, x, y) > 0.0F ? 0 : 1;
  }
  return count;
}


// Second stage: the cap beyond octagon edge e (from V_e to V_e+1) holds the triangle
// (V_e, W_e, V_e+1), W_e the point farthest beyond e; its three corners are points of the
// cluster, so a point strictly inside it is strictly inside the hull, not a vertex.  A point
// beyond exactly one edge is tested against the triangle's two outer sides; points beyond two
// edges (near an octagon vertex) are kept.  On a KITTI sweep the octagon keeps about a ninth
// of the points and the caps drop three quarters of those (docs/design/cluster.md).
constexpr std::uint64_t kSeveralEdges = 0xFF;

struct Caps {
  float depth[8] = {0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F};  // edge value of the farthest point (< 0)
  Vec2f farthest[8];
};

/// Drops the points of xy[0, n) strictly inside the octagon, keeping the others in order in
/// place, and records for each kept point k in beyond[k] the one edge it is beyond (or
/// kSeveralEdges) and in caps the farthest point beyond each edge.  chunks and all are
/// relative_points()'s.  Returns the count kept.
std::size_t drop_octagon_interior(Vec2f* xy, std::size_t n, const Vec2f* chunks, const Octagon& o,
                                  std::uint64_t* beyond, Caps& caps) noexcept {
  std::size_t kept = 0;
  int failing[8];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const int count = edges_failed_by_box(o, load(chunks + 4 * (begin / kChunk)), failing);
    if (count == 0) continue;  // the whole chunk is strictly inside
    const std::size_t end = begin + kChunk < n ? begin + kChunk : n;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec2f p = xy[i];
      std::uint64_t edges_beyond = 0, last = 0;
      for (int k = 0; k < count; ++k) {
        const int e = failing[k];
        const float value = edge_value(o, e, p.x(), p.y());
        const bool is_beyond = !(value > 0.0F);
        edges_beyond += is_beyond ? 1U : 0U;
        last = is_beyond ? static_cast<std::uint64_t>(e) : last;
        if (value < caps.depth[e]) {  // rare after the first points: predictable
          caps.depth[e] = value;
          caps.farthest[e] = p;
        }
      }
      xy[kept] = p;
      beyond[kept] = edges_beyond == 1 ? last : kSeveralEdges;
      kept += edges_beyond > 0 ? 1U : 0U;
    }
  }
  return kept;
}

/// Drops the points of xy[0, n) strictly inside their cap's triangle (see Caps), in place.
std::size_t drop_cap_interior(Vec2f* xy, std::size_t n, const Octagon& o, const std::uint64_t* beyond,
                              const Caps& caps) noexcept {
  std::size_t kept = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2f p = xy[k];
    bool inside = false;
    if (beyond[k] != kSeveralEdges) {
      const auto e = static_cast<int>(beyond[k]);
      const Vec2f& w = caps.farthest[e];
      inside = caps.depth[e] < 0.0F && side_value(o.origin[e], w - o.origin[e], p) > 0.0F &&
               side_value(w, o.end[e] - w, p) > 0.0F;
    }
    xy[kept] = p;
    kept += inside ? 0U : 1U;
  }
  return kept;
}

/// Drops points of xy[0, n) that cannot be hull vertices: the octagon's interior, then the
/// caps' (beyond holds n entries of scratch).  Returns the count kept, in order, in place.
std::size_t drop_interior(Vec2f* xy, std::size_t n, const Vec2f* chunks, const Extremes& all,
                          std::uint64_t* beyond) noexcept {
  if (n < kMinPrefilterPoints) return n;
  const Octagon o = octagon_of(xy, n, chunks, all);
  if (o.edges < 3) return n;
  Caps caps;
  const std::size_t kept = drop_octagon_interior(xy, n, chunks, o, beyond, caps);
  return drop_cap_interior(xy, kept, o, beyond, caps);
}

/// A key whose unsigned order is the float order of v: the bits, with the sign bit flipped
/// for v >= 0 and all bits flipped for v < 0.  v + 0 makes -0 and +0 one key, as they are
/// one value to the float comparisons of the hull.
std::uint32_t order_key(float v) noexcept {
  v += 0.0F;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits >> 31) != 0 ? ~bits : bits | 0x80000000U;
}

float from_order_key(std::uint32_t key) noexcept {
  const std::uint32_t bits = (key >> 31) != 0 ? key & 0x7FFFFFFFU : ~key;
  float v = 0.0F;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

/// Merges the sorted runs a[0, na) and b[0, nb) into out; ties take a first (stable).
void merge_runs(const std::uint64_t* a, std::size_t na, const std::uint64_t* b, std::size_t nb,
                std::uint64_t* out) noexcept {
  std::size_t i = 0, j = 0, k = 0;
  while (i < na && j < nb) {
    // Branch-free: the comparison is data-dependent and would mispredict about every other time.
    const std::uint64_t from_a = a[i];
    const std::uint64_t from_b = b[j];
    const bool take_b = from_b < from_a;
    out[k++] = take_b ? from_b : from_a;
    j += take_b ? 1U : 0U;
    i += take_b ? 0U : 1U;
  }
  while (i < na) out[k++] = a[i++];
  while (j < nb) out[k++] = b[j++];
}

constexpr std::size_t kInsertionRun = 8;

/// Sorts xy[0, n) by (x, y): each point becomes one 64-bit key (order_key(x), order_key(y)),
/// one integer comparison instead of three float ones, sorted stably with a bottom-up merge
/// sort (runs of kInsertionRun by insertion), and is read back.  keys holds 2n.  Points
/// equal in this order are equal values (a -0 comes back as +0: the hull cannot tell them
/// apart), so the result is the array std::stable_sort by (x, y) gives.
void sort_points(Vec2f* xy, std::size_t n, std::uint64_t* keys) noexcept {
  std::uint64_t* from = keys;
  std::uint64_t* to = keys + n;
  for (std::size_t i = 0; i < n; ++i) {
    from[i] = (std::uint64_t{order_key(xy[i].x())} << 32) | order_key(xy[i].y());
  }
  for (std::size_t begin = 0; begin < n; begin += kInsertionRun) {
    const std::size_t end = begin + kInsertionRun < n ? begin + kInsertionRun : n;
    for (std::size_t i = begin + 1; i < end; ++i) {
      const std::uint64_t key = from[i];
      std::size_t j = i;
      for (; j > begin && key < from[j - 1]; --j) from[j] = from[j - 1];
      from[j] = key;
    }
  }
  for (std::size_t run = kInsertionRun; run < n; run *= 2) {
    for (std::size_t begin = 0; begin < n; begin += 2 * run) {
      const std::size_t mid = begin + run < n ? begin + run : n;
      const std::size_t end = begin + 2 * run < n ? begin + 2 * run : n;
      merge_runs(from + begin, mid - begin, from + mid, end - mid, to + begin);
    }
    std::uint64_t* const swap = from;
    from = to;
    to = swap;
  }
  for (std::size_t i = 0; i < n; ++i) {
    xy[i] = Vec2f(from_order_key(static_cast<std::uint32_t>(from[i] >> 32)),
                  from_order_key(static_cast<std::uint32_t>(from[i])));
  }
}

/// Minimum-area rectangle of the n points in xy (reordered in place; chunks and all from
/// relative_points()); hull receives the convex hull (room for 2n + 2 points), keys is the
/// sort's (2n).  Ties keep
/// the first hull edge.  yaw in [-pi/2, pi/2).
void min_area_rectangle(Vec2f* xy, std::size_t n, const Vec2f* chunks, const Extremes& all, Vec2f* hull,
                        std::uint64_t* keys, Vec2f& center, float& length, float& width, float& yaw_rad) noexcept {
  n = drop_interior(xy, n, chunks, all, keys);
  sort_points(xy, n, keys);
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
    const Vec2f d = hull[next_vertex(e, h)] - hull[e];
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

std::size_t GeometryScratch::points_for(std::size_t count) noexcept { return 3 * count + 2 + 4 * chunk_count(count); }

std::size_t GeometryScratch::keys_for(std::size_t count) noexcept { return 2 * count; }

void describe_cluster(PointView points, Span<const std::uint32_t> indices, const GeometryScratch& scratch,
                      Cluster& c) noexcept {
  const std::size_t n = indices.size();
  c.count = static_cast<std::uint32_t>(n);
  if (n == 0) return;
  // Sums relative to the first point keep float precision for clusters far from the sensor.
  // The one gather of the points also copies their x, y for the rectangle.
  Vec2f* const xy = scratch.points;
  const Eigen::Array4f ref = lanes_of(points[indices[0]]);
  Eigen::Array4f lo = ref, hi = ref, sum = Eigen::Array4f::Zero();
  const PointXYZI* const data = points.data();  // the clusterer's indices are < points.size()
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Array4f v = lanes_of(data[indices[k]]);
    xy[k] = Vec2f(v[0], v[1]);
    lo = lo.min(v);
    hi = hi.max(v);
    sum += v - ref;
  }
  const float inv_n = 1.0F / static_cast<float>(n);
  c.centroid = Vec3f(ref[0] + sum[0] * inv_n, ref[1] + sum[1] * inv_n, ref[2] + sum[2] * inv_n);
  // + 0: a zero extreme is +0 everywhere (vector min / max may keep either zero of a tie:
  // SSE keeps the first operand, NEON's fmin prefers -0).
  c.min = Vec3f(lo[0] + 0.0F, lo[1] + 0.0F, lo[2] + 0.0F);
  c.max = Vec3f(hi[0] + 0.0F, hi[1] + 0.0F, hi[2] + 0.0F);
  c.height_m = c.max.z() - c.min.z();
  Vec2f* const chunks = xy + 3 * n + 2;
  const Extremes all = relative_points(xy, n, Vec2f(c.centroid.x(), c.centroid.y()), chunks);
  Vec2f center;
  float length = 0.0F, width = 0.0F, yaw = 0.0F;
  min_area_rectangle(xy, n, chunks, all, xy + n, scratch.keys, center, length, width, yaw);
  c.box.center = Vec3f(c.centroid.x() + center.x(), c.centroid.y() + center.y(), 0.5F * (c.min.z() + c.max.z()));
  c.box.size = Vec3f(length, width, c.height_m);
  c.box.yaw_rad = yaw;
}

}  // namespace otl::cluster::detail

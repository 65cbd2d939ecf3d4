#include "otl/cluster/grid_clusterer.hpp"

#include <cmath>
#include <limits>

namespace otl::cluster {
namespace {

// Cell side = tolerance * kCellScale: the diagonal is 15/16 of the tolerance, which leaves
// room for the float rounding of x / side (bounded by max_abs_coordinate_m / tolerance <=
// 1e5, see config.cpp), so two points of one cell always satisfy the predicate, and
// neighbours are at most 2 cells apart per axis.
constexpr float kCellScale = 0.70710678F * 15.0F / 16.0F;

// The radix sort moves a cell key (at most 41 bits, see kMaxPasses) and a point index in one
// 64-bit word.
static_assert(kMaxPointsPerFrame <= (std::size_t{1} << 23), "grid sort entries: 41-bit key + 23-bit index");

/// std::floor(v) as an integer, exact for |v| < 2^31 (here |v| <= 1e5 / kCellScale, see
/// config.cpp): the truncation, minus one where it rounded up.  Without SSE4.1 std::floor
/// is a long bit-manipulation sequence, and it runs twice per point.
std::int32_t floor_to_int(float v) noexcept {
  const auto t = static_cast<std::int32_t>(v);
  return static_cast<float>(t) > v ? t - 1 : t;
}

/// Bits needed to hold values 0 .. count - 1.
std::uint32_t bits_for(std::uint64_t count) noexcept {
  std::uint32_t bits = 0;
  while ((std::uint64_t{1} << bits) < count) ++bits;
  return bits;
}

/// Squared-distance lower bound from (x, y) to a box; every float step is monotone, so it
/// never exceeds the predicate's dx*dx + dy*dy for a point inside the box.
float gap(float v, float lo, float hi) noexcept {
  if (v < lo) return lo - v;
  if (v > hi) return v - hi;
  return 0.0F;
}

}  // namespace

std::size_t GridClusterer::required_bytes(const ClusterConfig& config) noexcept {
  GridClusterer probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status GridClusterer::init(const ClusterConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  const std::size_t n = config.max_input_points;
  const Status status = assembler_.init(config, arena);
  if (status != Status::ok) return status;
  label_ = arena.allocate<std::uint32_t>(n);
  key_[0] = arena.allocate<std::uint64_t>(n);
  key_[1] = arena.allocate<std::uint64_t>(n);
  admitted_index_ = arena.allocate<std::uint32_t>(n);
  admitted_ring_ = arena.allocate<std::uint8_t>(n);
  histogram_ = arena.allocate<std::uint32_t>(std::size_t{kMaxPasses} << kMaxDigitBits);
  sorted_xy_ = arena.allocate<float>(2 * n);
  cell_key_ = arena.allocate<std::uint64_t>(n);
  cell_start_ = arena.allocate<std::uint32_t>(n + 1);
  parent_ = arena.allocate<std::uint32_t>(n);
  cell_box_ = arena.allocate<CellBox>(n);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (label_ == nullptr || key_[0] == nullptr || key_[1] == nullptr || admitted_index_ == nullptr || admitted_ring_ == nullptr ||
      histogram_ == nullptr || sorted_xy_ == nullptr || cell_key_ == nullptr || cell_start_ == nullptr ||
      parent_ == nullptr || cell_box_ == nullptr) {
    return Status::capacity_exceeded;
  }
  for (std::uint32_t ring = 0; ring < kRingCount; ++ring) {
    const float tol = detail::ring_tolerance(config, ring);
    inv_cell_[ring] = 1.0F / (tol * kCellScale);
    tol_squared_[ring] = tol * tol;
  }
  initialized_ = true;
  return Status::ok;
}

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// How many sorted points ahead build_cells() prefetches the input point it will gather.
constexpr std::uint32_t kPrefetchAhead = 16;

}  // namespace

bool GridClusterer::all_usual(PointView points, std::uint32_t n, Eigen::Array4f& lo, Eigen::Array4f& hi) const noexcept {
  // Vector min / max ignore NaN, so finiteness is checked apart: v - v is 0 for a finite
  // value and NaN for NaN or an infinity, and a NaN stays in the sum.
  const PointXYZI* const data = points.data();  // n <= points.size()
  // Local accumulators: through the references every step would store and reload (the
  // point loads could alias them), a store-to-load chain per point.
  Eigen::Array4f low = Eigen::Array4f::Constant(kInfinity);
  Eigen::Array4f high = -low;
  Eigen::Array4f nan_sum = Eigen::Array4f::Zero();
  for (std::uint32_t i = 0; i < n; ++i) {
    const Eigen::Array4f v = detail::lanes_of(data[i]);
    low = low.min(v);
    high = high.max(v);
    nan_sum += v - v;
  }
  lo = low;
  hi = high;
  const float limit = config_.max_abs_coordinate_m;
  for (int k = 0; k < 3; ++k) {
    if (!(nan_sum[k] == 0.0F && -lo[k] <= limit && hi[k] <= limit)) return false;
  }
  return true;
}

std::uint32_t GridClusterer::admit_points(PointView points, std::uint32_t n, ClusterStats& stats, Eigen::Array4f& lo,
                                          Eigen::Array4f& hi) noexcept {
  max_ring_ = 0;
  // The usual frame: every point admitted in ring 0 (label_points() labels them all), extents known.
  if (!config_.use_rings && all_usual(points, n, lo, hi)) return n;
  std::uint32_t m = 0;
  const float limit = config_.max_abs_coordinate_m;
  const PointXYZI* const data = points.data();  // n <= points.size(): no per-point bounds check
  Eigen::Array4f low = Eigen::Array4f::Constant(kInfinity);  // locals, as in all_usual()
  Eigen::Array4f high = -low;
  for (std::uint32_t i = 0; i < n; ++i) {
    label_[i] = detail::kNoLabel;
    const PointXYZI& p = data[i];
    // One well-predicted test for the usual point (false for NaN too); admit() counts the rest.
    const bool usual = std::fabs(p.x) <= limit && std::fabs(p.y) <= limit && std::fabs(p.z) <= limit;
    if (!usual && !detail::admit(p, config_, stats)) continue;
    const Eigen::Array4f v = detail::lanes_of(p);
    low = low.min(v);
    high = high.max(v);
    const std::uint32_t ring = detail::ring_of(p, config_);
    max_ring_ = ring > max_ring_ ? ring : max_ring_;
    admitted_ring_[m] = static_cast<std::uint8_t>(ring);
    admitted_index_[m] = i;
    ++m;
  }
  lo = low;
  hi = high;
  return m;
}

void GridClusterer::cell_extent(std::uint32_t n, const Eigen::Array4f& lo, const Eigen::Array4f& hi) noexcept {
  // floor(x * inv_cell) is monotone in x, so the extreme cells of a ring are those of its
  // extreme points; the frame's extremes bound every ring's (the key fields get at most the
  // widths of the validated worst case, and the keys' order is the same).
  KeyLayout& l = layout_;
  l.min_cx = l.min_cy = 0x7FFFFFFF;
  max_cx_ = max_cy_ = -0x7FFFFFFF;
  for (std::uint32_t ring = 0; ring <= max_ring_; ++ring) {
    const float inv = inv_cell_[ring];
    const std::int32_t lo_x = floor_to_int(lo[0] * inv), hi_x = floor_to_int(hi[0] * inv);
    const std::int32_t lo_y = floor_to_int(lo[1] * inv), hi_y = floor_to_int(hi[1] * inv);
    l.min_cx = lo_x < l.min_cx ? lo_x : l.min_cx;
    l.min_cy = lo_y < l.min_cy ? lo_y : l.min_cy;
    max_cx_ = hi_x > max_cx_ ? hi_x : max_cx_;
    max_cy_ = hi_y > max_cy_ ? hi_y : max_cy_;
  }
  // One cell of slack per side: ARMv7 NEON flushes a denormal extreme to zero, which can move
  // its cell by one (every key shifts alike, so the order and the output are unchanged).
  --l.min_cx;
  --l.min_cy;
  ++max_cx_;
  ++max_cy_;
  // Keys take at most 41 bits and n <= kMaxPointsPerFrame <= 2^23: one 64-bit word.
  l.index_bits = bits_for(n);
}

void GridClusterer::make_keys(PointView points, std::uint32_t n, std::uint32_t m) noexcept {
  KeyLayout& l = layout_;
  // Margins: cy - min_cy + 2 +- 2 and cx - min_cx + 2 stay inside their fields.
  const std::uint64_t x_range = static_cast<std::uint64_t>(static_cast<std::int64_t>(max_cx_) - l.min_cx) + 3;
  const std::uint64_t y_range = static_cast<std::uint64_t>(static_cast<std::int64_t>(max_cy_) - l.min_cy) + 5;
  l.y_bits = bits_for(y_range);
  l.ring_shift = l.y_bits + bits_for(x_range);
  const std::uint32_t total = l.ring_shift + bits_for(std::uint64_t{max_ring_} + 1);
  l.passes = (total + kMaxDigitBits - 1) / kMaxDigitBits;
  l.digit_bits = (total + l.passes - 1) / l.passes;
  const std::uint32_t digits = 1U << l.digit_bits;
  const std::uint64_t digit_mask = digits - 1U;
  for (std::uint32_t d = 0; d < l.passes * digits; ++d) histogram_[d] = 0;
  // Locals: the histogram's stores could alias the members (uint32_t), forcing reloads.
  const KeyLayout layout = l;
  // Every point admitted without rings (only the fast path admits all with rings off): the
  // index and ring tables were not written.
  const bool identity = !config_.use_rings && m == n;
  float inv_cell[kRingCount];
  for (std::uint32_t r = 0; r < kRingCount; ++r) inv_cell[r] = inv_cell_[r];
  const PointXYZI* const data = points.data();  // admitted indices are < points.size()
  std::uint64_t* const entries = key_[0];
  std::uint32_t* const histogram = histogram_;
  for (std::uint32_t k = 0; k < m; ++k) {
    // The usual frame needs no index or ring table (a loop-invariant test: unswitched).
    const std::uint32_t i = identity ? k : admitted_index_[k];
    const std::uint32_t ring = identity ? 0U : admitted_ring_[k];
    const PointXYZI& p = data[i];
    const std::int32_t cx = floor_to_int(p.x * inv_cell[ring]);
    const std::int32_t cy = floor_to_int(p.y * inv_cell[ring]);
    const std::uint64_t key = (std::uint64_t{ring} << layout.ring_shift) |
                              (static_cast<std::uint64_t>(cx - layout.min_cx) << layout.y_bits) |
                              static_cast<std::uint64_t>(cy - layout.min_cy + 2);
    entries[k] = (key << layout.index_bits) | i;
    ++histogram[key & digit_mask];  // the next digit is counted by the previous pass's scatter
  }
}

void GridClusterer::sort_keys(std::uint32_t m) noexcept {
  const KeyLayout layout = layout_;  // a local: the histogram's stores could alias members
  const std::uint32_t digits = 1U << layout.digit_bits;
  const std::uint64_t digit_mask = digits - 1U;
  std::uint32_t from = 0;
  for (std::uint32_t pass = 0; pass < layout.passes; ++pass, from ^= 1U) {
    std::uint32_t* offset = histogram_ + pass * digits;
    std::uint32_t sum = 0;
    for (std::uint32_t d = 0; d < digits; ++d) {
      const std::uint32_t count = offset[d];
      offset[d] = sum;
      sum += count;
    }
    const std::uint32_t shift = layout.index_bits + pass * layout.digit_bits;
    const std::uint64_t* in = key_[from];
    std::uint64_t* out = key_[from ^ 1U];
    if (pass + 1 < layout.passes) {
      std::uint32_t* next = offset + digits;
      const std::uint32_t next_shift = shift + layout.digit_bits;
      for (std::uint32_t k = 0; k < m; ++k) {
        const std::uint64_t entry = in[k];
        ++next[(entry >> next_shift) & digit_mask];
        out[offset[(entry >> shift) & digit_mask]++] = entry;
      }
    } else {
      for (std::uint32_t k = 0; k < m; ++k) {
        const std::uint64_t entry = in[k];
        out[offset[(entry >> shift) & digit_mask]++] = entry;
      }
    }
  }
  sorted_ = key_[from];
}

std::uint32_t GridClusterer::build_cells(PointView points, std::uint32_t m) noexcept {
  std::uint32_t cells = 0;
  CellBox box{0.0F, 0.0F, 0.0F, 0.0F};
  const PointXYZI* const data = points.data();  // sorted_ holds admitted indices < n
  const std::uint32_t index_bits = layout_.index_bits;  // a local: the stores could alias it
  const std::uint64_t index_mask = (std::uint64_t{1} << index_bits) - 1U;
  std::uint64_t cell_key = 0;
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint64_t entry = sorted_[k];
    // The gather is in cell order, scattered over the input: ask for a point well ahead
    // (sorted_ has m entries; the last ones prefetch nothing new).
    __builtin_prefetch(&data[sorted_[k + kPrefetchAhead < m ? k + kPrefetchAhead : k] & index_mask]);
    const PointXYZI& p = data[entry & index_mask];
    sorted_xy_[2 * k] = p.x;
    sorted_xy_[2 * k + 1] = p.y;
    const std::uint64_t key = entry >> index_bits;
    if (cells == 0 || key != cell_key) {
      if (cells > 0) cell_box_[cells - 1] = box;
      cell_key = key;
      cell_key_[cells] = key;
      cell_start_[cells] = k;
      parent_[cells] = cells;
      ++cells;
      box = CellBox{p.x, p.y, p.x, p.y};
      continue;
    }
    box.x0 = p.x < box.x0 ? p.x : box.x0;
    box.y0 = p.y < box.y0 ? p.y : box.y0;
    box.x1 = p.x > box.x1 ? p.x : box.x1;
    box.y1 = p.y > box.y1 ? p.y : box.y1;
  }
  if (cells > 0) cell_box_[cells - 1] = box;
  cell_start_[cells] = m;
  return cells;
}

std::uint32_t GridClusterer::find(std::uint32_t cell) noexcept {
  while (parent_[cell] != cell) {
    parent_[cell] = parent_[parent_[cell]];
    cell = parent_[cell];
  }
  return cell;
}

bool GridClusterer::cells_touch(std::uint32_t a, std::uint32_t b, float tol_squared) noexcept {
  const CellBox& ba = cell_box_[a];
  const CellBox& bb = cell_box_[b];
  const float gx = ba.x1 < bb.x0 ? bb.x0 - ba.x1 : (bb.x1 < ba.x0 ? ba.x0 - bb.x1 : 0.0F);
  const float gy = ba.y1 < bb.y0 ? bb.y0 - ba.y1 : (bb.y1 < ba.y0 ? ba.y0 - bb.y1 : 0.0F);
  if (!(gx * gx + gy * gy < tol_squared)) return false;
  const float* pa = sorted_xy_ + 2 * static_cast<std::size_t>(cell_start_[a]);
  const float* pb = sorted_xy_ + 2 * static_cast<std::size_t>(cell_start_[b]);
  const std::uint32_t na = cell_start_[a + 1] - cell_start_[a];
  const std::uint32_t nb = cell_start_[b + 1] - cell_start_[b];
  for (std::uint32_t i = 0; i < na; ++i) {
    const float x = pa[2 * i];
    const float y = pa[2 * i + 1];
    const float dx = gap(x, bb.x0, bb.x1);
    const float dy = gap(y, bb.y0, bb.y1);
    if (!(dx * dx + dy * dy < tol_squared)) continue;  // no point of b can be near this one
    for (std::uint32_t j = 0; j < nb; ++j) {
      ++pair_tests_;
      if (detail::are_neighbours(x, y, pb[2 * j], pb[2 * j + 1], tol_squared)) return true;
    }
  }
  return false;
}

std::uint32_t GridClusterer::connect_pair(std::uint32_t a, std::uint32_t root_a, std::uint32_t b,
                                          float tol_squared) noexcept {
  const std::uint32_t root_b = find(b);
  if (root_a == root_b || !cells_touch(a, b, tol_squared)) return root_a;
  // The larger root goes under the smaller: roots keep the smallest cell id of their component.
  const std::uint32_t root = root_a < root_b ? root_a : root_b;
  parent_[root_a < root_b ? root_b : root_a] = root;
  return root;
}

void GridClusterer::connect_cells(std::uint32_t cells) noexcept {
  // Cell keys ascend, so the first candidate of rows cx + 1 and cx + 2 only moves forward.
  std::uint32_t row_cursor[2] = {0, 0};
  const std::uint64_t row = std::uint64_t{1} << layout_.y_bits;
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint64_t key = cell_key_[c];
    const float tol_squared = tol_squared_[key >> layout_.ring_shift];
    // c's root, kept current through the unions below (each returns the merged root).
    std::uint32_t root = find(c);
    for (std::uint32_t other = c + 1; other < cells && cell_key_[other] <= key + 2; ++other) {
      root = connect_pair(c, root, other, tol_squared);
    }
    for (std::uint32_t dx = 1; dx <= 2; ++dx) {
      const std::uint64_t lo = key + dx * row - 2;
      std::uint32_t other = row_cursor[dx - 1];
      while (other < cells && cell_key_[other] < lo) ++other;
      row_cursor[dx - 1] = other;
      for (; other < cells && cell_key_[other] <= lo + 4; ++other) root = connect_pair(c, root, other, tol_squared);
    }
  }
}

void GridClusterer::label_points(std::uint32_t cells) noexcept {
  // Roots have the smallest id of their component, so one ascending pass flattens the forest.
  const std::uint64_t index_mask = (std::uint64_t{1} << layout_.index_bits) - 1U;  // hoisted: label_ could alias it
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint32_t root = parent_[parent_[c]];
    parent_[c] = root;
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) label_[sorted_[k] & index_mask] = root;
  }
}

Status GridClusterer::cluster(PointView points, ClusterSet& out) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (!out.initialized()) return Status::invalid_argument;
  const std::uint32_t n = detail::begin_frame(points, config_, out);
  ClusterStats& stats = out.mutable_stats();
  pair_tests_ = 0;
  Eigen::Array4f lo, hi;  // x, y, z, intensity range of the admitted points
  const std::uint32_t m = admit_points(points, n, stats, lo, hi);
  std::uint32_t cells = 0;
  if (m > 0) {
    cell_extent(n, lo, hi);
    make_keys(points, n, m);
    sort_keys(m);
    cells = build_cells(points, m);
    connect_cells(cells);
    label_points(cells);
  }
  const Status status = detail::frame_status(stats, assembler_.assemble(points, label_, n, cells, out));
  out.set_status(status);
  return status;
}

}  // namespace otl::cluster

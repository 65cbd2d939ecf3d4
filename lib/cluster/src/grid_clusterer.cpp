#include "otl/cluster/grid_clusterer.hpp"

#include <cmath>

namespace otl::cluster {
namespace {

// Cell side = tolerance * kCellScale: the diagonal is 15/16 of the tolerance, which leaves
// room for the float rounding of x / side (bounded by max_abs_coordinate_m / tolerance <=
// 1e5, see config.cpp), so two points of one cell always satisfy the predicate, and
// neighbours are at most 2 cells apart per axis.
constexpr float kCellScale = 0.70710678F * 15.0F / 16.0F;
// Cells of shared residues the hash is first sized for; it doubles while a frame needs more.
constexpr std::uint32_t kInitialHashCells = 256;

// The 12 forward offsets of the 5x5 neighbourhood: each unordered cell pair once.
constexpr std::int32_t kForward[12][2] = {{0, 1}, {0, 2},  {1, -2}, {1, -1}, {1, 0}, {1, 1},
                                          {1, 2}, {2, -2}, {2, -1}, {2, 0},  {2, 1}, {2, 2}};

/// std::floor(v) as an integer, exact for |v| < 2^31 (here |v| <= 1e5 / kCellScale, see
/// config.cpp): the truncation, minus one where it rounded up.  Without SSE4.1 std::floor
/// is a long bit-manipulation sequence, and it runs twice per point.
std::int32_t floor_to_int(float v) noexcept {
  const auto t = static_cast<std::int32_t>(v);
  return static_cast<float>(t) > v ? t - 1 : t;
}

/// Squared-distance lower bound from (x, y) to a box; every float step is monotone, so it
/// never exceeds the predicate's dx*dx + dy*dy for a point inside the box.
float gap(float v, float lo, float hi) noexcept {
  if (v < lo) return lo - v;
  if (v > hi) return v - hi;
  return 0.0F;
}

}  // namespace

std::uint32_t GridClusterer::residue_bits(const ClusterConfig& config) noexcept {
  std::uint32_t bits = 4;
  while (bits < 8 && (std::size_t{1} << (2 * bits)) < 2 * static_cast<std::size_t>(config.max_input_points)) ++bits;
  return bits;
}

std::size_t GridClusterer::required_bytes(const ClusterConfig& config) noexcept {
  const std::size_t n = config.max_input_points;
  return detail::Assembler::required_bytes(config) + detail::CellHash::required_bytes(n) +
         Arena::bytes_for<std::uint32_t>(n) + Arena::bytes_for<float>(2 * n) + 2 * Arena::bytes_for<std::int32_t>(n) +
         Arena::bytes_for<std::uint8_t>(n) + 3 * Arena::bytes_for<std::uint32_t>(n) + Arena::bytes_for<CellBox>(n) +
         Arena::bytes_for<std::uint32_t>(std::size_t{1} << (2 * residue_bits(config)));
}

Status GridClusterer::init(const ClusterConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  const std::size_t n = config.max_input_points;
  Status status = assembler_.init(config, arena);
  if (status != Status::ok) return status;
  status = hash_.init(arena, n);
  if (status != Status::ok) return status;
  point_cell_ = arena.allocate<std::uint32_t>(n);
  sorted_xy_ = arena.allocate<float>(2 * n);
  cell_x_ = arena.allocate<std::int32_t>(n);
  cell_y_ = arena.allocate<std::int32_t>(n);
  cell_ring_ = arena.allocate<std::uint8_t>(n);
  cell_start_ = arena.allocate<std::uint32_t>(n);
  cell_count_ = arena.allocate<std::uint32_t>(n);
  parent_ = arena.allocate<std::uint32_t>(n);
  cell_box_ = arena.allocate<CellBox>(n);
  residue_bits_ = residue_bits(config);
  const std::size_t residues = std::size_t{1} << (2 * residue_bits_);
  residue_cell_ = arena.allocate<std::uint32_t>(residues);
  if (residue_cell_ == nullptr || point_cell_ == nullptr || sorted_xy_ == nullptr || cell_x_ == nullptr || cell_y_ == nullptr ||
      cell_ring_ == nullptr || cell_start_ == nullptr || cell_count_ == nullptr || parent_ == nullptr ||
      cell_box_ == nullptr) {
    return Status::capacity_exceeded;
  }
  for (std::uint32_t ring = 0; ring < kRingCount; ++ring) {
    const float tol = detail::ring_tolerance(config, ring);
    inv_cell_[ring] = 1.0F / (tol * kCellScale);
    tol_squared_[ring] = tol * tol;
  }
  for (std::size_t r = 0; r < residues; ++r) residue_cell_[r] = kEmptyResidue;
  cells_ = 0;
  initialized_ = true;
  return Status::ok;
}

std::uint32_t GridClusterer::insert_shared(std::uint64_t key, std::uint32_t cell) noexcept {
  if (hash_.should_grow()) {
    hash_.clear_and_grow();
    for (std::uint32_t c = 0; c < cells_; ++c) {
      if (residue_cell_[residue_of(cell_x_[c], cell_y_[c])] == kSharedResidue) {
        hash_.find_or_insert(cell_key(cell_ring_[c], cell_x_[c], cell_y_[c]), c);
      }
    }
  }
  return hash_.find_or_insert(key, cell);  // never full: hash entries <= cells <= capacity
}

std::uint32_t GridClusterer::find_or_create(std::uint32_t ring, std::int32_t cx, std::int32_t cy) noexcept {
  const std::uint32_t r = residue_of(cx, cy);
  const std::uint32_t owner = residue_cell_[r];
  if (owner == kEmptyResidue) {
    residue_cell_[r] = cells_;
    return cells_++;
  }
  if (owner != kSharedResidue) {
    if (is_cell(owner, ring, cx, cy)) return owner;
    residue_cell_[r] = kSharedResidue;  // a second cell: from now on both are in the hash
    insert_shared(cell_key(cell_ring_[owner], cell_x_[owner], cell_y_[owner]), owner);
  }
  const std::uint32_t cell = insert_shared(cell_key(ring, cx, cy), cells_);
  if (cell == cells_) ++cells_;
  return cell;
}

std::uint32_t GridClusterer::build_cells(PointView points, std::uint32_t n, ClusterStats& stats) noexcept {
  // Forget the last frame: O(its cells), not O(table).
  for (std::uint32_t c = 0; c < cells_; ++c) residue_cell_[residue_of(cell_x_[c], cell_y_[c])] = kEmptyResidue;
  cells_ = 0;
  hash_.clear_for(n < kInitialHashCells ? n : kInitialHashCells);
  std::uint64_t last_key = 0;
  std::uint32_t last_cell = detail::CellHash::kNotFound;
  for (std::uint32_t i = 0; i < n; ++i) {
    const PointXYZI& p = points[i];
    if (!detail::admit(p, config_, stats)) {
      point_cell_[i] = detail::kNoLabel;
      continue;
    }
    const std::uint32_t ring = detail::ring_of(p, config_);
    const std::int32_t cx = floor_to_int(p.x * inv_cell_[ring]);
    const std::int32_t cy = floor_to_int(p.y * inv_cell_[ring]);
    // Scans visit neighbouring points in a row: most points fall in the previous one's cell.
    const std::uint64_t key = cell_key(ring, cx, cy);
    const std::uint32_t before = cells_;
    const std::uint32_t cell =
        (key == last_key && last_cell != detail::CellHash::kNotFound) ? last_cell : find_or_create(ring, cx, cy);
    last_key = key;
    last_cell = cell;
    if (cell == before) {
      cell_x_[cell] = cx;
      cell_y_[cell] = cy;
      cell_ring_[cell] = static_cast<std::uint8_t>(ring);
      cell_count_[cell] = 0;
      cell_box_[cell] = CellBox{p.x, p.y, p.x, p.y};
    }
    CellBox& box = cell_box_[cell];
    box.x0 = p.x < box.x0 ? p.x : box.x0;
    box.y0 = p.y < box.y0 ? p.y : box.y0;
    box.x1 = p.x > box.x1 ? p.x : box.x1;
    box.y1 = p.y > box.y1 ? p.y : box.y1;
    ++cell_count_[cell];
    point_cell_[i] = cell;
  }
  return cells_;
}

void GridClusterer::sort_points_by_cell(PointView points, std::uint32_t n, std::uint32_t cells) noexcept {
  std::uint32_t offset = 0;
  for (std::uint32_t c = 0; c < cells; ++c) {
    cell_start_[c] = offset;
    parent_[c] = offset;  // write cursor for the scatter below, reset to c afterwards
    offset += cell_count_[c];
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t cell = point_cell_[i];
    if (cell == detail::kNoLabel) continue;
    const std::uint32_t slot = parent_[cell]++;
    sorted_xy_[2 * slot] = points[i].x;
    sorted_xy_[2 * slot + 1] = points[i].y;
  }
  for (std::uint32_t c = 0; c < cells; ++c) parent_[c] = c;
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
  const std::uint32_t na = cell_count_[a];
  const std::uint32_t nb = cell_count_[b];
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

void GridClusterer::connect_cells(std::uint32_t cells) noexcept {
  for (std::uint32_t c = 0; c < cells; ++c) {
    const std::uint32_t ring = cell_ring_[c];
    for (const auto& offset : kForward) {
      const std::uint32_t other = lookup(ring, cell_x_[c] + offset[0], cell_y_[c] + offset[1]);
      if (other == detail::CellHash::kNotFound) continue;
      const std::uint32_t root_c = find(c);
      const std::uint32_t root_other = find(other);
      if (root_c == root_other || !cells_touch(c, other, tol_squared_[ring])) continue;
      parent_[root_c < root_other ? root_other : root_c] = root_c < root_other ? root_c : root_other;
    }
  }
}

Status GridClusterer::cluster(PointView points, ClusterSet& out) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (!out.initialized()) return Status::invalid_argument;
  const std::uint32_t n = detail::begin_frame(points, config_, out);
  ClusterStats& stats = out.mutable_stats();
  pair_tests_ = 0;
  const std::uint32_t cells = build_cells(points, n, stats);
  sort_points_by_cell(points, n, cells);
  connect_cells(cells);
  // Roots have the smallest id of their component, so one ascending pass flattens the forest.
  for (std::uint32_t c = 0; c < cells; ++c) parent_[c] = parent_[parent_[c]];
  for (std::uint32_t i = 0; i < n; ++i) {
    if (point_cell_[i] != detail::kNoLabel) point_cell_[i] = parent_[point_cell_[i]];
  }
  const Status status = detail::frame_status(stats, assembler_.assemble(points, point_cell_, n, cells, out));
  out.set_status(status);
  return status;
}

}  // namespace otl::cluster

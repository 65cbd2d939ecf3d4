#pragma once
// GridClusterer: Euclidean clustering on the x-y projection with a uniform 2D grid.
//
// Cells have side tolerance * 15 / (16 sqrt 2), so any two points of one cell are
// neighbours: a cell is connected by construction and is the union-find element.  Two
// cells can hold neighbours only if their indices differ by at most 2 per axis; each such
// pair is tested once, skipped when the cells are already in one component, rejected on
// box distance, and stops at the first neighbouring pair.  No heap after init().

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/cluster/detail/assembler.hpp"
#include "otl/cluster/detail/cell_hash.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster {

class GridClusterer {
 public:
  /// Arena bytes init() takes for config.
  static std::size_t required_bytes(const ClusterConfig& config) noexcept;
  /// Bits per axis of the residue table for config (4 .. 8: 2^(2 bits) >= 2 max_input_points).
  static std::uint32_t residue_bits(const ClusterConfig& config) noexcept;
  static constexpr std::uint32_t kEmptyResidue = 0xFFFFFFFFU;
  static constexpr std::uint32_t kSharedResidue = 0xFFFFFFFEU;
  /// The hash key of a cell: ring, then cx and cy in 28 bits each.
  static std::uint64_t cell_key(std::uint32_t ring, std::int32_t cx, std::int32_t cy) noexcept {
    constexpr std::uint64_t kIndexMask = (std::uint64_t{1} << 28) - 1;
    return (std::uint64_t{ring} << 56) | ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) & kIndexMask) << 28) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy)) & kIndexMask);
  }
  /// invalid_config when config does not validate, capacity_exceeded when arena is short.
  Status init(const ClusterConfig& config, Arena& arena) noexcept;
  bool initialized() const noexcept { return initialized_; }
  const ClusterConfig& config() const noexcept { return config_; }

  /// Clusters the first min(points.size(), max_input_points) points into out (see
  /// detail::frame_status for the status).  out must be initialised.
  Status cluster(PointView points, ClusterSet& out) noexcept;

  /// Cell-pair point tests of the last call (work counter for the benchmarks).
  std::uint64_t last_pair_tests() const noexcept { return pair_tests_; }

 private:
  struct CellBox {
    float x0, y0, x1, y1;
  };

  std::uint32_t build_cells(PointView points, std::uint32_t n, ClusterStats& stats) noexcept;
  void sort_points_by_cell(PointView points, std::uint32_t n, std::uint32_t cells) noexcept;
  void connect_cells(std::uint32_t cells) noexcept;
  bool cells_touch(std::uint32_t a, std::uint32_t b, float tol_squared) noexcept;
  std::uint32_t find(std::uint32_t cell) noexcept;
  std::uint32_t residue_of(std::int32_t cx, std::int32_t cy) const noexcept {
    const std::uint32_t mask = (1U << residue_bits_) - 1U;
    return ((static_cast<std::uint32_t>(cx) & mask) << residue_bits_) | (static_cast<std::uint32_t>(cy) & mask);
  }
  bool is_cell(std::uint32_t cell, std::uint32_t ring, std::int32_t cx, std::int32_t cy) const noexcept {
    return cell_x_[cell] == cx && cell_y_[cell] == cy && cell_ring_[cell] == ring;
  }
  /// Cell (ring, cx, cy), or CellHash::kNotFound.  Inline: 12 calls per cell.
  std::uint32_t lookup(std::uint32_t ring, std::int32_t cx, std::int32_t cy) const noexcept {
    const std::uint32_t owner = residue_cell_[residue_of(cx, cy)];
    if (owner == kEmptyResidue) return detail::CellHash::kNotFound;
    if (owner != kSharedResidue) return is_cell(owner, ring, cx, cy) ? owner : detail::CellHash::kNotFound;
    return hash_.find(cell_key(ring, cx, cy));
  }
  /// Cell (ring, cx, cy); a new one (id cells_, fields for the caller to fill) when absent.
  std::uint32_t find_or_create(std::uint32_t ring, std::int32_t cx, std::int32_t cy) noexcept;
  std::uint32_t insert_shared(std::uint64_t key, std::uint32_t cell) noexcept;

  ClusterConfig config_;
  detail::Assembler assembler_;
  // Cells by (cx, cy) modulo 2^residue_bits_ per axis: the cell id when one cell has that
  // residue, kEmptyResidue, or kSharedResidue when several do — only those go into the hash.
  // A frame narrower than 2^residue_bits_ cells (85 m at 0.5 m tolerance, default) needs no
  // hash at all, and neighbouring cells share cache lines.
  std::uint32_t* residue_cell_ = nullptr;
  std::uint32_t residue_bits_ = 0;
  std::uint32_t cells_ = 0;  // of the current (or last) frame
  detail::CellHash hash_;
  float inv_cell_[kRingCount] = {};
  float tol_squared_[kRingCount] = {};
  // Per point: its cell, then its component label.
  std::uint32_t* point_cell_ = nullptr;
  // Per point, in cell order: x, y.
  float* sorted_xy_ = nullptr;
  // Per cell.
  std::int32_t* cell_x_ = nullptr;
  std::int32_t* cell_y_ = nullptr;
  std::uint8_t* cell_ring_ = nullptr;
  std::uint32_t* cell_start_ = nullptr;
  std::uint32_t* cell_count_ = nullptr;
  std::uint32_t* parent_ = nullptr;
  CellBox* cell_box_ = nullptr;
  std::uint64_t pair_tests_ = 0;
  bool initialized_ = false;
};

}  // namespace otl::cluster

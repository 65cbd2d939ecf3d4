#pragma once
// GridClusterer: Euclidean clustering on the x-y projection with a uniform 2D grid.
//
// Cells have side tolerance * 15 / (16 sqrt 2), so any two points of one cell are
// neighbours: a cell is connected by construction and is the union-find element.  The
// admitted points are sorted by cell key (ring, cx, cy) with an LSD radix sort, so cells
// are runs of the sorted points, numbered in key order, and the cells that can hold
// neighbours (indices at most 2 apart per axis) are found by cursors walking the sorted
// cell keys: no hash.  Each such cell pair is tested once, skipped when the cells are
// already in one component, rejected on box distance, and stops at the first neighbouring
// pair.  No heap after init().

#include <cstddef>
#include <cstdint>

#include "otl/cluster/cluster_set.hpp"
#include "otl/cluster/config.hpp"
#include "otl/cluster/detail/assembler.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"

namespace otl::cluster {

class GridClusterer {
 public:
  /// Arena bytes init() takes for config.
  static std::size_t required_bytes(const ClusterConfig& config) noexcept;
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
  /// How a frame's cells map to keys: ring, then cx - min_cx, then cy - min_cy + 2, with a
  /// margin in each field so that the key of (cx + dx, cy + dy), dx in [0, 2], dy in
  /// [-2, 2], is key + dx * 2^y_bits + dy (no carry between fields).
  struct KeyLayout {
    std::int32_t min_cx = 0;
    std::int32_t min_cy = 0;
    std::uint32_t y_bits = 0;
    std::uint32_t ring_shift = 0;  // x_bits + y_bits
    std::uint32_t passes = 0;      // radix passes of digit_bits each
    std::uint32_t digit_bits = 0;
    std::uint32_t index_bits = 0;  // sort entries are key << index_bits | input index
  };
  static constexpr std::uint32_t kMaxDigitBits = 11;
  static constexpr std::uint32_t kMaxPasses = 4;  // keys have at most 3 + 2 * 19 bits (config.cpp bounds)

  /// True when every point is finite and within max_abs_coordinate_m; lo / hi get the range.
  bool all_usual(PointView points, std::uint32_t n, Eigen::Array4f& lo, Eigen::Array4f& hi) const noexcept;
  /// Admits points (all of them on a usual frame without rings, else recording index and
  /// ring of each admitted one); returns the count and their range in lo / hi.
  std::uint32_t admit_points(PointView points, std::uint32_t n, ClusterStats& stats, Eigen::Array4f& lo,
                             Eigen::Array4f& hi) noexcept;
  void cell_extent(std::uint32_t n, const Eigen::Array4f& lo, const Eigen::Array4f& hi) noexcept;
  void make_keys(PointView points, std::uint32_t n, std::uint32_t m) noexcept;
  void sort_keys(std::uint32_t m) noexcept;
  std::uint32_t build_cells(PointView points, std::uint32_t m) noexcept;
  void connect_cells(std::uint32_t cells) noexcept;
  /// Unites cells a (root root_a) and b when they touch; returns a's root after.
  std::uint32_t connect_pair(std::uint32_t a, std::uint32_t root_a, std::uint32_t b, float tol_squared) noexcept;
  bool cells_touch(std::uint32_t a, std::uint32_t b, float tol_squared) noexcept;
  void label_points(std::uint32_t cells) noexcept;
  std::uint32_t find(std::uint32_t cell) noexcept;

  ClusterConfig config_;
  detail::Assembler assembler_;
  float inv_cell_[kRingCount] = {};
  float tol_squared_[kRingCount] = {};
  KeyLayout layout_;
  // Frame extent in cells (cell_extent()) and the highest ring.
  std::int32_t max_cx_ = 0;
  std::int32_t max_cy_ = 0;
  std::uint32_t max_ring_ = 0;
  // Per input point: its component label (or detail::kNoLabel).
  std::uint32_t* label_ = nullptr;
  // Per admitted point: its input index and ring (not written when every point is admitted
  // without rings), and the radix ping-pong of the sort entries, cell key and input index in
  // one word (one store per point and pass).
  std::uint64_t* key_[2] = {nullptr, nullptr};
  std::uint32_t* admitted_index_ = nullptr;
  std::uint8_t* admitted_ring_ = nullptr;
  std::uint64_t* sorted_ = nullptr;  // whichever buffer the sort ended in
  std::uint32_t* histogram_ = nullptr;      // kMaxPasses x 2^kMaxDigitBits
  // Per admitted point, in cell order: x, y.
  float* sorted_xy_ = nullptr;
  // Per cell, in key order: key, first sorted point (cells + 1 entries), union-find parent, box.
  std::uint64_t* cell_key_ = nullptr;
  std::uint32_t* cell_start_ = nullptr;
  std::uint32_t* parent_ = nullptr;
  CellBox* cell_box_ = nullptr;
  std::uint64_t pair_tests_ = 0;
  bool initialized_ = false;
};

}  // namespace otl::cluster

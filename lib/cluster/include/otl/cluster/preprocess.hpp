#pragma once
// Preprocessor: the reference clusterer node's point-cloud preparation (docs/design/cluster.md),
// each step optional: drop non-finite / zero-range / out-of-range points (always), range
// crop, voxel grid (per-voxel mean of x, y, z and intensity), z clip, seeded RANSAC ground
// plane removal with a fixed iteration budget.  No heap after init().

#include <cstddef>
#include <cstdint>

#include "otl/cluster/config.hpp"
#include "otl/cluster/detail/inlier_counter.hpp"
#include "otl/cluster/detail/voxel_grid.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/random.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"

namespace otl::cluster {

/// Per-input-point value of Preprocessor::run()'s origin map for removed points.
constexpr std::uint32_t kRemoved = 0xFFFFFFFFU;

struct PreprocessStats {
  std::uint32_t input_points = 0;
  std::uint32_t over_capacity_points = 0;  ///< beyond max_input_points, or opening a voxel beyond max_voxels: dropped
  std::uint32_t non_finite_points = 0;     ///< a NaN / infinite field
  std::uint32_t zero_range_points = 0;     ///< exactly at the origin (KITTI reader artefact)
  std::uint32_t out_of_range_points = 0;   ///< |coordinate| > max_abs_coordinate_m
  std::uint32_t range_cropped = 0;
  std::uint32_t voxel_merged = 0;          ///< points absorbed into another point's voxel
  std::uint32_t z_clipped = 0;
  std::uint32_t ground_points = 0;
  std::uint32_t output_points = 0;
  bool ground_found = false;
  /// Ground plane n . p + d = 0 as (n.x, n.y, n.z, d), |n| = 1, n.z > 0, when found.
  Vec4f ground_plane = Vec4f::Zero();
};

class Preprocessor {
 public:
  static std::size_t required_bytes(const PreprocessConfig& config) noexcept;
  Status init(const PreprocessConfig& config, Arena& arena) noexcept;
  bool initialized() const noexcept { return initialized_; }
  const PreprocessConfig& config() const noexcept { return config_; }

  /// Writes the kept points to out (cleared first).  origin is empty or has in.size()
  /// elements: origin[i] becomes the index in out of the point input i ended up in (its
  /// voxel), or kRemoved.  Returns ok; capacity_exceeded when in or out is too large /
  /// small (what fits is processed); invalid_argument for a short origin map; empty_input
  /// for an empty input.  Dropped non-finite points are counted, not an error.
  Status run(PointView in, VectorRef<PointXYZI>& out, Span<std::uint32_t> origin) noexcept;
  const PreprocessStats& stats() const noexcept { return stats_; }

 private:
  template <bool kMap>
  void drop_input(const PointXYZI* in, std::size_t n, VectorRef<PointXYZI>& out, std::uint32_t* map) noexcept;
  void count_dropped(const PointXYZI& p) noexcept;
  bool in_range_crop(const PointXYZI& p) const noexcept;
  void voxelize(VectorRef<PointXYZI>& points) noexcept;
  void clip_z(VectorRef<PointXYZI>& points) noexcept;
  void remove_ground(VectorRef<PointXYZI>& points) noexcept;
  bool sample_plane(const VectorRef<PointXYZI>& points, Vec4f& plane) noexcept;
  bool refine_plane(const VectorRef<PointXYZI>& points, Vec4f& plane) const noexcept;
  bool is_inlier(const PointXYZI& p, const Vec4f& plane) const noexcept;
  // The origin map is composed, not rewritten per step: voxel_of_ maps a point after the
  // drops to its voxel, tail_ maps a point after the voxel grid to its current index
  // (compactions compose their step_ maps into it).
  void start_tail(std::size_t n) noexcept;
  void compose_tail() noexcept;
  void finish_origin(std::uint32_t* origin, std::size_t n) const noexcept;

  PreprocessConfig config_;
  PreprocessStats stats_;
  detail::VoxelGrid voxels_;
  detail::InlierCounter inliers_;
  std::uint32_t* voxel_of_ = nullptr;
  std::uint32_t* step_ = nullptr;
  std::uint32_t* tail_ = nullptr;
  std::size_t tail_size_ = 0;
  float min_normal_z_ = 1.0F;
  bool initialized_ = false;
};

namespace detail {
/// cos(x) for |x| <= 1.5 from its Taylor series (only + and *): the same bits everywhere.
float deterministic_cos(float x) noexcept;
/// Plane through three points with a unit normal pointing up (n.z >= 0); false when degenerate.
bool plane_through(const PointXYZI& a, const PointXYZI& b, const PointXYZI& c, Vec4f& plane) noexcept;
/// Three distinct indices in [0, n), n >= 3, from exactly three draws of rng.
void draw_three_distinct(Pcg32& rng, std::uint32_t n, std::uint32_t index[3]) noexcept;
}  // namespace detail

}  // namespace otl::cluster

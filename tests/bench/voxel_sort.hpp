#pragma once
// The sort-based voxelisation issue 21 asked to measure against the voxel table: the same
// output as otl::cluster::detail::VoxelGrid (voxels in order of their first point, sums of
// (p - first) in input order, mean = first + sum * (1 / count)), computed by sorting
// (voxel key, point index) pairs instead of hashing.  Bench only (std::vector buffers sized
// once); otl_bench_preprocess times it beside the table and checks the outputs agree.
//  1. per point the integer voxel indices (the table's exact floor), their per-frame box;
//  2. dense 32-bit key = the indices' offsets in that box, mixed radix (<= 2^32 cells, true
//     for any KITTI sweep at 0.1 m; otherwise the bench says so and skips the variant);
//  3. LSD radix sort of (key << 32 | index), 11-bit digits on the key bits only: stable, so
//     a voxel's points stay in input order and its first element is its first point;
//  4. one pass over the runs: sum and mean per run, the run's first index marked;
//  5. one pass over the input indices: a marked index opens the next voxel id (first-point
//     order); the runs' means and every point's voxel id are scattered to their place.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "otl/core/eigen.hpp"
#include "otl/core/geometry.hpp"

namespace otl::bench {

class SortVoxelGrid {
 public:
  explicit SortVoxelGrid(std::size_t max_points)
      : index_(3 * max_points), items_(max_points), sorted_(max_points), scratch_(max_points), run_of_first_(max_points),
        run_mean_(max_points), run_id_(max_points) {}

  /// false when the frame's voxel box exceeds 2^32 cells (not handled).
  bool apply(const PointXYZI* in, std::uint32_t n, float leaf_m, PointXYZI* out, std::uint32_t* voxel_of,
             std::uint32_t& voxels) {
    const float inv = 1.0F / leaf_m;
    std::int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
    for (std::uint32_t k = 0; k < n; ++k) {
      const float f[3] = {in[k].x * inv, in[k].y * inv, in[k].z * inv};
      for (int a = 0; a < 3; ++a) {
        const auto t = static_cast<std::int32_t>(f[a]);
        const std::int32_t i = t - (f[a] < static_cast<float>(t) ? 1 : 0);
        index_[3 * k + static_cast<std::uint32_t>(a)] = i;
        lo[a] = i < lo[a] ? i : lo[a];
        hi[a] = i > hi[a] ? i : hi[a];
      }
    }
    const std::uint64_t sx = static_cast<std::uint64_t>(hi[0] - lo[0]) + 1;
    const std::uint64_t sy = static_cast<std::uint64_t>(hi[1] - lo[1]) + 1;
    const std::uint64_t sz = static_cast<std::uint64_t>(hi[2] - lo[2]) + 1;
    if (n == 0 || sx * sy * sz > (std::uint64_t{1} << 32)) return false;
    std::uint32_t key_bits = 0;
    while (key_bits < 32 && (std::uint64_t{1} << key_bits) < sx * sy * sz) ++key_bits;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint64_t key = (static_cast<std::uint64_t>(index_[3 * k] - lo[0]) * sy +
                                 static_cast<std::uint64_t>(index_[3 * k + 1] - lo[1])) * sz +
                                static_cast<std::uint64_t>(index_[3 * k + 2] - lo[2]);
      items_[k] = key << 32 | k;
    }
    radix_sort(n, key_bits);
    // Runs of equal keys: sum in input order, mean, first index marked.
    std::fill(run_of_first_.begin(), run_of_first_.begin() + n, kNone);
    std::uint32_t runs = 0;
    for (std::uint32_t b = 0; b < n;) {
      const std::uint64_t key = items_[b] >> 32;
      const auto first = static_cast<std::uint32_t>(items_[b]);
      const PointXYZI& r = in[first];
      Vec4f sum = Vec4f::Zero();
      std::uint32_t e = b;
      for (; e < n && (items_[e] >> 32) == key; ++e) {
        const PointXYZI& p = in[static_cast<std::uint32_t>(items_[e])];
        sum += Vec4f(p.x - r.x, p.y - r.y, p.z - r.z, p.intensity - r.intensity);
      }
      const float k = 1.0F / static_cast<float>(e - b);
      run_mean_[runs] = PointXYZI{r.x + sum.x() * k, r.y + sum.y() * k, r.z + sum.z() * k, r.intensity + sum.w() * k};
      run_of_first_[first] = runs;
      scratch_[runs] = b;  // the run's start in items_
      ++runs;
      b = e;
    }
    // Voxel ids in order of first point.
    std::uint32_t next = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t run = run_of_first_[k];
      if (run == kNone) continue;
      run_id_[run] = next;
      out[next++] = run_mean_[run];
    }
    for (std::uint32_t run = 0; run < runs; ++run) {
      const std::uint64_t key = items_[scratch_[run]] >> 32;
      for (std::uint32_t e = scratch_[run]; e < n && (items_[e] >> 32) == key; ++e) {
        voxel_of[static_cast<std::uint32_t>(items_[e])] = run_id_[run];
      }
    }
    voxels = next;
    return true;
  }

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;
  static constexpr std::uint32_t kDigitBits = 11;

  void radix_sort(std::uint32_t n, std::uint32_t key_bits) {
    std::vector<std::uint64_t>& a = items_;
    std::uint64_t* from = a.data();
    std::uint64_t* to = sorted_.data();
    for (std::uint32_t shift = 32; shift < 32 + key_bits; shift += kDigitBits) {
      std::uint32_t count[1U << kDigitBits] = {};
      for (std::uint32_t k = 0; k < n; ++k) ++count[(from[k] >> shift) & ((1U << kDigitBits) - 1)];
      std::uint32_t sum = 0;
      for (std::uint32_t& c : count) {
        const std::uint32_t here = c;
        c = sum;
        sum += here;
      }
      for (std::uint32_t k = 0; k < n; ++k) to[count[(from[k] >> shift) & ((1U << kDigitBits) - 1)]++] = from[k];
      std::swap(from, to);
    }
    if (from != a.data()) std::memcpy(a.data(), from, n * sizeof(std::uint64_t));
  }

  std::vector<std::int32_t> index_;
  std::vector<std::uint64_t> items_;
  std::vector<std::uint64_t> sorted_;
  std::vector<std::uint32_t> scratch_;
  std::vector<std::uint32_t> run_of_first_;
  std::vector<PointXYZI> run_mean_;
  std::vector<std::uint32_t> run_id_;
};

}  // namespace otl::bench

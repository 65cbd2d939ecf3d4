#include "otl/cluster/detail/voxel_grid.hpp"

#include <cstring>

namespace otl::cluster::detail {
namespace {

constexpr std::uint64_t kVoxelMask = (std::uint64_t{1} << 21) - 1;
// Not CellHash's multiplier: within a bucket the bucket bits are constant, and the table's
// home slot must not depend on them.
constexpr std::uint64_t kBucketMultiplier = 0xFF51AFD7ED558CCDULL;
// Set in the per-point voxel id by the bucket pass on a voxel's first point.
constexpr std::uint32_t kFirstPoint = 0x80000000U;

/// std::floor(f) as an int32 for |f| < 2^31: truncation, minus one below a negative
/// non-integer (above 2^24 every float is an integer and the conversion back is exact).
/// Without SSE4.1 the compiler expands std::floor into ~15 instructions per call.
std::int32_t floor_to_int(float f) noexcept {
  const auto t = static_cast<std::int32_t>(f);
  return t - (f < static_cast<float>(t) ? 1 : 0);
}

/// The voxel key of p, 21 bits per axis: PreprocessConfig::validate() bounds
/// |coordinate| / leaf by 1e6 < 2^20, so two points have the same key iff they have the
/// same integer indices floor(p / leaf).
std::uint64_t voxel_key(const PointXYZI& p, const float (&scale)[4]) noexcept {
  // Four lanes (x, y, z, intensity scaled by 0) so the compiler can vectorise the floors.
  float f[4];
  std::memcpy(f, &p, sizeof f);
  std::int32_t index[4];
  for (int a = 0; a < 4; ++a) index[a] = floor_to_int(f[a] * scale[a]);
  const auto bits = [](std::int32_t i) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) & kVoxelMask; };
  return (bits(index[0]) << 42) | (bits(index[1]) << 21) | bits(index[2]);
}

std::uint32_t bucket_of(std::uint64_t key, std::uint32_t buckets) noexcept {
  return static_cast<std::uint32_t>((key * kBucketMultiplier) >> 56) & (buckets - 1);
}

}  // namespace

std::uint32_t VoxelGrid::bucket_count(std::size_t n) noexcept {
  std::uint32_t buckets = 1;
  while (buckets < kMaxBuckets && static_cast<std::size_t>(buckets) * kPointsPerBucket < n) buckets *= 2;
  return buckets;
}

std::size_t VoxelGrid::required_bytes(std::size_t max_points) noexcept {
  const std::size_t n = max_points;
  return CellHash::required_bytes(n) + Arena::bytes_for<std::uint64_t>(n) + Arena::bytes_for<Entry>(n) +
         2 * Arena::bytes_for<std::uint32_t>(n) + Arena::bytes_for<PointXYZI>(n) + Arena::bytes_for<Vec4f>(n);
}

Status VoxelGrid::init(Arena& arena, std::size_t max_points) noexcept {
  const std::size_t n = max_points;
  if (table_.init(arena, n) != Status::ok) return Status::capacity_exceeded;
  key_ = arena.allocate<std::uint64_t>(n);
  sorted_ = arena.allocate<Entry>(n);
  voxel_ref_ = arena.allocate<PointXYZI>(n);
  voxel_sum_ = arena.allocate<Vec4f>(n);
  voxel_count_ = arena.allocate<std::uint32_t>(n);
  voxel_rank_ = arena.allocate<std::uint32_t>(n);
  if (key_ == nullptr || sorted_ == nullptr || voxel_ref_ == nullptr || voxel_sum_ == nullptr || voxel_count_ == nullptr || voxel_rank_ == nullptr) {
    return Status::capacity_exceeded;
  }
  max_points_ = static_cast<std::uint32_t>(n);
  return Status::ok;
}

void VoxelGrid::partition(const PointXYZI* points, std::uint32_t n, float inv_leaf, std::uint32_t buckets) noexcept {
  const float scale[4] = {inv_leaf, inv_leaf, inv_leaf, 0.0F};
  std::uint32_t count[kMaxBuckets] = {};
  for (std::uint32_t k = 0; k < n; ++k) {
    key_[k] = voxel_key(points[k], scale);
    ++count[bucket_of(key_[k], buckets)];
  }
  std::uint32_t start = 0;
  for (std::uint32_t b = 0; b < buckets; ++b) {
    bucket_start_[b] = start;
    start += count[b];
    count[b] = bucket_start_[b];  // becomes the write cursor
  }
  bucket_start_[buckets] = start;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t at = count[bucket_of(key_[k], buckets)]++;
    sorted_[at] = Entry{points[k], key_[k], k, 0};  // the bucket pass then reads sequentially
  }
}

void VoxelGrid::accumulate_bucket(std::uint32_t begin, std::uint32_t end, std::uint32_t* voxel_of) noexcept {
  table_.clear_for(end - begin);
  std::uint64_t last_key = 0;
  std::uint32_t v = CellHash::kNotFound;
  for (std::uint32_t at = begin; at < end; ++at) {
    const Entry& e = sorted_[at];
    const std::uint32_t k = e.index;
    const PointXYZI& p = e.point;
    if (v == CellHash::kNotFound || e.key != last_key) {  // consecutive scan points share voxels
      last_key = e.key;
      v = table_.find_or_insert(last_key, voxels_);  // never full: a bucket has <= max_points keys
      if (v == voxels_) {
        voxel_ref_[v] = p;
        voxel_sum_[v] = Vec4f::Zero();
        voxel_count_[v] = 1;  // its own p - r is zero
        voxel_of[k] = v | kFirstPoint;
        ++voxels_;
        continue;
      }
    }
    const PointXYZI& r = voxel_ref_[v];
    voxel_sum_[v] += Vec4f(p.x - r.x, p.y - r.y, p.z - r.z, p.intensity - r.intensity);
    ++voxel_count_[v];
    voxel_of[k] = v;
  }
}

void VoxelGrid::write_means(VectorRef<PointXYZI>& points, std::uint32_t* voxel_of) noexcept {
  // Voxels were numbered bucket by bucket; the output keeps the order of first points.
  const auto n = static_cast<std::uint32_t>(points.size());
  std::uint32_t next = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t first = voxel_of[k] >> 31;  // kFirstPoint; branch-free: the flag is random
    const std::uint32_t v = voxel_of[k] & ~kFirstPoint;
    const std::uint32_t rank = first != 0 ? next : voxel_rank_[v];
    voxel_rank_[v] = rank;
    voxel_of[k] = rank;
    next += first;
  }
  for (std::uint32_t v = 0; v < voxels_; ++v) {
    const float inv = 1.0F / static_cast<float>(voxel_count_[v]);
    const PointXYZI& r = voxel_ref_[v];
    const Vec4f& s = voxel_sum_[v];
    points[voxel_rank_[v]] =
        PointXYZI{r.x + s.x() * inv, r.y + s.y() * inv, r.z + s.z() * inv, r.intensity + s.w() * inv};
  }
  points.resize(voxels_);
}

std::uint32_t VoxelGrid::apply(VectorRef<PointXYZI>& points, float leaf_m, std::uint32_t* remap) noexcept {
  voxels_ = 0;
  if (points.size() > max_points_) points.resize(max_points_);  // the Preprocessor never passes more
  const std::uint32_t buckets = bucket_count(points.size());
  partition(points.data(), static_cast<std::uint32_t>(points.size()), 1.0F / leaf_m, buckets);
  for (std::uint32_t b = 0; b < buckets; ++b) accumulate_bucket(bucket_start_[b], bucket_start_[b + 1], remap);
  write_means(points, remap);
  return voxels_;
}

}  // namespace otl::cluster::detail

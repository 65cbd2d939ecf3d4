#include "otl/cluster/preprocess.hpp"

#include <cmath>

#include "otl/core/random.hpp"

namespace otl::cluster {
namespace detail {

float deterministic_cos(float x) noexcept {
  // Terms up to x^16 / 16!: below 1e-9 for |x| <= 1.5.
  const float x2 = x * x;
  float term = 1.0F;
  float sum = 1.0F;
  for (int k = 1; k <= 8; ++k) {
    term *= -x2 / static_cast<float>((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}

}  // namespace detail

namespace {

bool within(float v, float limit) noexcept { return v <= limit && v >= -limit; }

/// Keeps the points for which keep(p) holds, in order; remap[k] = new index or kRemoved.
template <class Keep>
std::uint32_t compact(VectorRef<PointXYZI>& points, std::uint32_t* remap, Keep&& keep) noexcept {
  std::uint32_t write = 0;
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!keep(points[k])) {
      remap[k] = kRemoved;
      continue;
    }
    remap[k] = write;
    points[write++] = points[k];
  }
  const auto removed = static_cast<std::uint32_t>(n - write);
  points.resize(write);
  return removed;
}

}  // namespace

std::size_t Preprocessor::required_bytes(const PreprocessConfig& config) noexcept {
  const std::size_t n = config.max_input_points;
  return detail::VoxelGrid::required_bytes(n) + Arena::bytes_for<std::uint32_t>(n);
}

Status Preprocessor::init(const PreprocessConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  const std::size_t n = config.max_input_points;
  if (voxels_.init(arena, n) != Status::ok) return Status::capacity_exceeded;
  remap_ = arena.allocate<std::uint32_t>(n);
  if (remap_ == nullptr) return Status::capacity_exceeded;
  min_normal_z_ = detail::deterministic_cos(config.ground_max_tilt_rad);
  initialized_ = true;
  return Status::ok;
}

bool Preprocessor::in_range_crop(const PointXYZI& p) const noexcept {
  if (!config_.range_crop) return true;
  const float range = std::sqrt(p.x * p.x + p.y * p.y);
  return range > config_.min_range_m && range < config_.max_range_m;
}

bool Preprocessor::keep_input_point(const PointXYZI& p) noexcept {
  // Fast path, taken by nearly every point: within() is false for NaN and infinities, and
  // x - x == 0 only for a finite x, so passing these tests means no drop counter applies.
  const float limit = config_.max_abs_coordinate_m;
  if (within(p.x, limit) && within(p.y, limit) && within(p.z, limit) && p.intensity - p.intensity == 0.0F &&
      !(p.x == 0.0F && p.y == 0.0F && p.z == 0.0F)) {
    if (in_range_crop(p)) return true;
    ++stats_.range_cropped;
    return false;
  }
  if (!is_finite(p)) {
    ++stats_.non_finite_points;
  } else if (p.x == 0.0F && p.y == 0.0F && p.z == 0.0F) {
    ++stats_.zero_range_points;
  } else {
    ++stats_.out_of_range_points;
  }
  return false;
}

void Preprocessor::apply_remap(std::uint32_t* origin, std::size_t n) const noexcept {
  if (origin == nullptr) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (origin[i] != kRemoved) origin[i] = remap_[origin[i]];
  }
}

void Preprocessor::voxelize(VectorRef<PointXYZI>& points) noexcept {
  const std::size_t n = points.size();
  const std::uint32_t count = voxels_.apply(points, config_.voxel_leaf_m, remap_);
  stats_.voxel_merged = static_cast<std::uint32_t>(n - count);
}

void Preprocessor::clip_z(VectorRef<PointXYZI>& points) noexcept {
  const float lo = config_.z_min_m;
  const float hi = config_.z_max_m;
  stats_.z_clipped = compact(points, remap_, [lo, hi](const PointXYZI& p) { return p.z >= lo && p.z <= hi; });
}

bool Preprocessor::is_inlier(const PointXYZI& p, const Vec4f& plane) const noexcept {
  const float distance = plane.x() * p.x + plane.y() * p.y + plane.z() * p.z + plane.w();
  return std::fabs(distance) < config_.ground_distance_m;
}

std::uint32_t Preprocessor::count_inliers(const VectorRef<PointXYZI>& points, const Vec4f& plane) const noexcept {
  std::uint32_t inliers = 0;
  for (const PointXYZI& p : points) inliers += is_inlier(p, plane) ? 1U : 0U;
  return inliers;
}

namespace {

/// Plane through three points with a unit normal pointing up; false when degenerate.
bool plane_through(const PointXYZI& a, const PointXYZI& b, const PointXYZI& c, Vec4f& plane) noexcept {
  const Vec3f u(b.x - a.x, b.y - a.y, b.z - a.z);
  const Vec3f v(c.x - a.x, c.y - a.y, c.z - a.z);
  Vec3f n = u.cross(v);
  const float norm = n.norm();
  if (!(norm > 1e-12F)) return false;
  n /= norm;
  if (n.z() < 0.0F) n = -n;
  plane = Vec4f(n.x(), n.y(), n.z(), -(n.x() * a.x + n.y() * a.y + n.z() * a.z));
  return true;
}

}  // namespace

bool Preprocessor::refine_plane(const VectorRef<PointXYZI>& points, Vec4f& plane) const noexcept {
  // Least squares z = alpha x + beta y + gamma over the inliers, centred for conditioning;
  // only + - * / and sqrt, so every platform refines to the same bits.
  Vec3f mean = Vec3f::Zero();
  std::uint32_t count = 0;
  const PointXYZI* ref = nullptr;
  for (const PointXYZI& p : points) {
    if (!is_inlier(p, plane)) continue;
    if (ref == nullptr) ref = &p;
    mean += Vec3f(p.x - ref->x, p.y - ref->y, p.z - ref->z);
    ++count;
  }
  if (count < 3 || ref == nullptr) return false;
  mean /= static_cast<float>(count);
  mean += Vec3f(ref->x, ref->y, ref->z);
  float sxx = 0.0F, sxy = 0.0F, syy = 0.0F, sxz = 0.0F, syz = 0.0F;
  for (const PointXYZI& p : points) {
    if (!is_inlier(p, plane)) continue;
    const float dx = p.x - mean.x(), dy = p.y - mean.y(), dz = p.z - mean.z();
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    sxz += dx * dz;
    syz += dy * dz;
  }
  const float det = sxx * syy - sxy * sxy;
  if (!(det > 1e-12F * (sxx * syy + 1e-30F))) return false;
  const float alpha = (sxz * syy - syz * sxy) / det;
  const float beta = (syz * sxx - sxz * sxy) / det;
  const float norm = std::sqrt(alpha * alpha + beta * beta + 1.0F);
  const Vec3f n(-alpha / norm, -beta / norm, 1.0F / norm);
  plane = Vec4f(n.x(), n.y(), n.z(), -(n.x() * mean.x() + n.y() * mean.y() + n.z() * mean.z()));
  return true;
}

void Preprocessor::remove_ground(VectorRef<PointXYZI>& points) noexcept {
  const auto n = static_cast<std::uint32_t>(points.size());
  if (n < 3) return;
  Pcg32 rng(config_.ground_seed);
  Vec4f best = Vec4f::Zero();
  std::uint32_t best_inliers = 0;
  for (std::uint32_t it = 0; it < config_.ground_iterations; ++it) {
    // Three distinct indices without rejection loops: a fixed number of draws per iteration.
    const std::uint32_t i = rng.uniform_u32(n);
    std::uint32_t j = rng.uniform_u32(n - 1);
    j += j >= i ? 1U : 0U;
    const std::uint32_t lo = i < j ? i : j, hi = i < j ? j : i;
    std::uint32_t k = rng.uniform_u32(n - 2);
    k += k >= lo ? 1U : 0U;
    k += k >= hi ? 1U : 0U;
    Vec4f plane;
    if (!plane_through(points[i], points[j], points[k], plane) || plane.z() < min_normal_z_) continue;
    const std::uint32_t inliers = count_inliers(points, plane);
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = plane;
    }
  }
  if (best_inliers == 0) return;
  if (config_.ground_refine) refine_plane(points, best);
  stats_.ground_found = true;
  stats_.ground_plane = best;
  stats_.ground_points = compact(points, remap_, [this, &best](const PointXYZI& p) { return !is_inlier(p, best); });
}

Status Preprocessor::run(PointView in, VectorRef<PointXYZI>& out, Span<std::uint32_t> origin) noexcept {
  if (!initialized_) return Status::not_initialized;
  if (!origin.empty() && origin.size() < in.size()) return Status::invalid_argument;
  stats_ = PreprocessStats{};
  out.clear();
  std::uint32_t* map = origin.empty() ? nullptr : origin.data();
  const std::size_t limit = config_.max_input_points < out.capacity() ? config_.max_input_points : out.capacity();
  const std::size_t used = in.size() < limit ? in.size() : limit;
  stats_.input_points = static_cast<std::uint32_t>(in.size());
  stats_.over_capacity_points = static_cast<std::uint32_t>(in.size() - used);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const bool keep = i < used && keep_input_point(in[i]);
    if (keep) out.push_back(in[i]);
    if (map != nullptr) map[i] = keep ? static_cast<std::uint32_t>(out.size() - 1) : kRemoved;
  }
  if (config_.voxel_grid) {
    voxelize(out);
    apply_remap(map, in.size());
  }
  if (config_.z_clip) {
    clip_z(out);
    apply_remap(map, in.size());
  }
  if (config_.remove_ground) {
    remove_ground(out);
    if (stats_.ground_found) apply_remap(map, in.size());
  }
  stats_.output_points = static_cast<std::uint32_t>(out.size());
  if (stats_.over_capacity_points > 0) return Status::capacity_exceeded;
  return in.empty() ? Status::empty_input : Status::ok;
}

}  // namespace otl::cluster

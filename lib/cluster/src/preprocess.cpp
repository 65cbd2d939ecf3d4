#include "otl/cluster/preprocess.hpp"

#include <cmath>
#include <cstring>
#include <limits>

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

void draw_three_distinct(Pcg32& rng, std::uint32_t n, std::uint32_t index[3]) noexcept {
  // Exactly three draws, no rejection loop: a fixed number of draws per iteration.
  const std::uint32_t i = rng.uniform_u32(n);
  std::uint32_t j = rng.uniform_u32(n - 1);
  j += j >= i ? 1U : 0U;
  const std::uint32_t lo = i < j ? i : j, hi = i < j ? j : i;
  std::uint32_t k = rng.uniform_u32(n - 2);
  k += k >= lo ? 1U : 0U;
  k += k >= hi ? 1U : 0U;
  index[0] = i;
  index[1] = j;
  index[2] = k;
}

}  // namespace detail

namespace {

/// The smallest float s >= 0 with sqrt(s) > m (strict) or sqrt(s) >= m.  sqrt is correctly
/// rounded (IEEE 754), hence non-decreasing in s, so "sqrt(s) > m" holds exactly for the s at
/// or above this threshold: the range crop compares squares instead of taking a root per
/// point, with the same result bit for bit.  m * m is within an ulp or two of the answer.
float first_square_with_root_above(float m, bool strict) noexcept {
  const auto above = [m, strict](float s) { return strict ? std::sqrt(s) > m : std::sqrt(s) >= m; };
  float s = m * m;
  while (s > 0.0F && above(s)) s = std::nextafter(s, 0.0F);
  while (!above(s)) s = std::nextafter(s, std::numeric_limits<float>::infinity());
  return s;
}


/// True iff p is subject to none of the always-on drops (finite, not at the origin, every
/// |coordinate| <= the limit), on the bits without branches: for non-negative floats the
/// bit patterns order like the values, and NaN and infinities lie above every finite limit.
/// Nearly every point passes; count_dropped() then sorts out the rare rest.
bool passes_drops(const PointXYZI& p, std::uint32_t limit_bits) noexcept {
  constexpr std::uint32_t kAbs = 0x7FFFFFFFU;
  constexpr std::uint32_t kInfinity = 0x7F800000U;
  std::uint32_t b[4];
  std::memcpy(b, &p, sizeof b);
  const bool within = ((b[0] & kAbs) <= limit_bits) & ((b[1] & kAbs) <= limit_bits) & ((b[2] & kAbs) <= limit_bits);
  const bool finite_intensity = (b[3] & kAbs) < kInfinity;
  const bool off_origin = ((b[0] | b[1] | b[2]) & kAbs) != 0;
  return within & finite_intensity & off_origin;
}

/// Keeps the points for which keep(p) holds, in order; remap[k] = new index or kRemoved.
/// Without a branch on keep(p): the kept share is often near one half (ground removal), where
/// a branch mispredicts every other point; the write to points[write] is harmless when the
/// point is not kept (write <= k, the slot is overwritten or beyond the new size).
template <class Keep>
std::uint32_t compact(VectorRef<PointXYZI>& points, std::uint32_t* remap, Keep&& keep) noexcept {
  std::uint32_t write = 0;
  const std::size_t n = points.size();
  PointXYZI* data = points.data();
  for (std::size_t k = 0; k < n; ++k) {
    const PointXYZI p = data[k];
    const bool kept = keep(p);
    data[write] = p;
    remap[k] = kept ? write : kRemoved;
    write += kept ? 1U : 0U;
  }
  const auto removed = static_cast<std::uint32_t>(n - write);
  points.resize(write);
  return removed;
}

/// Streaming chunk of the fused drop + crop + voxel pass (a stack buffer: 1 KiB).
constexpr std::uint32_t kFilterChunk = 64;

}  // namespace

std::size_t Preprocessor::required_bytes(const PreprocessConfig& config) noexcept {
  Preprocessor probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(config, arena); });
}

Status Preprocessor::init(const PreprocessConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  config_ = config;
  const std::size_t n = config.max_input_points;
  const std::size_t v = config.cloud_capacity();
  if (voxels_.init(arena, v) != Status::ok || inliers_.init(arena, v) != Status::ok) return Status::capacity_exceeded;
  voxel_of_ = arena.allocate<std::uint32_t>(n);
  step_ = arena.allocate<std::uint32_t>(v);
  tail_ = arena.allocate<std::uint32_t>(v);
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (voxel_of_ == nullptr || step_ == nullptr || tail_ == nullptr) return Status::capacity_exceeded;
  min_normal_z_ = detail::deterministic_cos(config.ground_max_tilt_rad);
  min_square_ = first_square_with_root_above(config.min_range_m, true);
  max_square_ = first_square_with_root_above(config.max_range_m, false);
  initialized_ = true;
  return Status::ok;
}

bool Preprocessor::in_range_crop(const PointXYZI& p) const noexcept {
  if (!config_.range_crop) return true;
  // min < sqrt(s) < max as min_square <= s < max_square (see init()): the same decision.
  const float s = p.x * p.x + p.y * p.y;
  return (s >= min_square_) & (s < max_square_);
}

void Preprocessor::count_dropped(const PointXYZI& p) noexcept {
  if (!is_finite(p)) {
    ++stats_.non_finite_points;
  } else if (p.x == 0.0F && p.y == 0.0F && p.z == 0.0F) {
    ++stats_.zero_range_points;
  } else {
    ++stats_.out_of_range_points;
  }
}

inline bool Preprocessor::keep_input(const PointXYZI& p, std::uint32_t limit_bits) noexcept {
  const bool drop = !passes_drops(p, limit_bits);
  if (!drop && in_range_crop(p)) return true;  // nearly every point: a short inlined test
  count_removed(p, drop);
  return false;
}

void Preprocessor::count_removed(const PointXYZI& p, bool dropped) noexcept {
  if (dropped) {
    count_dropped(p);
  } else {
    ++stats_.range_cropped;
  }
}

std::uint32_t Preprocessor::limit_bits() const noexcept {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &config_.max_abs_coordinate_m, sizeof bits);
  return bits;
}

template <bool kMap>
void Preprocessor::drop_input(const PointXYZI* in, std::size_t n, VectorRef<PointXYZI>& out,
                              std::uint32_t* map) noexcept {
  const std::uint32_t limit = limit_bits();
  for (std::size_t i = 0; i < n; ++i) {
    const PointXYZI& p = in[i];
    const bool keep = keep_input(p, limit);
    if (kMap) map[i] = keep ? static_cast<std::uint32_t>(out.size()) : kRemoved;
    if (keep) out.push_back(p);
  }
}

template <bool kMap>
void Preprocessor::drop_into_voxels(const PointXYZI* in, std::size_t n, VectorRef<PointXYZI>& out,
                                    std::uint32_t* map) noexcept {
  // The drops and the crop feed the voxel grid 64 kept points at a time from a stack
  // buffer, so the filtered cloud is never written out and read back (1.9 MB a sweep);
  // the points, their order and the grid's arithmetic are those of the unfused chain.
  const std::uint32_t limit = limit_bits();
  voxels_.begin(n, config_.voxel_leaf_m);
  PointXYZI chunk[kFilterChunk];
  std::uint32_t kept = 0;
  for (std::size_t begin = 0; begin < n; begin += kFilterChunk) {
    const std::size_t end = n - begin < kFilterChunk ? n : begin + kFilterChunk;
    std::uint32_t m = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const PointXYZI& p = in[i];
      const bool keep = keep_input(p, limit);
      if (kMap) map[i] = keep ? kept + m : kRemoved;
      chunk[m] = p;
      m += keep ? 1U : 0U;
    }
    voxels_.add(chunk, m, voxel_of_ + kept);
    kept += m;
  }
  const std::uint32_t count = voxels_.voxels();
  out.resize(count);
  voxels_.finish(out.data());
  stats_.over_capacity_points += voxels_.last_refused();
  stats_.voxel_merged = kept - count - voxels_.last_refused();
}

void Preprocessor::start_tail(std::size_t n) noexcept {
  for (std::size_t k = 0; k < n; ++k) tail_[k] = static_cast<std::uint32_t>(k);
  tail_size_ = n;
}

void Preprocessor::compose_tail() noexcept {
  for (std::size_t k = 0; k < tail_size_; ++k) {
    if (tail_[k] != kRemoved) tail_[k] = step_[tail_[k]];
  }
}

void Preprocessor::finish_origin(std::uint32_t* origin, std::size_t n) const noexcept {
  // origin[i] is the index of input i after the drops; one pass through the voxel map and
  // the composed compactions (rather than one pass over the input per step).
  const std::uint32_t* voxel_of = config_.voxel_grid ? voxel_of_ : nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t j = origin[i];
    if (j == kRemoved) continue;
    const std::uint32_t v = voxel_of != nullptr ? voxel_of[j] : j;
    origin[i] = v != kRemoved ? tail_[v] : kRemoved;
  }
}

void Preprocessor::clip_z(VectorRef<PointXYZI>& points) noexcept {
  const float lo = config_.z_min_m;
  const float hi = config_.z_max_m;
  stats_.z_clipped = compact(points, step_, [lo, hi](const PointXYZI& p) { return p.z >= lo && p.z <= hi; });
  compose_tail();
}

bool Preprocessor::is_inlier(const PointXYZI& p, const Vec4f& plane) const noexcept {
  const float distance = plane.x() * p.x + plane.y() * p.y + plane.z() * p.z + plane.w();
  return std::fabs(distance) < config_.ground_distance_m;
}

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
  inliers_.prepare(points);
  Pcg32 rng(config_.ground_seed);
  Vec4f best = Vec4f::Zero();
  std::uint32_t best_inliers = 0;
  for (std::uint32_t it = 0; it < config_.ground_iterations; ++it) {
    std::uint32_t index[3];
    detail::draw_three_distinct(rng, n, index);
    Vec4f plane;
    if (!detail::plane_through(points[index[0]], points[index[1]], points[index[2]], plane) ||
        plane.z() < min_normal_z_) {
      continue;
    }
    const std::uint32_t inliers = inliers_.count(plane, config_.ground_distance_m, best_inliers);
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = plane;
    }
  }
  if (best_inliers == 0) return;
  if (config_.ground_refine) refine_plane(points, best);
  stats_.ground_found = true;
  stats_.ground_plane = best;
  stats_.ground_points = compact(points, step_, [this, &best](const PointXYZI& p) { return !is_inlier(p, best); });
  compose_tail();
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
  if (map != nullptr) {
    if (config_.voxel_grid) {
      drop_into_voxels<true>(in.data(), used, out, map);
    } else {
      drop_input<true>(in.data(), used, out, map);
    }
    for (std::size_t i = used; i < in.size(); ++i) map[i] = kRemoved;
  } else if (config_.voxel_grid) {
    drop_into_voxels<false>(in.data(), used, out, map);
  } else {
    drop_input<false>(in.data(), used, out, map);
  }
  start_tail(out.size());
  if (config_.z_clip) clip_z(out);
  if (config_.remove_ground) remove_ground(out);
  if (map != nullptr) finish_origin(map, used);
  stats_.output_points = static_cast<std::uint32_t>(out.size());
  if (stats_.over_capacity_points > 0) return Status::capacity_exceeded;
  return in.empty() ? Status::empty_input : Status::ok;
}

}  // namespace otl::cluster

#include "otl/synth/lidar.hpp"

#include <algorithm>
#include <cmath>

#include "otl/core/det_math.hpp"
#include "otl/synth/det_trig.hpp"

namespace otl::synth {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kBinWidth = kTwoPi / LidarModel::kAzimuthBins;

/// Reflectance as KITTI stores it: [0, 0.99] in steps of 0.01.
float quantize_reflectance(double r) noexcept {
  if (r < 0.0) r = 0.0;
  if (r > 0.99) r = 0.99;
  return static_cast<float>(std::floor(r * 100.0 + 0.5) / 100.0);
}

int bin_of(double azimuth) noexcept {
  const auto b = static_cast<int>(std::floor((azimuth + kPi) / kBinWidth));
  return ((b % LidarModel::kAzimuthBins) + LidarModel::kAzimuthBins) % LidarModel::kAzimuthBins;
}

}  // namespace

NormalTable::NormalTable() : table_(65536) {
  for (std::size_t i = 0; i < table_.size(); ++i) {
    table_[i] = quantile((static_cast<double>(i) + 0.5) / static_cast<double>(table_.size()));
  }
}

double NormalTable::quantile(double p) noexcept {
  // P. J. Acklam's algorithm (relative error < 1.15e-9), coefficients as published.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  if (p < kLow) return tail(std::sqrt(-2.0 * det_log(p)));
  if (p > 1.0 - kLow) return -tail(std::sqrt(-2.0 * det_log(1.0 - p)));
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

void SensorPose::to_world(double px, double py, double pz, double& wx, double& wy, double& wz) const noexcept {
  wx = x + cos_yaw * px - sin_yaw * py;
  wy = y + sin_yaw * px + cos_yaw * py;
  wz = z + pz;
}

void SensorPose::to_sensor(double wx, double wy, double wz, double& px, double& py, double& pz) const noexcept {
  const double dx = wx - x;
  const double dy = wy - y;
  px = cos_yaw * dx + sin_yaw * dy;
  py = -sin_yaw * dx + cos_yaw * dy;
  pz = wz - z;
}

Primitive to_sensor_frame(const Primitive& p, const SensorPose& pose) noexcept {
  Primitive out = p;
  double z = 0.0;
  pose.to_sensor(p.cx, p.cy, 0.0, out.cx, out.cy, z);
  out.z0 = p.z0 - pose.z;
  out.z1 = p.z1 - pose.z;
  // yaw' = yaw - ego yaw
  out.cos_yaw = p.cos_yaw * pose.cos_yaw + p.sin_yaw * pose.sin_yaw;
  out.sin_yaw = p.sin_yaw * pose.cos_yaw - p.cos_yaw * pose.sin_yaw;
  return out;
}

void Sweep::clear() noexcept {
  points.clear();
  owners.clear();
  rays = 0;
  dropped = 0;
}

LidarModel::LidarModel(const SensorConfig& config) : config_(config) {
  // Two blocks like the HDL-64E: the upper half evenly from top to split, the lower half
  // from half a step below the split down to the bottom.
  const int beams = config.beams;
  const int upper = beams / 2;
  const int lower = beams - upper;
  for (int i = 0; i < upper; ++i) {
    const double f = upper > 1 ? static_cast<double>(i) / static_cast<double>(upper - 1) : 0.0;
    elevations_.push_back(config.elevation_top_deg + f * (config.elevation_split_deg - config.elevation_top_deg));
  }
  const double lower_top = config.elevation_split_deg - 0.5;
  for (int i = 0; i < lower; ++i) {
    const double f = lower > 1 ? static_cast<double>(i) / static_cast<double>(lower - 1) : 0.0;
    elevations_.push_back(lower_top + f * (config.elevation_bottom_deg - lower_top));
  }
  for (double& e : elevations_) {
    e = deg_to_rad(e);
    beam_cos_.push_back(det_cos(e));
    beam_sin_.push_back(det_sin(e));
  }
  const auto columns = static_cast<int>(std::floor(360.0 / config.azimuth_step_deg + 0.5));
  for (int j = 0; j < columns; ++j) {
    const double azimuth = -kPi + kTwoPi * static_cast<double>(j) / static_cast<double>(columns);
    column_cos_.push_back(det_cos(azimuth));
    column_sin_.push_back(det_sin(azimuth));
    column_bin_.push_back(static_cast<int>(static_cast<long long>(j) * kAzimuthBins / columns));
  }
}

void LidarModel::bin_primitives(const std::vector<Primitive>& primitives) {
  if (!accelerated_) {  // one list holding everything, in index order, no early exit
    near_distance_.assign(primitives.size(), 0.0);
    bin_items_.resize(primitives.size());
    for (std::size_t i = 0; i < primitives.size(); ++i) bin_items_[i] = static_cast<std::uint32_t>(i);
    return;
  }
  // Azimuth interval of each footprint (libm atan2 is fine here: the interval is widened
  // by a bin on each side, so last-bit differences never change which rays test it).
  const std::size_t n = primitives.size();
  near_distance_.assign(n, 0.0);
  std::vector<std::pair<int, int>> ranges(n, {0, -1});
  std::vector<std::uint32_t> counts(kAzimuthBins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Primitive& p = primitives[i];
    const double distance = std::sqrt(p.cx * p.cx + p.cy * p.cy);
    const double radius = p.footprint_radius();
    near_distance_[i] = std::max(0.0, distance - radius);
    if (near_distance_[i] > config_.max_range_m) continue;
    if (distance < radius + 0.5) {
      ranges[i] = {0, kAzimuthBins - 1};
    } else {
      const double centre = std::atan2(p.cy, p.cx);
      const double hl = p.kind == Primitive::Kind::box ? p.half_length : p.radius;
      const double hw = p.kind == Primitive::Kind::box ? p.half_width : p.radius;
      const double c = p.kind == Primitive::Kind::box ? p.cos_yaw : 1.0;
      const double s = p.kind == Primitive::Kind::box ? p.sin_yaw : 0.0;
      double lo = 0.0, hi = 0.0;
      for (int k = 0; k < 4; ++k) {
        const double a = (k & 1) ? hl : -hl;
        const double b = (k & 2) ? hw : -hw;
        const double d = std::remainder(std::atan2(p.cy + a * s + b * c, p.cx + a * c - b * s) - centre, kTwoPi);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      if (hi - lo > kPi) {
        ranges[i] = {0, kAzimuthBins - 1};
      } else {
        ranges[i] = {bin_of(centre + lo) - 1, bin_of(centre + lo) - 1 +
                                                  static_cast<int>(std::ceil((hi - lo) / kBinWidth)) + 2};
      }
    }
    const int span = std::min(kAzimuthBins - 1, ranges[i].second - ranges[i].first);
    ranges[i].second = ranges[i].first + span;
    for (int b = ranges[i].first; b <= ranges[i].second; ++b) ++counts[static_cast<std::size_t>((b + kAzimuthBins) % kAzimuthBins) + 1];
  }
  bin_start_.assign(kAzimuthBins + 1, 0);
  for (int b = 0; b < kAzimuthBins; ++b) bin_start_[static_cast<std::size_t>(b) + 1] = bin_start_[static_cast<std::size_t>(b)] + counts[static_cast<std::size_t>(b) + 1];
  bin_items_.assign(bin_start_.back(), 0);
  std::vector<std::uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (int b = ranges[i].first; b <= ranges[i].second; ++b) {
      const auto bin = static_cast<std::size_t>((b + kAzimuthBins) % kAzimuthBins);
      bin_items_[fill[bin]++] = static_cast<std::uint32_t>(i);
    }
  }
  // Near to far inside each bin (ties by index: a total order, so the result is unique).
  for (int b = 0; b < kAzimuthBins; ++b) {
    auto first = bin_items_.begin() + static_cast<std::ptrdiff_t>(bin_start_[static_cast<std::size_t>(b)]);
    auto last = bin_items_.begin() + static_cast<std::ptrdiff_t>(bin_start_[static_cast<std::size_t>(b) + 1]);
    std::sort(first, last, [this](std::uint32_t a, std::uint32_t c) {
      return near_distance_[a] < near_distance_[c] || (near_distance_[a] == near_distance_[c] && a < c);
    });
  }
}

bool LidarModel::ground_hit(const Ground& ground, const SensorPose& pose, const Ray& ray, double t_max,
                            double& t) const noexcept {
  // Solve  z_s + t dz = slope (x_s + t wdx) + bumps(x, y)  by fixed-point on the bumps
  // (they are centimetres over metres, so three rounds converge far below the noise).
  const double wdx = pose.cos_yaw * ray.dx - pose.sin_yaw * ray.dy;
  const double wdy = pose.sin_yaw * ray.dx + pose.cos_yaw * ray.dy;
  const double denominator = ray.dz - ground.slope * wdx;
  if (denominator >= -1e-9) return false;
  // Round 0 ignores the bumps; two evaluations of the height field follow.
  double bumps = 0.0;
  double tt = 0.0;
  // Bumps move the hit by at most amplitude / |denominator|: skip them when even the
  // nearest possible ground hit is behind what the ray already hit.
  const double plane_t = (ground.slope * pose.x - pose.z) / denominator;
  if (plane_t - ground.bump_amplitude_m / -denominator >= t_max) return false;
  for (int round = 0; round < 3; ++round) {
    tt = (ground.slope * pose.x + bumps - pose.z) / denominator;
    if (tt <= 0.0 || tt > config_.max_range_m) return false;
    if (round == 2 || ground.bump_amplitude_m <= 0.0) break;
    const double x = pose.x + tt * wdx;
    const double y = pose.y + tt * wdy;
    bumps = ground.height(x, y) - ground.slope * x;
  }
  t = tt;
  return true;
}

void LidarModel::cast(const std::vector<Primitive>& primitives, const Ground& ground, const SensorPose& pose,
                      Pcg32& rng, Sweep& out) {
  bin_primitives(primitives);
  const double ground_norm = std::sqrt(1.0 + ground.slope * ground.slope);
  const auto n_beams = beam_cos_.size();
  for (std::size_t j = 0; j < column_cos_.size(); ++j) {
    const auto bin = static_cast<std::size_t>(column_bin_[j]);
    const std::uint32_t first = accelerated_ ? bin_start_[bin] : 0U;
    const std::uint32_t last = accelerated_ ? bin_start_[bin + 1] : static_cast<std::uint32_t>(bin_items_.size());
    for (std::size_t b = 0; b < n_beams; ++b) {
      ++out.rays;
      Ray ray;
      ray.dx = beam_cos_[b] * column_cos_[j];
      ray.dy = beam_cos_[b] * column_sin_[j];
      ray.dz = beam_sin_[b];
      double best = config_.max_range_m;
      double cos_incidence = 0.0;
      int hit = -1;
      for (std::uint32_t k = first; k < last; ++k) {
        const std::uint32_t i = bin_items_[k];
        if (near_distance_[i] >= best * beam_cos_[b]) break;  // everything further is behind the hit
        double t = 0.0, c = 0.0;
        if (intersect(primitives[i], ray, config_.min_range_m, best, t, c)) {
          best = t;
          cos_incidence = c;
          hit = static_cast<int>(i);
        }
      }
      double reflectance = 0.0, dropout = 0.0;
      int owner = kGroundOwner;
      double tg = 0.0;
      if (ground_hit(ground, pose, ray, best, tg) && tg < best && tg > config_.min_range_m) {
        best = tg;
        double wx = 0.0, wy = 0.0, wz = 0.0;
        pose.to_world(tg * ray.dx, tg * ray.dy, tg * ray.dz, wx, wy, wz);
        const double wdx = pose.cos_yaw * ray.dx - pose.sin_yaw * ray.dy;
        cos_incidence = std::fabs(ray.dz - ground.slope * wdx) / ground_norm;
        reflectance = ground.reflectance(wx, wy);
      } else if (hit >= 0) {
        const Primitive& p = primitives[static_cast<std::size_t>(hit)];
        reflectance = p.reflectance;
        dropout = p.dropout;
        owner = p.owner;
      } else {
        continue;  // no return (sky, or beyond range)
      }
      // Far and grazing returns are weaker and lost more often.
      const double range_fraction = best / config_.max_range_m;
      const double lost = config_.dropout_probability + dropout + 0.25 * range_fraction * range_fraction;
      if (rng.uniform_double() < lost) {
        ++out.dropped;
        continue;
      }
      const double range = best + config_.range_noise_m * normal_.sample(rng);
      const double intensity =
          config_.intensity_scale * (reflectance * (0.55 + 0.45 * cos_incidence) + 0.02 * normal_.sample(rng));
      PointXYZI point;
      point.x = static_cast<float>(range * ray.dx);
      point.y = static_cast<float>(range * ray.dy);
      point.z = static_cast<float>(range * ray.dz);
      point.intensity = quantize_reflectance(intensity);
      out.points.push_back(point);
      out.owners.push_back(owner);
    }
  }
}

}  // namespace otl::synth

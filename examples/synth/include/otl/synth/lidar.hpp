#pragma once
// HDL-64E-like spinning LiDAR: one ray per (beam, azimuth column) from the sensor origin,
// intersected exactly with the scene's boxes, cylinders and the ground height field.
// Acceleration: primitives are binned by the azimuth interval their footprint covers
// (1440 bins, conservative by one bin on each side), and each bin is sorted near to far
// so a column stops testing once the nearest hit is closer than the next primitive.
// Every return is tagged with the owner of what it hit (agent index, kStaticOwner, or
// kGroundOwner): the ground truth the tests check boxes against.

#include <cstdint>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/core/random.hpp"
#include "otl/synth/config.hpp"
#include "otl/synth/world.hpp"

namespace otl::synth {

/// Sensor pose in the world: origin and heading (no roll or pitch).
struct SensorPose {
  double x = 0.0, y = 0.0, z = 0.0;
  double cos_yaw = 1.0, sin_yaw = 0.0;

  /// World point of sensor-frame point (px, py, pz), and back.
  void to_world(double px, double py, double pz, double& wx, double& wy, double& wz) const noexcept;
  void to_sensor(double wx, double wy, double wz, double& px, double& py, double& pz) const noexcept;
};

/// Copy of world primitive p expressed in the sensor frame.
Primitive to_sensor_frame(const Primitive& p, const SensorPose& pose) noexcept;

struct Sweep {
  std::vector<PointXYZI> points;  ///< sensor frame, column-major (firing order)
  std::vector<int> owners;        ///< what each return hit (same order as points)
  std::uint64_t rays = 0;
  std::uint64_t dropped = 0;      ///< returns lost to dropout (random + material)

  void clear() noexcept;
};

/// Standard normal variates from one 32-bit draw: the inverse CDF tabulated at 2^16
/// quantiles (Acklam's rational approximation, built with det_log), so a sample costs a
/// table look-up instead of a logarithm.  Tails are cut at about 4.3 sigma.
class NormalTable {
 public:
  NormalTable();
  double sample(Pcg32& rng) const noexcept { return table_[rng.next_u32() >> 16]; }
  /// Inverse standard normal CDF, p in (0, 1).
  static double quantile(double p) noexcept;

 private:
  std::vector<double> table_;
};

class LidarModel {
 public:
  explicit LidarModel(const SensorConfig& config);

  int beams() const noexcept { return static_cast<int>(beam_cos_.size()); }
  int columns() const noexcept { return static_cast<int>(column_cos_.size()); }
  double elevation_rad(int beam) const noexcept { return elevations_[static_cast<std::size_t>(beam)]; }

  /// Casts every ray.  `primitives` are in the sensor frame; the ground is evaluated in
  /// the world through `pose`.  Appends to out (call out.clear() first).
  void cast(const std::vector<Primitive>& primitives, const Ground& ground, const SensorPose& pose, Pcg32& rng,
            Sweep& out);

  /// With false, every ray tests every primitive (the oracle for the azimuth bins).
  void set_acceleration(bool enabled) noexcept { accelerated_ = enabled; }

  static constexpr int kAzimuthBins = 1440;

 private:
  void bin_primitives(const std::vector<Primitive>& primitives);
  bool ground_hit(const Ground& ground, const SensorPose& pose, const Ray& ray, double t_max, double& t) const noexcept;

  SensorConfig config_;
  NormalTable normal_;
  bool accelerated_ = true;
  std::vector<double> elevations_, beam_cos_, beam_sin_, column_cos_, column_sin_;
  std::vector<int> column_bin_;
  // Per-frame scratch (kept to avoid reallocating every sweep).
  std::vector<double> near_distance_;
  std::vector<std::uint32_t> bin_start_;
  std::vector<std::uint32_t> bin_items_;
};

}  // namespace otl::synth

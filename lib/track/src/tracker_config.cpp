#include "otl/track/tracker_config.hpp"

#include <cmath>
#include <limits>

#include "otl/track/ukf.hpp"

namespace otl::track {
namespace {

bool positive(float v) noexcept { return std::isfinite(v) && v > 0.0F; }
bool probability(float v) noexcept { return std::isfinite(v) && v > 0.0F && v <= 1.0F; }

bool valid_capacities(const TrackerConfig& c) noexcept {
  return c.max_tracks > 0 && c.max_tracks <= kMaxTracks && c.max_measurements > 0 &&
         c.max_measurements <= kMaxMeasurements && c.max_gated_per_track > 0 && c.max_gated_per_track <= kMaxGated &&
         c.history_length > 0 && c.history_length <= kMaxHistory && c.static_speed_history > 0 &&
         c.static_speed_history <= kMaxSpeedHistory;
}

bool valid_modes(const TrackerConfig& c) noexcept {
  for (int i = 0; i < kModelCount; ++i) {
    if (!positive(c.accel_sigma_mps2[i]) || !positive(c.yaw_accel_sigma_radps2[i])) return false;
    if (!probability(c.initial_mode_probability[i])) return false;
    float row = 0.0F;
    for (int j = 0; j < kModelCount; ++j) {
      const float t = c.mode_transition[i][j];
      if (!std::isfinite(t) || t < 0.0F) return false;
      row += t;
    }
    if (std::fabs(row - 1.0F) > 1e-4F) return false;
  }
  return std::isfinite(c.mode_probability_floor) && c.mode_probability_floor >= 0.0F &&
         c.mode_probability_floor < 1.0F / static_cast<float>(kModelCount);
}

bool valid_filter(const TrackerConfig& c) noexcept {
  UnscentedWeights w;
  if (UnscentedWeights::make(static_cast<double>(c.ukf_alpha), static_cast<double>(c.ukf_beta),
                             static_cast<double>(c.ukf_kappa), w) != Status::ok) {
    return false;
  }
  return positive(c.max_dt_s) && positive(c.measurement_sigma_m) && positive(c.initial_position_var_m2) &&
         positive(c.initial_speed_var_m2ps2) && positive(c.initial_yaw_var_rad2) &&
         positive(c.initial_yaw_rate_var_rad2ps2) && std::isfinite(c.initial_yaw_rate_radps) &&
         positive(c.gate_threshold) && probability(c.gate_probability) && probability(c.detection_probability) &&
         positive(c.explosion_threshold) &&
         (c.association == Association::nearest || c.association == Association::all_gated);
}

bool valid_box_estimate(const TrackerConfig& c) noexcept {
  for (const float s : c.min_detection_score) {
    if (std::isnan(s) || s == std::numeric_limits<float>::infinity()) return false;
  }
  return positive(c.size_process_var_m2) && positive(c.size_measurement_var_m2) && positive(c.z_process_var_m2) &&
         positive(c.z_measurement_var_m2) && positive(c.box_yaw_process_var_rad2) &&
         positive(c.box_yaw_measurement_var_rad2) && std::isfinite(c.heading_min_speed_mps) &&
         c.heading_min_speed_mps >= 0.0F;
}

bool valid_lifecycle(const TrackerConfig& c) noexcept {
  return c.stable_stage >= 2 && c.lost_stage > c.stable_stage && c.output_min_stage >= 1 &&
         c.output_min_stage <= c.stable_stage && positive(c.same_position_m) &&
         positive(c.merge_distance_m) && std::isfinite(c.static_speed_mps) && c.static_speed_mps >= 0.0F;
}

}  // namespace

Status TrackerConfig::validate() const noexcept {
  if (!valid_capacities(*this) || !valid_modes(*this) || !valid_filter(*this) || !valid_lifecycle(*this) ||
      !valid_box_estimate(*this)) {
    return Status::invalid_config;
  }
  return Status::ok;
}

}  // namespace otl::track

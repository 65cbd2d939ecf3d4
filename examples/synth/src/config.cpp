#include <cmath>
#include <cstdio>

#include "otl/synth/config.hpp"

namespace otl::synth {
namespace {

std::string check_range(const char* name, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return {};
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "%s = %g is outside [%g, %g]", name, v, lo, hi);
  return buffer;
}

}  // namespace

const char* to_string(DetectorConfig::Mode mode) noexcept {
  switch (mode) {
    case DetectorConfig::Mode::paper: return "paper";
    case DetectorConfig::Mode::perfect: return "perfect";
    case DetectorConfig::Mode::none: return "none";
  }
  return "unknown";
}

std::string SynthConfig::validate() const {
  if (sequence.size() != 4 || sequence.find_first_not_of("0123456789") != std::string::npos) {
    return "sequence '" + sequence + "' must be four digits";
  }
  const SensorConfig& s = sensor;
  const SceneConfig& c = scene;
  const DetectorConfig& d = detector;
  const std::string checks[] = {
      check_range("frames", frames, 1, 1000000),
      check_range("sensor.beams", s.beams, 2, 256),
      check_range("sensor.elevation_top_deg", s.elevation_top_deg, -89.0, 89.0),
      check_range("sensor.elevation_split_deg", s.elevation_split_deg, -89.0, s.elevation_top_deg),
      check_range("sensor.elevation_bottom_deg", s.elevation_bottom_deg, -89.0, s.elevation_split_deg - 0.5),
      check_range("sensor.azimuth_step_deg", s.azimuth_step_deg, 0.01, 10.0),
      check_range("sensor.min_range_m", s.min_range_m, 0.0, 10.0),
      check_range("sensor.max_range_m", s.max_range_m, s.min_range_m + 1.0, 1000.0),
      check_range("sensor.mount_height_m", s.mount_height_m, 0.2, 10.0),
      check_range("sensor.range_noise_m", s.range_noise_m, 0.0, 1.0),
      check_range("sensor.dropout_probability", s.dropout_probability, 0.0, 1.0),
      check_range("sensor.intensity_scale", s.intensity_scale, 0.1, 5.0),
      check_range("scene.cars", c.cars, 0, kMaxAgentsPerKind),
      check_range("scene.pedestrians", c.pedestrians, 0, kMaxAgentsPerKind),
      check_range("scene.cyclists", c.cyclists, 0, kMaxAgentsPerKind),
      check_range("scene.parked_cars", c.parked_cars, 0, kMaxAgentsPerKind),
      check_range("scene.van_fraction", c.van_fraction, 0.0, 1.0),
      check_range("scene.late_entry_fraction", c.late_entry_fraction, 0.0, 1.0),
      check_range("scene.early_exit_fraction", c.early_exit_fraction, 0.0, 1.0),
      check_range("scene.stop_and_go_fraction", c.stop_and_go_fraction, 0.0, 1.0),
      check_range("scene.constant_turn_fraction", c.constant_turn_fraction, 0.0, 1.0),
      check_range("scene.crossing_fraction", c.crossing_fraction, 0.0, 1.0),
      check_range("scene.ego_speed_mps", c.ego_speed_mps, 0.0, 40.0),
      check_range("scene.frame_period_s", c.frame_period_s, 0.01, 1.0),
      check_range("scene.ground_slope", c.ground_slope, -0.1, 0.1),
      check_range("scene.bump_amplitude_m", c.bump_amplitude_m, 0.0, 0.2),
      check_range("scene.bump_cell_m", c.bump_cell_m, 0.5, 100.0),
      check_range("scene.road_half_width_m", c.road_half_width_m, 5.0, 15.0),
      check_range("scene.curb_height_m", c.curb_height_m, 0.0, 0.3),
      check_range("scene.sidewalk_width_m", c.sidewalk_width_m, 3.0, 10.0),
      check_range("scene.pole_spacing_m", c.pole_spacing_m, 2.0, 1000.0),
      check_range("scene.tree_spacing_m", c.tree_spacing_m, 2.0, 1000.0),
      check_range("scene.wall_gap_probability", c.wall_gap_probability, 0.0, 1.0),
      check_range("scene.plaza_length_m", c.plaza_length_m, 30.0, 1000.0),
      check_range("scene.object_scale", c.object_scale, 0.5, 2.0),
      check_range("scene.object_height_scale", c.object_height_scale, 0.5, 2.0),
      check_range("scene.entry_window_fraction", c.entry_window_fraction, 0.01, 1.0),
      check_range("scene.retire_distance_m", c.retire_distance_m, 0.0, 10000.0),
      check_range("detector.car_recall", d.car_recall, 0.0, 1.0),
      check_range("detector.car_precision", d.car_precision, 0.01, 1.0),
      check_range("detector.pedestrian_recall", d.pedestrian_recall, 0.0, 1.0),
      check_range("detector.pedestrian_precision", d.pedestrian_precision, 0.01, 1.0),
      check_range("detector.cyclist_recall", d.cyclist_recall, 0.0, 1.0),
      check_range("detector.cyclist_precision", d.cyclist_precision, 0.01, 1.0),
      check_range("detector.pedestrian_as_cyclist", d.pedestrian_as_cyclist, 0.0, 1.0),
      check_range("detector.cyclist_as_pedestrian", d.cyclist_as_pedestrian, 0.0, 1.0),
      check_range("detector.partly_occluded_factor", d.partly_occluded_factor, 0.0, 1.0),
      check_range("detector.largely_occluded_factor", d.largely_occluded_factor, 0.0, 1.0),
      check_range("detector.truncated_factor", d.truncated_factor, 0.0, 1.0),
      check_range("detector.small_factor", d.small_factor, 0.0, 1.0),
      check_range("detector.small_height_px", d.small_height_px, 0.0, 375.0),
      check_range("detector.box_jitter", d.box_jitter, 0.0, 0.5),
      check_range("detector.true_logit_mean", d.true_logit_mean, -20.0, 20.0),
      check_range("detector.true_logit_sigma", d.true_logit_sigma, 0.0, 10.0),
      check_range("detector.false_logit_mean", d.false_logit_mean, -20.0, 20.0),
      check_range("detector.false_logit_sigma", d.false_logit_sigma, 0.0, 10.0),
  };
  for (const std::string& message : checks) {
    if (!message.empty()) return message;
  }
  return {};
}

}  // namespace otl::synth

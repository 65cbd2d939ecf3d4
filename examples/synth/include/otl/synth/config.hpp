#pragma once
// Every parameter of a synthetic drive.  Defaults give a KITTI-like urban street: an
// HDL-64E-like sensor at 10 Hz on a car driving at 6 m/s, the paper's detector rates.
// scene.json records all of these with the seed, so a drive can be regenerated exactly.

#include <cstdint>
#include <string>

namespace otl::synth {

/// HDL-64E-like spinning LiDAR.
struct SensorConfig {
  int beams = 64;
  double elevation_top_deg = 2.0;      ///< first beam of the upper block
  double elevation_split_deg = -8.33;  ///< last beam of the upper block (HDL-64E: 32 beams each)
  double elevation_bottom_deg = -24.8;
  double azimuth_step_deg = 0.17;  ///< 2118 columns a revolution (HDL-64E at 10 Hz: about 0.17)
  double min_range_m = 0.9;
  double max_range_m = 120.0;
  double mount_height_m = 1.73;
  double range_noise_m = 0.02;        ///< Gaussian sigma along the ray
  double dropout_probability = 0.03;  ///< returns lost at random (on top of material dropouts)
  /// Gain of the reflectance channel (another sensor's intensity calibration, a domain knob):
  /// every return's reflectance times this, before the [0, 0.99] clamp and quantisation.
  double intensity_scale = 1.0;
};

/// Most agents of one kind (--agents): a long drive with steady traffic (retire_distance_m)
/// plans thousands; every frame looks at each planned agent once.
constexpr int kMaxAgentsPerKind = 20000;

/// Static world and traffic.
struct SceneConfig {
  int cars = 12;  ///< moving cars and vans over the whole drive
  int pedestrians = 8;
  int cyclists = 4;
  int parked_cars = 6;
  double van_fraction = 0.2;          ///< share of cars built as vans
  double late_entry_fraction = 0.35;  ///< share of agents that enter after frame 0
  double early_exit_fraction = 0.2;   ///< share of agents whose track ends before the drive does
  double stop_and_go_fraction = 0.3;  ///< of cars and cyclists in lanes
  double constant_turn_fraction = 0.25;  ///< of pedestrians and cyclists: circle on the plaza
  double crossing_fraction = 0.3;     ///< of pedestrians: cross the road
  bool pedestrian_gait = true;
  double ego_speed_mps = 6.0;  ///< 0: the sensor stands still (oxts still written)
  double frame_period_s = 0.1;
  double ground_slope = 0.01;       ///< rise per metre along the road
  double bump_amplitude_m = 0.03;   ///< value-noise bumps on the ground
  double bump_cell_m = 4.0;
  double road_half_width_m = 6.0;   ///< centre line to curb
  double curb_height_m = 0.15;
  double sidewalk_width_m = 3.5;
  double pole_spacing_m = 22.0;
  double tree_spacing_m = 17.0;
  double wall_gap_probability = 0.25;
  bool plaza = true;               ///< an open square on the left, where turning agents circle
  double plaza_start_m = 25.0;     ///< plaza x range [start, start + length] in the world frame
  double plaza_length_m = 60.0;
  // Domain knobs: how the objects of a drive B differ from those of a drive A.  1 = the
  // size ranges of docs/synth.md.
  double object_scale = 1.0;         ///< every agent's length, width and height
  double object_height_scale = 1.0;  ///< height only, on top of object_scale (a shape change)
  // Long drives: traffic that keeps coming for the whole drive and does not pile up.
  /// Late entries enter at a frame drawn from [1, entry_window_fraction x frames].
  double entry_window_fraction = 0.7;
  /// > 0: an agent farther than this from the ego (along the road) is not yet activated, or
  /// leaves for good; 0 = agents live until their death frame or the world's end.
  double retire_distance_m = 0.0;
};

/// Camera detector model (2D boxes).
struct DetectorConfig {
  enum class Mode { paper, perfect, none };
  Mode mode = Mode::paper;
  // Recall and precision per class.  Paper Table I gives AP car 75.8 %, pedestrian 51.7 %,
  // cyclist 46.9 %; with a rectangular PR curve AP = recall x precision, so the defaults
  // are recall = precision = sqrt(AP).
  double car_recall = 0.8706;
  double car_precision = 0.8706;
  double pedestrian_recall = 0.7190;
  double pedestrian_precision = 0.7190;
  double cyclist_recall = 0.6848;
  double cyclist_precision = 0.6848;
  double pedestrian_as_cyclist = 0.05;  ///< P(class cyclist | detected pedestrian)
  double cyclist_as_pedestrian = 0.12;  ///< P(class pedestrian | detected cyclist)
  // Recall multipliers for hard objects (KITTI difficulty ingredients).
  double partly_occluded_factor = 0.8;   ///< occlusion level 1
  double largely_occluded_factor = 0.5;  ///< occlusion level 2
  double truncated_factor = 0.7;         ///< truncation level >= 1
  double small_factor = 0.6;             ///< box height < small_height_px
  double small_height_px = 25.0;
  double box_jitter = 0.04;  ///< sigma of each edge, as a fraction of the box width/height
  // Scores: sigmoid of a normal logit; true detections score high, false ones low.
  double true_logit_mean = 2.2;
  double true_logit_sigma = 1.0;
  double false_logit_mean = -0.3;
  double false_logit_sigma = 1.0;
};

struct SynthConfig {
  std::uint64_t seed = 1;
  std::string sequence = "0000";  ///< four digits
  int frames = 300;
  SensorConfig sensor;
  SceneConfig scene;
  DetectorConfig detector;

  /// Empty when valid, else a sentence naming the first bad field.
  std::string validate() const;
};

const char* to_string(DetectorConfig::Mode mode) noexcept;

}  // namespace otl::synth

#pragma once
// Tracker configuration: a plain struct, defaults = the paper / reference parameters
// (docs/design/track.md), validate() before use.  docs/design/track.md lists them all.

#include <cstddef>
#include <cstdint>
#include <limits>

#include "otl/core/status.hpp"
#include "otl/track/limits.hpp"
#include "otl/track/motion_model.hpp"

namespace otl::track {

/// How the gated measurements of a track enter its PDA update.
enum class Association : std::uint8_t {
  nearest = 0,    ///< reference: only the gated measurement with the smallest NIS (m <= 1)
  all_gated = 1,  ///< textbook PDA over every gated measurement (up to max_gated_per_track)
};

struct TrackerConfig {
  // --- capacities (storage taken from the arena at init) ---
  std::size_t max_tracks = 128;           ///< live tracks; a spawn beyond it is refused and counted
  std::size_t max_measurements = 512;     ///< measurements per frame; the rest are dropped and counted
  std::size_t max_gated_per_track = 16;   ///< gated measurements kept per track (smallest NIS first)
  std::size_t history_length = 16;        ///< associations remembered per track (oldest dropped)

  // --- time ---
  float max_dt_s = 1.0F;                  ///< a frame further than this after the previous one is refused

  // --- unscented transform (reference values) ---
  float ukf_alpha = 0.0025F;
  float ukf_beta = 2.0F;
  float ukf_kappa = 0.0F;

  // --- motion models, order CV, CTRV, RM ---
  float accel_sigma_mps2[kModelCount] = {1.5F, 1.5F, 3.0F};        ///< longitudinal acceleration noise
  float yaw_accel_sigma_radps2[kModelCount] = {1.5F, 1.5F, 3.0F};  ///< yaw acceleration noise
  /// Row = from, column = to; each row sums to 1.
  float mode_transition[kModelCount][kModelCount] = {
      {0.90F, 0.05F, 0.05F}, {0.05F, 0.90F, 0.05F}, {0.05F, 0.05F, 0.90F}};
  float initial_mode_probability[kModelCount] = {0.33F, 0.33F, 0.33F};  ///< normalised at the first update
  float mode_probability_floor = 1e-4F;  ///< every mode probability is kept at least this

  // --- measurement and initial state ---
  float measurement_sigma_m = 0.15F;      ///< R = sigma^2 I (cluster centroid x, y)
  float initial_position_var_m2 = 0.5F;   ///< P0 diagonal
  float initial_speed_var_m2ps2 = 3.0F;
  float initial_yaw_var_rad2 = 10.0F;
  float initial_yaw_rate_var_rad2ps2 = 1.0F;
  float initial_yaw_rate_radps = 0.1F;    ///< x0 yaw rate (reference)

  // --- gating and PDA ---
  float gate_threshold = 9.22F;           ///< NIS gate gamma (chi^2, 2 dof, ~99 %)
  float gate_probability = 0.99F;         ///< P_G
  float detection_probability = 0.9F;     ///< P_D
  Association association = Association::nearest;
  /// Per annotator class (0 car, 1 pedestrian, 2 cyclist): a measurement whose
  /// annotator_score is below it is dropped before anything else (counted, not a fault).
  /// Measurements of unknown class are never dropped.  Default: keep every score.
  float min_detection_score[kScoredClassCount] = {-std::numeric_limits<float>::infinity(),
                                                  -std::numeric_limits<float>::infinity(),
                                                  -std::numeric_limits<float>::infinity()};

  // --- box estimate (output only: never enters association or the motion filter) ---
  /// Box size (length, width, height) and centre height z: a constant per track, filtered
  /// with a scalar Kalman filter per component: variance += process per frame, measurement
  /// variance below.
  float size_process_var_m2 = 0.0025F;
  float size_measurement_var_m2 = 0.04F;
  float z_process_var_m2 = 0.01F;
  float z_measurement_var_m2 = 0.01F;
  /// Box heading (tracking frame): the measured box yaw, first turned by pi to the side of
  /// the reference heading (the motion heading when |v| >= heading_min_speed_mps, else the
  /// filtered box heading), then filtered the same way (innovation wrapped).
  float box_yaw_process_var_rad2 = 0.01F;
  float box_yaw_measurement_var_rad2 = 0.01F;
  float heading_min_speed_mps = 1.0F;

  // --- lifecycle (reference counts) ---
  std::uint8_t stable_stage = 4;          ///< stage reached after 3 associations past Init: confirmed
  std::uint8_t lost_stage = 10;           ///< a confirmed track coasts stable_stage+1 .. lost_stage, then dies
  float explosion_threshold = 1000.0F;    ///< det(P), P[yaw rate], det(S) above it kill the track

  // --- output set ---
  /// A track is output from this stage on (up to one miss, stage stable_stage + 1).  Default:
  /// confirmed tracks only; tentative ones (stages 1 .. stable_stage - 1) are hidden.
  std::uint8_t output_min_stage = 4;
  /// During the first output_min_stage - 1 frames after the clock started (first frame,
  /// reset(), a gap) no track can be confirmed yet: then every live track is output.
  bool output_at_start = true;

  // --- output: redundancy removal and static objects ---
  bool redundancy_removal = true;
  float same_position_m = 0.2F;           ///< outputs closer than this in |dx| and |dy| share a position
  float merge_distance_m = 0.5F;          ///< outputs within this (|dx|, |dy|) of a position form a group
  std::uint32_t static_min_lifetime = 8;  ///< frames before the static test applies
  float static_speed_mps = 0.5F;
  std::size_t static_speed_history = 3;   ///< speeds averaged by the static test

  // --- reference behaviours (Q8-Q11 of docs/design/reference-code.md; true = reproduce the reference) ---
  /// Q frozen at the track's first prediction with yaw 0 (Q8).  Default: evaluated every
  /// prediction with the current dt and the model's heading (issue 6).
  bool reference_process_noise = false;
  /// Without a gated measurement P_j <- P_j - K S K^T (Q9), instead of keeping P_j.
  /// Default fixed: the shrinking gate loses turning targets that coast (docs/design/track.md).
  bool reference_missed_covariance = false;
  /// Gate volume pi sqrt(gamma det S) and Gaussian normaliser sqrt(2 pi det S) (Q10),
  /// instead of pi gamma sqrt(det S) and 2 pi sqrt(det S).
  bool reference_pda_likelihood = true;
  /// Mode probabilities updated from the previous posterior mu_j (Q11) instead of the
  /// predicted c_j = sum_i Pi_ij mu_i of the textbook IMM.  Default fixed: with the reference
  /// update RM locks in while a target stands and the track is lost when it drives off
  /// (docs/design/track.md).
  bool reference_mode_update = false;
  /// Keep P at the second initialisation (reference: yaw variance 10 stays, and the next
  /// unscented prediction of a target faster than ~13 m/s gets det S > explosion_threshold,
  /// so it is killed and respawned forever).  Default fixed: P is set to the covariance of the
  /// two-point estimate (position R, speed 2 R / dt^2, heading min(P0, 2 R / |dz|^2)).
  bool reference_second_init_covariance = false;

  Status validate() const noexcept;
};

}  // namespace otl::track

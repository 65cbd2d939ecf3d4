#include "otl/track/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "imm_pda.hpp"

namespace otl::track {
namespace {

constexpr std::uint8_t kStageDead = 0;
constexpr std::uint8_t kStageInit = 1;
constexpr std::uint8_t kStageTentative = 2;

TrackPhase phase_of(std::uint8_t stage, const TrackerConfig& c) noexcept {
  if (stage == kStageDead) return TrackPhase::dead;
  if (stage == kStageInit) return TrackPhase::initialised;
  if (stage < c.stable_stage) return TrackPhase::tentative;
  if (stage == c.stable_stage) return TrackPhase::confirmed;
  if (stage < c.lost_stage) return TrackPhase::occluded;
  return TrackPhase::lost;
}

/// det of a symmetric positive definite matrix via its Cholesky factor; false when not SPD.
bool spd_determinant(const StateCov& p, double& det) noexcept {
  StateCovT<double> l;
  if (!cholesky_lower(StateCovT<double>(p.cast<double>()), l)) return false;
  det = 1.0;
  for (int i = 0; i < kStateDim; ++i) det *= l(i, i) * l(i, i);
  return true;
}

bool finite_pose(const RigidTransform& pose) noexcept {
  return all_finite(pose.rotation) && all_finite(pose.translation);
}

bool finite_box(const Box3& box) noexcept {
  return all_finite(box.center) && all_finite(box.size) && std::isfinite(box.yaw_rad);
}

/// Largest frames_missed reported (the gap rule closes every track long before).
constexpr double kMaxMissedFrames = 4294967295.0;

detail::PdaParams pda_params(const TrackerConfig& c) noexcept {
  detail::PdaParams params;
  params.gate_threshold = c.gate_threshold;
  params.gate_probability = c.gate_probability;
  params.detection_probability = c.detection_probability;
  params.reference_missed_covariance = c.reference_missed_covariance;
  params.reference_likelihood = c.reference_pda_likelihood;
  return params;
}

/// The frame's status: the most severe of the conditions its fault bits name.
Status status_of(const FrameReport& r) noexcept {
  Status s = Status::ok;
  if ((r.faults & (kFaultMeasurementCap | kFaultTrackCap | kFaultGatedCap)) != 0U) s = more_severe(s, Status::capacity_exceeded);
  if ((r.faults & kFaultNonFiniteMeasurement) != 0U) s = more_severe(s, Status::non_finite_input);
  if ((r.faults & kFaultNumerical) != 0U) s = more_severe(s, Status::numerical_failure);
  return s;
}

}  // namespace

MotionModel Track::dominant_model() const noexcept {
  return static_cast<MotionModel>(detail::most_probable(mode_probability));
}

std::size_t Tracker::required_bytes(const TrackerConfig& c) noexcept {
  Tracker probe;
  return bytes_taken_by([&](Arena& arena) { return probe.init(c, arena); });
}

Status Tracker::init(const TrackerConfig& config, Arena& arena) noexcept {
  initialized_ = false;
  if (config.validate() != Status::ok) return Status::invalid_config;
  if (UnscentedWeights::make(static_cast<double>(config.ukf_alpha), static_cast<double>(config.ukf_beta),
                             static_cast<double>(config.ukf_kappa), weights_) != Status::ok) {
    return Status::invalid_config;
  }
  config_ = config;
  const bool storage_ok = tracks_.init(arena, config.max_tracks) == Status::ok &&
                          slots_.init(arena, config.max_tracks) == Status::ok &&
                          positions_.init(arena, config.max_measurements) == Status::ok &&
                          source_.init(arena, config.max_measurements) == Status::ok &&
                          used_.init(arena, config.max_measurements) == Status::ok &&
                          by_x_.init(arena, config.max_measurements) == Status::ok &&
                          output_slots_.init(arena, config.max_tracks) == Status::ok &&
                          unique_positions_.init(arena, config.max_tracks) == Status::ok &&
                          redundant_.init(arena, config.max_tracks) == Status::ok;
  if (!storage_ok) return Status::capacity_exceeded;
  if (arena.is_counting()) return Status::ok;  // required_bytes(): storage counted, nothing to set up
  if (tracks_.resize(config.max_tracks) != Status::ok) return Status::capacity_exceeded;
  const float var_z = config.measurement_sigma_m * config.measurement_sigma_m;
  r_ = MeasCov::Identity() * var_z;
  p0_ = StateCov::Zero();
  p0_(kPx, kPx) = config.initial_position_var_m2;
  p0_(kPy, kPy) = config.initial_position_var_m2;
  p0_(kSpeed, kSpeed) = config.initial_speed_var_m2ps2;
  p0_(kYaw, kYaw) = config.initial_yaw_var_rad2;
  p0_(kYawRate, kYawRate) = config.initial_yaw_rate_var_rad2ps2;
  initialized_ = true;
  reset();
  return Status::ok;
}

void Tracker::reset() noexcept {
  for (Track& t : tracks_) kill(t);
  slots_.reset();
  has_time_ = false;
  has_refused_time_ = false;
  frames_since_start_ = 0;
  last_time_s_ = 0.0;
  refused_time_s_ = 0.0;
  interval_s_ = 0.0;
}

Status Tracker::screen_time(double timestamp_s, const RigidTransform* sensor_to_world, FrameReport& report) noexcept {
  if (!initialized_) {
    report = FrameReport{};
    report.status = Status::not_initialized;
    return report.status;
  }
  return refuse(clock_step(timestamp_s, sensor_to_world), timestamp_s, report);
}

Status Tracker::refuse(const ClockStep& clock, double timestamp_s, FrameReport& report) noexcept {
  if (clock.status == Status::ok) return Status::ok;
  report = FrameReport{};
  report.status = clock.status;
  report.faults = clock.faults;
  report.live_tracks = slots_.used();
  if (clock.status == Status::time_not_increasing) {
    refused_time_s_ = timestamp_s;
    has_refused_time_ = true;
  }
  return clock.status;
}

Status Tracker::step(const FrameInput& input, FrameReport& report) noexcept {
  if (!initialized_) return screen_time(input.timestamp_s, input.sensor_to_world, report);
  const ClockStep clock = clock_step(input.timestamp_s, input.sensor_to_world);
  if (refuse(clock, input.timestamp_s, report) != Status::ok) return report.status;
  report = FrameReport{};
  report.faults = clock.faults;
  report.dt_s = clock.dt_s;
  for (Track& t : tracks_) {  // this frame's association starts empty
    t.frame_measurement = kNoMeasurement;
    t.spawned = false;
  }
  // The output warm-up (output_at_start) restarts with the clock: first frame, reset(), gap.
  const bool restart = !has_time_ || (clock.faults & kFaultTimeGap) != 0U;
  frames_since_start_ = restart ? 0U : (frames_since_start_ < 0xFFFFFFFFU ? frames_since_start_ + 1U : frames_since_start_);
  // Across a gap every track moves in frames_missed + 1 equal steps: the missed frames
  // coast (bridge_gap), this frame is the last step.
  const float dt = static_cast<float>(clock.dt_s / (static_cast<double>(clock.missed) + 1.0));
  if (clock.missed > 0) bridge_gap(clock, dt, input, report);
  accept_measurements(input, report);
  if (has_time_) {
    for (std::size_t slot = 0; slot < tracks_.size(); ++slot) {
      if (slot_alive(slot)) update_track(tracks_[slot], dt, input, report);
    }
  }
  spawn_tracks(input, report);
  if (config_.redundancy_removal) remove_redundant(report);
  release_dead();
  if (has_time_ && clock.faults == 0U) interval_s_ = clock.dt_s;
  last_time_s_ = input.timestamp_s;
  has_time_ = true;
  has_refused_time_ = false;
  report.live_tracks = slots_.used();
  for (const Track& t : tracks_) report.output_tracks += (t.stage != kStageDead && t.is_output) ? 1U : 0U;
  report.status = status_of(report);
  return report.status;
}

Tracker::ClockStep Tracker::clock_step(double timestamp_s, const RigidTransform* pose) const noexcept {
  ClockStep clock;
  if (!std::isfinite(timestamp_s) || (pose != nullptr && !finite_pose(*pose))) {
    clock.status = Status::non_finite_input;
    clock.faults = kFaultNonFiniteTime;
    return clock;
  }
  if (!has_time_) return clock;
  double dt = timestamp_s - last_time_s_;
  if (!(dt > 0.0)) {
    // Not after the last processed frame.  Refused, unless it is after a frame refused so
    // since: then the clock went back there, and that frame is taken to have been one
    // frame interval after the last processed one.
    if (!has_refused_time_ || !(timestamp_s > refused_time_s_)) {
      clock.status = Status::time_not_increasing;
      clock.faults = kFaultTimeNotIncreasing;
      return clock;
    }
    dt = interval_s_ + (timestamp_s - refused_time_s_);
    clock.faults |= kFaultClockBack;
  }
  clock.dt_s = dt;
  if (dt > static_cast<double>(config_.max_dt_s)) {
    clock.faults |= kFaultTimeGap;
    clock.missed = gap_missed_frames(dt);
  }
  return clock;
}

std::uint32_t Tracker::gap_missed_frames(double dt_s) const noexcept {
  // round(dt / interval) - 1 frames fell into the gap; at least one (a gap is longer than
  // max_dt_s >= any interval), one when no interval is known yet.
  if (!(interval_s_ > 0.0)) return 1U;
  const double frames = dt_s / interval_s_ + 0.5;  // truncated: round(dt / interval)
  if (!(frames >= 2.0)) return 1U;
  if (!(frames < kMaxMissedFrames)) return 0xFFFFFFFFU;
  return static_cast<std::uint32_t>(frames) - 1U;
}

void Tracker::bridge_gap(const ClockStep& clock, float step_dt, const FrameInput& input, FrameReport& report) noexcept {
  report.frames_missed = clock.missed;
  positions_.clear();  // the missed frames are empty: nothing gates, nothing spawns
  source_.clear();
  used_.clear();
  by_x_.clear();
  for (std::size_t slot = 0; slot < tracks_.size(); ++slot) {
    if (!slot_alive(slot)) continue;
    Track& track = tracks_[slot];
    // Coasting budget (the lifecycle of advance_stage()): an Init or tentative track dies on
    // its first miss; a confirmed one coasts, but one that would come out of the gap Lost
    // dies on this frame whatever it brings, so it closes now and its measurement can
    // start a new track.  Survivors: stage + missed < lost_stage.
    const bool confirmed = track.stage >= config_.stable_stage;
    if (!confirmed || clock.missed >= static_cast<std::uint32_t>(config_.lost_stage - track.stage)) {
      kill(track);
      ++report.tracks_gap_closed;
      continue;
    }
    for (std::uint32_t k = 0; k < clock.missed && track.stage != kStageDead; ++k) {
      update_track(track, step_dt, input, report);
    }
    if (track.stage != kStageDead) ++report.tracks_bridged;
  }
  release_dead();  // closed tracks free their slots for this frame's spawns
}

void Tracker::accept_measurements(const FrameInput& input, FrameReport& report) noexcept {
  positions_.clear();
  source_.clear();
  used_.clear();
  const RigidTransform* pose = input.sensor_to_world;
  for (std::size_t i = 0; i < input.measurements.size(); ++i) {
    const Measurement& m = input.measurements[i];
    Vec2f position(m.x_m, m.y_m);
    if (pose != nullptr) position = pose->apply(Vec3f(m.x_m, m.y_m, m.z_m)).head<2>();
    // Checked after the transform too: a finite point far out can overflow in it.
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.annotator_score) ||
        (pose != nullptr && !std::isfinite(m.z_m)) || !all_finite(position) || !finite_box(m.box)) {
      ++report.measurements_non_finite;
      report.faults |= kFaultNonFiniteMeasurement;
      continue;
    }
    if (m.annotator_class >= 0 && static_cast<std::size_t>(m.annotator_class) < kScoredClassCount &&
        m.annotator_score < config_.min_detection_score[m.annotator_class]) {
      ++report.measurements_below_score;
      continue;
    }
    if (positions_.full()) {
      ++report.measurements_dropped;
      report.faults |= kFaultMeasurementCap;
      continue;
    }
    positions_.push_back(position);
    source_.push_back(static_cast<std::uint32_t>(i));
    used_.push_back(0U);
  }
  report.measurements_used = positions_.size();
  by_x_.clear();
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    by_x_.push_back(ByX{positions_[i].x(), static_cast<std::uint32_t>(i)});
  }
  std::sort(by_x_.begin(), by_x_.end(), [](const ByX& a, const ByX& b) { return a.x < b.x; });
}

void Tracker::update_track(Track& track, float dt, const FrameInput& input, FrameReport& report) noexcept {
  double det_p = 0.0;
  const float threshold = config_.explosion_threshold;
  if (!spd_determinant(track.p, det_p) || !(det_p <= static_cast<double>(threshold)) ||
      !(track.p(kYawRate, kYawRate) <= threshold)) {
    kill(track);
    ++report.tracks_exploded;
    report.faults |= kFaultExplosion;
    return;
  }
  if (!predict_track(track, dt, report)) return;
  track.size_var_m2 += config_.size_process_var_m2;
  track.z_var_m2 += config_.z_process_var_m2;
  track.box_yaw_var_rad2 += config_.box_yaw_process_var_rad2;
  Innovations inn;
  if (!innovations_for(track, inn, report)) return;
  StaticVector<Gated, kMaxGated> gated;
  gate(inn.model[inn.widest], gated, report);
  const bool detected = !gated.empty();
  if (config_.association == Association::all_gated) {
    for (const Gated& g : gated) used_[g.measurement] = 1U;
  } else if (detected) {
    used_[gated[0].measurement] = 1U;
  }
  if (track.stage == kStageInit) {
    if (!detected) {
      kill(track);
      ++report.tracks_died;
      return;
    }
    second_initialisation(track, gated[0], dt);
    associate(track, gated[0], input);
    update_static_and_output(track);
    return;
  }
  advance_stage(track, detected);
  if (track.stage == kStageDead) {
    ++report.tracks_died;
    return;
  }
  filter_update(track, inn, gated);
  if (!all_finite(track.x) || !all_finite(track.p)) {
    kill(track);
    ++report.tracks_numerical;
    report.faults |= kFaultNumerical;
    return;
  }
  if (detected) {
    associate(track, gated[0], input);
  } else {
    ++track.misses;
    track.last_nis = 0.0F;
  }
  ++track.lifetime;
  update_static_and_output(track);
}

bool Tracker::predict_track(Track& track, float dt, FrameReport& report) noexcept {
  ModelState mixed[kModelCount];
  detail::imm_mix(config_.mode_transition, track.mode_probability, track.models, mixed,
                  track.predicted_mode_probability);
  if (config_.reference_process_noise && !(track.frozen_noise_dt_s > 0.0F)) track.frozen_noise_dt_s = dt;
  for (int j = 0; j < kModelCount; ++j) {
    const float noise_yaw = config_.reference_process_noise ? 0.0F : mixed[j].x(kYaw);
    const float noise_dt = config_.reference_process_noise ? track.frozen_noise_dt_s : dt;
    const StateCov q = process_noise(config_.accel_sigma_mps2[j], config_.yaw_accel_sigma_radps2[j], noise_yaw, noise_dt);
    if (ukf_predict(weights_, static_cast<MotionModel>(j), dt, q, mixed[j].x, mixed[j].p) != Status::ok) {
      kill(track);
      ++report.tracks_numerical;
      report.faults |= kFaultNumerical;
      return false;
    }
  }
  for (int j = 0; j < kModelCount; ++j) track.models[j] = mixed[j];
  return true;
}

bool Tracker::innovations_for(Track& track, Innovations& inn, FrameReport& report) noexcept {
  for (int j = 0; j < kModelCount; ++j) {
    if (position_innovation(track.models[j].x, track.models[j].p, r_, inn.model[j]) != Status::ok) {
      kill(track);
      ++report.tracks_numerical;
      report.faults |= kFaultNumerical;
      return false;
    }
    if (inn.model[j].determinant > inn.model[inn.widest].determinant) inn.widest = j;
  }
  if (!(inn.model[inn.widest].determinant <= config_.explosion_threshold)) {
    kill(track);
    ++report.tracks_exploded;
    report.faults |= kFaultExplosion;
    return false;
  }
  return true;
}

void Tracker::gate(const PositionInnovation& inn, StaticVector<Gated, kMaxGated>& gated, FrameReport& report) noexcept {
  const std::size_t cap = config_.max_gated_per_track;
  std::size_t overflow = 0;
  std::size_t first = 0;
  std::size_t last = 0;
  gate_window(inn, first, last);
  // Smallest NIS first, equal NIS lower measurement index first (the order the window is
  // visited in does not matter: the cap keeps the smallest by this order).
  const auto before = [](const Gated& a, const Gated& b) {
    return a.nis < b.nis || (a.nis == b.nis && a.measurement < b.measurement);
  };
  for (std::size_t k = first; k < last; ++k) {
    const std::uint32_t i = by_x_[k].measurement;
    const float nis = inn.nis(positions_[i]);
    if (!(nis < config_.gate_threshold)) continue;
    const Gated candidate{i, nis};
    if (gated.size() == cap) {
      ++overflow;
      if (!before(candidate, gated.back())) continue;
      gated.pop_back();
    }
    gated.push_back(candidate);
    for (std::size_t m = gated.size() - 1; m > 0 && before(gated[m], gated[m - 1]); --m) {
      const Gated tmp = gated[m];
      gated[m] = gated[m - 1];
      gated[m - 1] = tmp;
    }
  }
  if (overflow > 0) {
    report.gated_overflow += overflow;
    report.faults |= kFaultGatedCap;
  }
}

void Tracker::gate_window(const PositionInnovation& inn, std::size_t& first, std::size_t& last) const noexcept {
  first = 0;
  last = by_x_.size();
  // Only measurements within the gate's x extent can gate (detail::gate_half_width_x);
  // without a bound, the whole frame.
  double half_width = 0.0;
  if (!detail::gate_half_width_x(inn, config_.gate_threshold, half_width)) return;
  const double centre = static_cast<double>(inn.predicted(kMx));
  if (!std::isfinite(centre)) return;
  const double low = centre - half_width;
  const double high = centre + half_width;
  const ByX* begin = by_x_.begin();
  const ByX* end = by_x_.end();
  const ByX* from = std::lower_bound(begin, end, low, [](const ByX& m, double v) { return static_cast<double>(m.x) < v; });
  const ByX* to = std::upper_bound(from, end, high, [](double v, const ByX& m) { return v < static_cast<double>(m.x); });
  first = static_cast<std::size_t>(from - begin);
  last = static_cast<std::size_t>(to - begin);
}

void Tracker::second_initialisation(Track& track, const Gated& best, float dt) noexcept {
  const Vec2f z = positions_[best.measurement];
  const Vec2f travelled = z - track.first_position;
  const float speed = travelled.norm() / dt;
  const float yaw = wrap_angle(std::atan2(travelled.y(), travelled.x()));
  const auto overwrite = [&](StateVec& x) {
    x(kPx) = z.x();
    x(kPy) = z.y();
    x(kSpeed) = speed;
    x(kYaw) = yaw;
  };
  for (ModelState& m : track.models) overwrite(m.x);
  overwrite(track.x);
  if (!config_.reference_second_init_covariance) {
    const float var_z = r_(kMx, kMx);
    const float distance2 = travelled.squaredNorm();
    const float yaw_var = 2.0F * var_z < config_.initial_yaw_var_rad2 * distance2 ? 2.0F * var_z / distance2
                                                                                  : config_.initial_yaw_var_rad2;
    StateCov p = StateCov::Zero();
    p(kPx, kPx) = var_z;
    p(kPy, kPy) = var_z;
    p(kSpeed, kSpeed) = 2.0F * var_z / (dt * dt);
    p(kYaw, kYaw) = yaw_var;
    p(kYawRate, kYawRate) = config_.initial_yaw_rate_var_rad2ps2;
    for (ModelState& m : track.models) m.p = p;
    track.p = p;
  }
  track.stage = kStageTentative;
}

void Tracker::advance_stage(Track& track, bool detected) noexcept {
  const std::uint8_t stage = track.stage;
  const bool dies = stage == config_.lost_stage || (!detected && stage < config_.stable_stage);
  if (dies) {
    kill(track);
  } else if (detected) {
    track.stage = stage < config_.stable_stage ? static_cast<std::uint8_t>(stage + 1) : config_.stable_stage;
  } else {
    track.stage = static_cast<std::uint8_t>(stage + 1);
  }
}

void Tracker::filter_update(Track& track, const Innovations& inn, const StaticVector<Gated, kMaxGated>& gated) noexcept {
  MeasVec z[kMaxGated];
  std::size_t count = config_.association == Association::all_gated ? gated.size() : (gated.empty() ? 0U : 1U);
  for (std::size_t i = 0; i < count; ++i) z[i] = positions_[gated[i].measurement];
  const detail::PdaParams params = pda_params(config_);
  const float volume = detail::gate_volume(inn.model[inn.widest].determinant, params);
  float likelihood[kModelCount];
  for (int j = 0; j < kModelCount; ++j) {
    likelihood[j] = detail::pda_update(track.models[j], inn.model[j], z, count, volume, params);
  }
  const float* prior = config_.reference_mode_update ? track.mode_probability : track.predicted_mode_probability;
  detail::update_mode_probabilities(track.mode_probability, prior, likelihood, config_.mode_probability_floor);
  detail::imm_merge(track.models, track.mode_probability, track.x, track.p);
}

void Tracker::associate(Track& track, const Gated& best, const FrameInput& input) noexcept {
  const Measurement& m = input.measurements[source_[best.measurement]];
  const bool first = track.history.empty();
  track.carried = m;
  track.carried_position = positions_[best.measurement];
  track.carried_yaw_rad = m.box.yaw_rad;
  if (input.sensor_to_world != nullptr) {
    const Mat3f& rot = input.sensor_to_world->rotation;
    track.carried_yaw_rad = wrap_angle(m.box.yaw_rad + std::atan2(rot(1, 0), rot(0, 0)));
  }
  update_box(track, m, input, first);
  track.last_nis = best.nis;
  track.misses = 0;
  track.frame_measurement = m.index;
  track.last_update_s = input.timestamp_s;
  if (m.annotator_class != kUnknownClass) {
    track.label = m.annotator_class;
    track.label_score = m.annotator_score;
  }
  if (track.history.size() >= config_.history_length) {
    HistoryEntry oldest;
    track.history.pop(oldest);
  }
  track.history.push(HistoryEntry{input.frame, m.index, m.annotator_class, m.annotator_score});
}

namespace {

/// One scalar Kalman update of a constant: x += k (z - x), var *= (1 - k).
void scalar_update(float& x, float& var, float z, float r) noexcept {
  const float k = var / (var + r);
  x += k * (z - x);
  var *= 1.0F - k;
}

}  // namespace

void Tracker::update_box(Track& track, const Measurement& m, const FrameInput& input, bool first) const noexcept {
  const RigidTransform* pose = input.sensor_to_world;
  const Vec3f centre = pose != nullptr ? pose->apply(m.box.center) : m.box.center;
  float yaw = track.carried_yaw_rad;  // the box heading in the tracking frame
  if (first) {
    track.size_m = m.box.size;
    track.size_var_m2 = config_.size_measurement_var_m2;
    track.z_m = std::isfinite(centre.z()) ? centre.z() : 0.0F;
    track.z_var_m2 = config_.z_measurement_var_m2;
    track.box_yaw_rad = yaw;
    track.box_yaw_var_rad2 = config_.box_yaw_measurement_var_rad2;
    return;
  }
  // A box heading is ambiguous by pi: take the measured one on the side of the reference,
  // the motion heading for a moving track (the filtered box heading follows it too), else
  // the filtered box heading (the track's history).
  constexpr float kPiF = static_cast<float>(kPi);
  const float speed = track.x(kSpeed);
  float reference = track.box_yaw_rad;
  if (track.stage >= kStageTentative && std::fabs(speed) >= config_.heading_min_speed_mps) {
    reference = wrap_angle(track.x(kYaw) + (speed < 0.0F ? kPiF : 0.0F));
    if (std::fabs(wrap_angle(track.box_yaw_rad - reference)) > 0.5F * kPiF) {
      track.box_yaw_rad = wrap_angle(track.box_yaw_rad + kPiF);
    }
  }
  if (std::fabs(wrap_angle(yaw - reference)) > 0.5F * kPiF) yaw = wrap_angle(yaw + kPiF);
  const float k = track.box_yaw_var_rad2 / (track.box_yaw_var_rad2 + config_.box_yaw_measurement_var_rad2);
  track.box_yaw_rad = wrap_angle(track.box_yaw_rad + k * wrap_angle(yaw - track.box_yaw_rad));
  track.box_yaw_var_rad2 *= 1.0F - k;
  float size_var = track.size_var_m2;
  for (int i = 0; i < 3; ++i) {
    size_var = track.size_var_m2;
    scalar_update(track.size_m[i], size_var, m.box.size[i], config_.size_measurement_var_m2);
  }
  track.size_var_m2 = size_var;
  if (std::isfinite(centre.z())) scalar_update(track.z_m, track.z_var_m2, centre.z(), config_.z_measurement_var_m2);
}

bool Tracker::output_stage(std::uint8_t stage) const noexcept {
  if (stage == kStageDead || stage > config_.stable_stage + 1) return false;
  const bool warm_up = config_.output_at_start && frames_since_start_ + 1U < config_.output_min_stage;
  return warm_up || stage >= config_.output_min_stage;
}

void Tracker::update_static_and_output(Track& track) noexcept {
  const float speed = std::fabs(track.x(kSpeed));
  if (track.speeds.size() >= config_.static_speed_history) {
    float oldest = 0.0F;
    track.speeds.pop(oldest);
  }
  track.speeds.push(speed);
  float mean_speed = 0.0F;
  for (std::size_t i = 0; i < track.speeds.size(); ++i) mean_speed += track.speeds[i];
  mean_speed /= static_cast<float>(track.speeds.size());
  const bool stable = track.stage == config_.stable_stage;
  track.is_static = stable && track.lifetime > config_.static_min_lifetime && mean_speed < config_.static_speed_mps &&
                    speed < config_.static_speed_mps;
  const bool confirmed_now = track.stage == config_.stable_stage || track.stage == config_.stable_stage + 1;
  track.is_output = output_stage(track.stage);
  track.output_position = confirmed_now && !track.is_static ? Vec2f(track.x.head<2>()) : track.carried_position;
  track.output_yaw_rad = track.box_yaw_rad;
  track.phase = phase_of(track.stage, config_);
}

void Tracker::spawn_tracks(const FrameInput& input, FrameReport& report) noexcept {
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    if (used_[i] != 0U) continue;
    if (slots_.available() == 0) {
      ++report.spawns_refused;
      report.faults |= kFaultTrackCap;
      continue;
    }
    spawn(input, static_cast<std::uint32_t>(i));
    ++report.tracks_spawned;
  }
}

void Tracker::spawn(const FrameInput& input, std::uint32_t measurement) noexcept {
  const IndexPoolRef::Index slot = slots_.acquire();
  Track& t = tracks_[slot];
  const Vec2f z = positions_[measurement];
  StateVec x0 = StateVec::Zero();
  x0(kPx) = z.x();
  x0(kPy) = z.y();
  x0(kYawRate) = config_.initial_yaw_rate_radps;
  t.id = next_id_++;
  t.stage = kStageInit;
  t.x = x0;
  t.p = p0_;
  for (int j = 0; j < kModelCount; ++j) {
    t.models[j].x = x0;
    t.models[j].p = p0_;
    t.mode_probability[j] = config_.initial_mode_probability[j];
  }
  t.lifetime = 0;
  t.misses = 0;
  t.last_nis = 0.0F;
  t.label = kUnknownClass;
  t.label_score = 0.0F;
  t.history.clear();
  t.speeds.clear();
  t.first_position = z;
  t.frozen_noise_dt_s = 0.0F;
  t.spawned = true;
  associate(t, Gated{measurement, 0.0F}, input);
  update_static_and_output(t);
}

void Tracker::remove_redundant(FrameReport& report) noexcept {
  output_slots_.clear();
  unique_positions_.clear();
  redundant_.clear();
  for (std::size_t slot = 0; slot < tracks_.size(); ++slot) {
    // The reference's pool: every track of stage 1 .. stable_stage + 1, also those hidden
    // from the output (output_min_stage), so that a duplicate is removed while tentative.
    if (!slot_alive(slot) || tracks_[slot].stage > config_.stable_stage + 1) continue;
    output_slots_.push_back(static_cast<std::uint32_t>(slot));
    redundant_.push_back(0U);
  }
  const auto within = [](const Vec2f& a, const Vec2f& b, float d) {
    return std::fabs(a.x() - b.x()) <= d && std::fabs(a.y() - b.y()) <= d;
  };
  for (const std::uint32_t slot : output_slots_) {
    const Vec2f& p = tracks_[slot].output_position;
    bool known = false;
    for (const Vec2f& q : unique_positions_) known = known || within(p, q, config_.same_position_m);
    if (!known) unique_positions_.push_back(p);
  }
  for (const Vec2f& q : unique_positions_) {
    std::size_t keep = output_slots_.size();
    std::int32_t label = kUnknownClass;
    float label_score = 0.0F;
    for (std::size_t k = 0; k < output_slots_.size(); ++k) {
      const Track& t = tracks_[output_slots_[k]];
      if (!within(t.output_position, q, config_.merge_distance_m)) continue;
      if (keep == output_slots_.size() || t.lifetime > tracks_[output_slots_[keep]].lifetime) keep = k;
      if (t.label != kUnknownClass) {
        label = t.label;
        label_score = t.label_score;
      }
    }
    for (std::size_t k = 0; k < output_slots_.size(); ++k) {
      if (k != keep && within(tracks_[output_slots_[k]].output_position, q, config_.merge_distance_m)) {
        redundant_[k] = 1U;
      }
    }
    if (keep < output_slots_.size() && label != kUnknownClass) {
      tracks_[output_slots_[keep]].label = label;
      tracks_[output_slots_[keep]].label_score = label_score;
    }
  }
  for (std::size_t k = 0; k < output_slots_.size(); ++k) {
    if (redundant_[k] == 0U) continue;
    kill(tracks_[output_slots_[k]]);
    ++report.tracks_redundant;
  }
}

void Tracker::kill(Track& track) noexcept {
  track.stage = kStageDead;
  track.phase = TrackPhase::dead;
  track.is_output = false;
}

void Tracker::release_dead() noexcept {
  for (std::size_t slot = 0; slot < tracks_.size(); ++slot) {
    const auto index = static_cast<IndexPoolRef::Index>(slot);
    if (tracks_[slot].stage == kStageDead && slots_.in_use(index)) slots_.release(index);
  }
}

Status Tracker::collect_output(VectorRef<TrackOutput>& out) const noexcept { return collect(out, true); }

Status Tracker::collect_live(VectorRef<TrackOutput>& out) const noexcept { return collect(out, false); }

Status Tracker::collect(VectorRef<TrackOutput>& out, bool output_only) const noexcept {
  out.clear();
  Status status = Status::ok;
  for (std::size_t slot = 0; slot < tracks_.size(); ++slot) {
    const Track& t = tracks_[slot];
    if (t.stage == kStageDead || (output_only && !t.is_output)) continue;
    if (out.push_back(output_of(slot)) != Status::ok) status = Status::capacity_exceeded;
  }
  return status;
}

TrackOutput Tracker::output_of(std::size_t slot) const noexcept {
  const Track& t = tracks_[slot];
  TrackOutput o;
  o.id = t.id;
  o.slot = static_cast<std::uint32_t>(slot);
  o.measurement = t.frame_measurement;
  o.spawned = t.spawned;
  o.is_output = t.is_output;
  o.last_update_s = t.last_update_s;
  o.state = t.x;
  o.phase = t.phase;
  o.position = t.output_position;
  o.z_m = t.z_m;
  o.size_m = t.size_m;
  o.yaw_rad = t.output_yaw_rad;
  o.speed_mps = t.x(kSpeed);
  o.yaw_rate_radps = t.x(kYawRate);
  o.is_static = t.is_static;
  o.label = t.label;
  o.label_score = t.label_score;
  o.model = t.dominant_model();
  return o;
}

}  // namespace otl::track

#pragma once
// IMM-UKF-PDA multi-target tracker (Autoware imm_ukf_pda_track as used by Yang et al.,
// ITSC 2021), fixed-size, allocation-free after init().  docs/design/track.md.
//
//   Tracker tracker;
//   std::vector<unsigned char> buffer(Tracker::required_bytes(config));   // host; a static array on the ECU
//   otl::Arena arena(buffer.data(), buffer.size());
//   tracker.init(config, arena);
//   per frame: FrameInput in{t_s, frame, measurements, &sensor_to_world /* or nullptr */};
//              FrameReport report; tracker.step(in, report);      // gaps, clock faults: report.faults
//              tracker.collect_output(out);   // the output set; collect_live(out): every live track
//   Each TrackOutput says which measurement updated the track this frame (Measurement::index),
//   its slot, when it was last updated and its state: a caller needs nothing else.

#include <cstddef>
#include <cstdint>

#include "otl/core/arena.hpp"
#include "otl/core/classes.hpp"
#include "otl/core/geometry.hpp"
#include "otl/core/index_pool.hpp"
#include "otl/core/ring_buffer.hpp"
#include "otl/core/span.hpp"
#include "otl/core/static_vector.hpp"
#include "otl/core/status.hpp"
#include "otl/track/tracker_config.hpp"
#include "otl/track/ukf.hpp"

namespace otl::track {

using otl::kUnknownClass;  // the shared class vocabulary (otl/core/classes.hpp)

/// One detection of the frame, as the pipeline hands a cluster over: its centroid (the
/// measurement), its box and what the annotator said, plus an opaque index for the caller.
/// Sensor frame.  x_m, y_m, annotator_score and the box (and z_m when an ego pose is given)
/// must be finite; a measurement that is not is dropped alone and counted.
struct Measurement {
  float x_m = 0.0F;
  float y_m = 0.0F;
  float z_m = 0.0F;
  Box3 box;                                     ///< carried along, never used by the filter
  std::int32_t annotator_class = kUnknownClass; ///< 0 car, 1 pedestrian, 2 cyclist, kUnknownClass
  float annotator_score = 1.0F;                 ///< the annotator's score (IoU), 1.0 for unknown
  std::uint32_t index = 0;                      ///< caller's id (cluster index), not kNoMeasurement; echoed in the history and TrackOutput::measurement
};

/// TrackOutput::measurement of a track no measurement updated this frame (it coasted).
constexpr std::uint32_t kNoMeasurement = 0xFFFFFFFFU;

/// One frame of input.  timestamp_s should increase by at most config.max_dt_s; longer gaps,
/// repeated and backward timestamps are handled by the fault rules of docs/design/track.md.
struct FrameInput {
  double timestamp_s = 0.0;
  std::uint32_t frame = 0;                          ///< caller's frame number, echoed in the history
  Span<const Measurement> measurements;
  /// Sensor -> fixed tracking frame (ego pose); nullptr tracks in the sensor frame (reference).
  const RigidTransform* sensor_to_world = nullptr;
};

/// Lifecycle phase; the numeric stage follows the reference (Die 0, Init 1, 2..3 tentative,
/// Stable 4, Occlusion 5, coasting 6..9, Lost 10 with the default counts).
enum class TrackPhase : std::uint8_t { dead, initialised, tentative, confirmed, occluded, lost };

/// One association remembered by a track.
struct HistoryEntry {
  std::uint32_t frame = 0;              ///< FrameInput::frame
  std::uint32_t measurement_index = 0;  ///< Measurement::index
  std::int32_t annotator_class = kUnknownClass;
  float annotator_score = 0.0F;
};

/// Mean and covariance of one IMM mode.
struct ModelState {
  StateVec x = StateVec::Zero();
  StateCov p = StateCov::Identity();
};

struct Track {
  std::uint32_t id = 0;        ///< unique within a run, never reused (even after reset())
  std::uint8_t stage = 0;      ///< reference tracking_num, see TrackPhase
  TrackPhase phase = TrackPhase::dead;
  StateVec x = StateVec::Zero();   ///< merged IMM state, tracking frame
  StateCov p = StateCov::Identity();
  ModelState models[kModelCount];
  float mode_probability[kModelCount] = {0.0F, 0.0F, 0.0F};
  float predicted_mode_probability[kModelCount] = {0.0F, 0.0F, 0.0F};  ///< c_j of the last mixing
  std::uint32_t lifetime = 0;  ///< frames spent at stage >= 2
  std::uint32_t misses = 0;    ///< consecutive frames without a gated measurement
  float last_nis = 0.0F;       ///< NIS of the associated measurement (0 when none)

  bool is_static = false;      ///< reference static test (stable, old, slow)
  bool is_output = false;      ///< part of this frame's output set
  Vec2f output_position = Vec2f::Zero();  ///< filtered (stable, moving) or carried measurement position
  float output_yaw_rad = 0.0F;

  std::int32_t label = kUnknownClass;  ///< sticky: latest known annotator class
  float label_score = 0.0F;
  // Box estimate (output only): filtered size, centre height and heading, tracking frame.
  Vec3f size_m = Vec3f::Zero();  ///< length, width, height
  float size_var_m2 = 0.0F;      ///< variance of each size component
  float z_m = 0.0F;              ///< box centre height
  float z_var_m2 = 0.0F;
  float box_yaw_rad = 0.0F;      ///< box heading, pi ambiguity resolved against the motion / history
  float box_yaw_var_rad2 = 0.0F;

  Measurement carried;                  ///< the last associated measurement (sensor frame, as given)
  Vec2f carried_position = Vec2f::Zero();  ///< its centroid in the tracking frame
  float carried_yaw_rad = 0.0F;            ///< its box heading in the tracking frame
  StaticRingBuffer<HistoryEntry, kMaxHistory> history;  ///< associations, oldest first

  MotionModel dominant_model() const noexcept;

  // Internal bookkeeping (read-only for users).
  Vec2f first_position = Vec2f::Zero();  ///< spawn measurement, for the second initialisation
  float frozen_noise_dt_s = 0.0F;        ///< reference_process_noise: the dt Q was frozen at (0 = not yet)
  StaticRingBuffer<float, kMaxSpeedHistory> speeds;  ///< |v| history for the static test
  // This frame's association, for TrackOutput (set by step()).
  std::uint32_t frame_measurement = kNoMeasurement;  ///< Measurement::index associated this frame, or none
  double last_update_s = 0.0;                     ///< timestamp of the last frame with an association
  bool spawned = false;                           ///< started this frame
};

/// Health bits of one step (stable positions).
enum TrackFault : std::uint32_t {
  kFaultTimeNotIncreasing = 1U << 0,  ///< timestamp repeated or backward: this frame refused (remembered)
  /// dt > max_dt_s, frame processed: the clock re-anchored, tracks beyond their coasting
  /// budget closed, the rest coasted across (FrameReport::frames_missed, tracks_gap_closed)
  kFaultTimeGap = 1U << 1,
  kFaultNonFiniteTime = 1U << 2,      ///< timestamp or pose not finite: frame refused
  kFaultNonFiniteMeasurement = 1U << 3,  ///< some measurements skipped
  kFaultMeasurementCap = 1U << 4,     ///< more than max_measurements: the rest dropped
  kFaultTrackCap = 1U << 5,           ///< spawns refused: track table full
  kFaultGatedCap = 1U << 6,           ///< some gate held more than max_gated_per_track
  kFaultNumerical = 1U << 7,          ///< a track dropped: Cholesky failure or non-finite state
  kFaultExplosion = 1U << 8,          ///< a track dropped: covariance above explosion_threshold
  /// Frame processed: the first frame after a refused backward timestamp that continues the
  /// new time line; the clock re-anchored on it (dt = frame_interval_s() + time since the
  /// refused frame)
  kFaultClockBack = 1U << 9,
};
/// The bits that say the clock was re-anchored on a processed frame (no error: status ok).
constexpr std::uint32_t kFaultClockReanchored = kFaultTimeGap | kFaultClockBack;

/// What one step did.  Counters are for this frame only.
struct FrameReport {
  Status status = Status::ok;
  std::uint32_t faults = 0;           ///< TrackFault bits
  double dt_s = 0.0;                  ///< time the tracks were predicted over (0: first or refused frame)
  std::uint32_t frames_missed = 0;    ///< a gap: frames it is taken to have skipped (saturates at 2^32 - 1)
  std::size_t tracks_gap_closed = 0;  ///< a gap: tracks beyond their coasting budget, closed
  std::size_t tracks_bridged = 0;     ///< a gap: tracks coasted across it (frames_missed empty frames)
  std::size_t measurements_used = 0;  ///< accepted into this frame
  std::size_t measurements_below_score = 0;  ///< dropped by min_detection_score (not a fault)
  std::size_t measurements_dropped = 0;     ///< beyond max_measurements
  std::size_t measurements_non_finite = 0;  ///< skipped
  std::size_t tracks_spawned = 0;
  std::size_t spawns_refused = 0;     ///< track table full
  std::size_t gated_overflow = 0;     ///< gated measurements beyond the per-track cap (not used)
  std::size_t tracks_died = 0;        ///< lifecycle deaths (failed second init, misses, lost)
  std::size_t tracks_exploded = 0;
  std::size_t tracks_numerical = 0;
  std::size_t tracks_redundant = 0;   ///< removed by redundancy removal
  std::size_t live_tracks = 0;        ///< after the step
  std::size_t output_tracks = 0;
};

/// One track as the tracker hands it out after a step (collect_output: the output set,
/// collect_live: every live track), tracking frame.  Everything a caller needs to follow a
/// track from frame to frame; the Track behind it stays the tracker's.
struct TrackOutput {
  std::uint32_t id = 0;
  /// Its row of the track table, stable while the track lives; a later track may take the
  /// slot once it died (spawned says when), so per-track storage of a caller can be indexed
  /// by slot (< TrackerConfig::max_tracks).
  std::uint32_t slot = 0;
  /// Measurement::index of the measurement this frame's step updated it with (on its first
  /// frame the one it started from), kNoMeasurement when it coasted.
  std::uint32_t measurement = kNoMeasurement;
  bool spawned = false;     ///< started in this step (a new occupant of its slot)
  bool is_output = false;   ///< in the output set (collect_output's tracks)
  double last_update_s = 0.0;  ///< FrameInput::timestamp_s of the last step that updated it with a measurement
  StateVec state = StateVec::Zero();  ///< merged IMM mean [px, py, v, yaw, yaw rate] (state.hpp)
  TrackPhase phase = TrackPhase::dead;
  Vec2f position = Vec2f::Zero();
  float z_m = 0.0F;               ///< filtered box centre height
  Vec3f size_m = Vec3f::Zero();   ///< filtered box length, width, height
  float yaw_rad = 0.0F;           ///< filtered box heading (Track::box_yaw_rad)
  float speed_mps = 0.0F;
  float yaw_rate_radps = 0.0F;
  bool is_static = false;
  std::int32_t label = kUnknownClass;
  float label_score = 0.0F;
  MotionModel model = MotionModel::cv;
};

class Tracker {
 public:
  Tracker() noexcept = default;
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// Arena bytes init() takes for config.
  static std::size_t required_bytes(const TrackerConfig& config) noexcept;

  /// Validates config and takes all storage from arena; invalid_config or
  /// capacity_exceeded (arena too small), the tracker then stays uninitialised.
  Status init(const TrackerConfig& config, Arena& arena) noexcept;

  /// Forgets every track, the clock (last and refused timestamps, frame interval); ids keep
  /// counting (never reused).  The next frame is a first frame.
  void reset() noexcept;

  /// Runs one frame.  Refused frames (no track changes): not_initialized, non_finite_input
  /// (timestamp or pose), time_not_increasing (timestamp not after the last processed one;
  /// remembered, so that a clock that went back re-anchors on the next frame).  Otherwise
  /// the frame is processed — also after a gap (dt > max_dt_s) or a backward clock jump,
  /// which report.faults flags (kFaultClockReanchored) without an error status — and the
  /// status is the most severe condition met: numerical_failure (a track was dropped),
  /// non_finite_input (a measurement was dropped), capacity_exceeded (a cap was hit, what
  /// fitted was kept), ok.  Details and counters in report.
  Status step(const FrameInput& input, FrameReport& report) noexcept;

  /// step()'s time check on its own.  ok: a frame at timestamp_s with this pose would be
  /// processed, nothing changes.  Otherwise the frame is refused exactly as step() refuses
  /// it (report filled, a not-increasing timestamp remembered) and the status returned.
  /// A caller with work before step() (the pipeline) screens first, so both refuse alike.
  Status screen_time(double timestamp_s, const RigidTransform* sensor_to_world, FrameReport& report) noexcept;

  /// The frame period the gap rule counts missed frames with: dt of the last two
  /// consecutively processed frames (0 before there were two).
  double frame_interval_s() const noexcept { return interval_s_; }

  /// Copies the output set of the last step (tracks in slot order); capacity_exceeded when
  /// out is too small (what fits is kept).
  Status collect_output(VectorRef<TrackOutput>& out) const noexcept;
  /// Copies every live track of the last step, output or not (is_output says), in slot
  /// order; capacity_exceeded when out is too small (what fits is kept; max_tracks always fits).
  Status collect_live(VectorRef<TrackOutput>& out) const noexcept;

  // Inspection of the track table (tests, tools); collect_output / collect_live are the API.
  std::size_t slot_count() const noexcept { return tracks_.size(); }
  bool slot_alive(std::size_t slot) const noexcept { return slot < tracks_.size() && tracks_[slot].stage != 0; }
  const Track& track(std::size_t slot) const noexcept { return tracks_[slot]; }
  std::size_t live_tracks() const noexcept { return slots_.used(); }
  /// Ids handed out so far (the next track gets id next_id()).
  std::uint32_t next_id() const noexcept { return next_id_; }
  const TrackerConfig& config() const noexcept { return config_; }
  bool initialized() const noexcept { return initialized_; }

 private:
  struct Gated {
    std::uint32_t measurement = 0;  ///< index into the frame's accepted measurements
    float nis = 0.0F;
  };
  /// An accepted measurement keyed by its tracking-frame x (the gate's sorted index).
  struct ByX {
    float x = 0.0F;
    std::uint32_t measurement = 0;  ///< index into the frame's accepted measurements
  };
  struct Innovations {
    PositionInnovation model[kModelCount];
    int widest = 0;  ///< model whose S has the largest determinant (gating)
  };

  /// How the clock advances to a frame: refused (status), or the dt to predict over.
  struct ClockStep {
    Status status = Status::ok;
    std::uint32_t faults = 0;  ///< TrackFault clock bits
    double dt_s = 0.0;         ///< 0 on a first frame
    std::uint32_t missed = 0;  ///< a gap: frames missed
  };

  ClockStep clock_step(double timestamp_s, const RigidTransform* pose) const noexcept;
  /// Refuses the frame when clock says so (report filled, a not-increasing timestamp
  /// remembered); ok otherwise, nothing changed.
  Status refuse(const ClockStep& clock, double timestamp_s, FrameReport& report) noexcept;
  std::uint32_t gap_missed_frames(double dt_s) const noexcept;
  void bridge_gap(const ClockStep& clock, float step_dt, const FrameInput& input, FrameReport& report) noexcept;
  void accept_measurements(const FrameInput& input, FrameReport& report) noexcept;
  void update_track(Track& track, float dt, const FrameInput& input, FrameReport& report) noexcept;
  bool predict_track(Track& track, float dt, FrameReport& report) noexcept;
  bool innovations_for(Track& track, Innovations& inn, FrameReport& report) noexcept;
  void gate(const PositionInnovation& inn, StaticVector<Gated, kMaxGated>& gated, FrameReport& report) noexcept;
  /// The run [first, last) of by_x_ holding every measurement that can gate against inn.
  void gate_window(const PositionInnovation& inn, std::size_t& first, std::size_t& last) const noexcept;
  void second_initialisation(Track& track, const Gated& best, float dt) noexcept;
  void filter_update(Track& track, const Innovations& inn, const StaticVector<Gated, kMaxGated>& gated) noexcept;
  void associate(Track& track, const Gated& best, const FrameInput& input) noexcept;
  void update_box(Track& track, const Measurement& m, const FrameInput& input, bool first) const noexcept;
  bool output_stage(std::uint8_t stage) const noexcept;
  void advance_stage(Track& track, bool detected) noexcept;
  void update_static_and_output(Track& track) noexcept;
  void spawn_tracks(const FrameInput& input, FrameReport& report) noexcept;
  void spawn(const FrameInput& input, std::uint32_t measurement) noexcept;
  void remove_redundant(FrameReport& report) noexcept;
  void kill(Track& track) noexcept;
  void release_dead() noexcept;
  /// Appends the live tracks with is_output (output_only) or all of them to out.
  Status collect(VectorRef<TrackOutput>& out, bool output_only) const noexcept;
  TrackOutput output_of(std::size_t slot) const noexcept;

  TrackerConfig config_{};
  UnscentedWeights weights_{};
  MeasCov r_ = MeasCov::Identity();
  StateCov p0_ = StateCov::Identity();
  BoundedVector<Track> tracks_;
  BoundedIndexPool slots_;
  // Per-frame measurement scratch (accepted measurements only).
  BoundedVector<Vec2f> positions_;           ///< tracking frame
  BoundedVector<std::uint32_t> source_;      ///< index into FrameInput::measurements
  BoundedVector<std::uint8_t> used_;         ///< gated by some track: does not spawn
  BoundedVector<ByX> by_x_;                  ///< the accepted measurements sorted by x (gating)
  BoundedVector<std::uint32_t> output_slots_;  ///< redundancy removal: slots of the output set
  BoundedVector<Vec2f> unique_positions_;      ///< redundancy removal: position pool
  BoundedVector<std::uint8_t> redundant_;      ///< redundancy removal: per output, loses a group
  double last_time_s_ = 0.0;      ///< timestamp of the last processed frame
  double interval_s_ = 0.0;       ///< dt of the last normal step (no gap, no clock jump); 0 unknown
  double refused_time_s_ = 0.0;   ///< timestamp of the last frame refused as not increasing
  std::uint32_t frames_since_start_ = 0;  ///< processed frames since the first frame, reset() or a gap
  bool has_time_ = false;
  bool has_refused_time_ = false; ///< refused_time_s_ is set and no frame was processed since
  bool initialized_ = false;
  std::uint32_t next_id_ = 1;
};

/// Bits of self_test()'s result; 0 means every check passed.
enum TrackSelfTestFailure : std::uint32_t {
  kTrackSelfTestWeights = 1U << 0,     ///< unscented weights rejected
  kTrackSelfTestUkfStatus = 1U << 1,   ///< UKF prediction reported a failure
  kTrackSelfTestUkfValues = 1U << 2,   ///< UKF step off its hand-computed mean/covariance
  kTrackSelfTestKalman = 1U << 3,      ///< Kalman update off its hand-computed values
  kTrackSelfTestTracker = 1U << 4,     ///< five-frame tracker run did not confirm one track
};

/// Embedded self-test: one UKF step and one Kalman update against hand-computed numbers,
/// plus a five-frame tracker run on a static 8 KiB buffer.  Returns TrackSelfTestFailure bits.
std::uint32_t self_test() noexcept;

}  // namespace otl::track

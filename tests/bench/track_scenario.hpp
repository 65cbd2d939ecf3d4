#pragma once
// Fixed tracker scenarios and a digest of everything the tracker holds, shared by the track
// bench (bench_track.cpp: what is timed) and the digest test (test_track_digest.cpp: that a
// speed change leaves every track bit-identical).  Host only (std::vector).
//
//   lane_frames():  the bench frame, 64 targets on parallel lanes 4 m apart at 5..12 m/s and
//                   136 uniform clutter points, 200 measurements a frame at 10 Hz.
//   mixed_frames(): every code path the lanes leave out: turning, stopping and crossing
//                   targets, misses, clutter spawns, annotator classes and scores, an ego pose
//                   that turns, a non-finite measurement, a 5-frame gap, a repeated and a
//                   backward timestamp (the clock re-anchors), frames without detections.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "otl/core/crc32.hpp"
#include "otl/core/random.hpp"
#include "otl/track/tracker.hpp"

namespace otl::track::scenario {

constexpr int kLaneTargets = 64;
constexpr int kLaneMeasurements = 200;
constexpr double kLaneDt = 0.1;

/// One frame of a scenario: its time, pose and measurements.
struct ScenarioFrame {
  double timestamp_s = 0.0;
  bool has_pose = false;
  RigidTransform pose;
  std::vector<Measurement> measurements;

  FrameInput input(std::uint32_t frame) const {
    FrameInput in;
    in.timestamp_s = timestamp_s;
    in.frame = frame;
    in.measurements = Span<const Measurement>(measurements.data(), measurements.size());
    in.sensor_to_world = has_pose ? &pose : nullptr;
    return in;
  }
};

/// The bench's frames: targets on a grid driving at 5..12 m/s, plus uniform clutter.
inline std::vector<ScenarioFrame> lane_frames(int count) {
  Pcg32 rng(6, 42);
  std::vector<ScenarioFrame> frames(static_cast<std::size_t>(count));
  for (int f = 0; f < count; ++f) {
    ScenarioFrame& frame = frames[static_cast<std::size_t>(f)];
    frame.timestamp_s = f * kLaneDt;
    for (int i = 0; i < kLaneMeasurements; ++i) {
      Measurement z;
      if (i < kLaneTargets) {
        const float speed = 5.0F + 0.11F * static_cast<float>(i);
        z.x_m = -60.0F + speed * static_cast<float>(f * kLaneDt) + 0.15F * static_cast<float>(rng.normal());
        z.y_m = -126.0F + 4.0F * static_cast<float>(i) + 0.15F * static_cast<float>(rng.normal());
      } else {
        z.x_m = rng.uniform_float(-80.0F, 80.0F);
        z.y_m = rng.uniform_float(-130.0F, 130.0F);
      }
      z.index = static_cast<std::uint32_t>(i);
      frame.measurements.push_back(z);
    }
  }
  return frames;
}

/// The mixed scenario (see the file comment), 100 frames at 10 Hz (86 of them given).
inline std::vector<ScenarioFrame> mixed_frames() {
  constexpr int kFrames = 100;
  constexpr int kTargets = 24;
  Pcg32 rng(11, 3);
  std::vector<ScenarioFrame> frames;
  double t = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    ScenarioFrame frame;
    // Clock faults: frame 30 repeats frame 29's time, 31 goes back 0.5 s (refused), 32
    // continues the new time line (re-anchored); frames 60..62 (0.4 s: a gap for a short
    // max_dt_s, tracks bridge it) and 72..82 (1.2 s: a gap for the default) are missing.
    if (f == 31) {
      t -= 0.5;
    } else if (f != 30) {
      t += 0.1;
    }
    if ((f >= 60 && f < 63) || (f >= 72 && f < 83)) continue;
    frame.timestamp_s = t;
    // Ego: the sensor drives along a gentle curve from frame 10 on.
    if (f >= 10) {
      const float yaw = 0.01F * static_cast<float>(f - 10);
      frame.has_pose = true;
      frame.pose.rotation << std::cos(yaw), -std::sin(yaw), 0.0F, std::sin(yaw), std::cos(yaw), 0.0F, 0.0F, 0.0F,
          1.0F;
      frame.pose.translation = Vec3f(0.5F * static_cast<float>(f - 10), 0.02F * static_cast<float>(f - 10), 0.1F);
    }
    const bool blind = f == 45 || f == 46;  // no detections at all
    for (int i = 0; i < kTargets && !blind; ++i) {
      if (rng.uniform_float() < 0.08F) continue;  // missed
      const double time = 0.1 * f;
      const double speed = i % 6 == 5 ? (time < 4.0 ? 6.0 : 0.0) : 2.0 + 0.5 * (i % 7);
      const double yaw_rate = i % 3 == 1 ? 0.25 : (i % 3 == 2 ? -0.15 : 0.0);
      const double heading = 0.3 * i + yaw_rate * time;
      const double travelled = speed * (time < 4.0 || i % 6 != 5 ? time : 4.0);
      Measurement z;
      z.x_m = static_cast<float>(-30.0 + 6.0 * (i % 6) + travelled * std::cos(heading)) +
              0.12F * static_cast<float>(rng.normal());
      z.y_m = static_cast<float>(-30.0 + 9.0 * (i / 6) + travelled * std::sin(heading)) +
              0.12F * static_cast<float>(rng.normal());
      z.z_m = -0.8F + 0.05F * static_cast<float>(rng.normal());
      z.box.center = Vec3f(z.x_m, z.y_m, z.z_m);
      z.box.size = Vec3f(i % 4 == 0 ? 0.6F : 4.2F, i % 4 == 0 ? 0.6F : 1.8F, i % 4 == 0 ? 1.7F : 1.5F);
      z.box.yaw_rad = static_cast<float>(heading) + (rng.uniform_float() < 0.3F ? 3.14159265F : 0.0F);
      z.annotator_class = i % 4 == 0 ? 1 : (rng.uniform_float() < 0.5F ? 0 : kUnknownClass);
      z.annotator_score = z.annotator_class == kUnknownClass ? 1.0F : rng.uniform_float(0.3F, 0.9F);
      z.index = static_cast<std::uint32_t>(i);
      frame.measurements.push_back(z);
    }
    const int clutter = blind ? 0 : static_cast<int>(rng.uniform_u32(12));
    for (int c = 0; c < clutter; ++c) {
      Measurement z;
      z.x_m = rng.uniform_float(-60.0F, 60.0F);
      z.y_m = rng.uniform_float(-60.0F, 60.0F);
      z.box.center = Vec3f(z.x_m, z.y_m, -1.0F);
      z.box.size = Vec3f(0.5F, 0.5F, 0.5F);
      z.index = static_cast<std::uint32_t>(100 + c);
      frame.measurements.push_back(z);
    }
    if (f == 20 && !frame.measurements.empty()) frame.measurements[0].x_m = std::nanf("");
    frames.push_back(frame);
  }
  return frames;
}

/// Feeds the bytes of plain values into a CRC.
class Digest {
 public:
  template <class T>
  void add(const T& value) {
    crc_.update(&value, sizeof(T));
  }
  template <class Derived>
  void add_matrix(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      for (Eigen::Index r = 0; r < m.rows(); ++r) add(static_cast<float>(m(r, c)));
    }
  }
  std::uint32_t value() const { return crc_.value(); }

 private:
  Crc32 crc_;
};

/// Every field of a track that the filter, the lifecycle, the box estimate and the output
/// rules write (field by field: no padding bytes).
inline void add_track(Digest& d, const Track& t) {
  d.add(t.id);
  d.add(t.stage);
  d.add(static_cast<std::uint8_t>(t.phase));
  d.add_matrix(t.x);
  d.add_matrix(t.p);
  for (const ModelState& m : t.models) {
    d.add_matrix(m.x);
    d.add_matrix(m.p);
  }
  for (int j = 0; j < kModelCount; ++j) {
    d.add(t.mode_probability[j]);
    d.add(t.predicted_mode_probability[j]);
  }
  d.add(t.lifetime);
  d.add(t.misses);
  d.add(t.last_nis);
  d.add(static_cast<std::uint8_t>(t.is_static));
  d.add(static_cast<std::uint8_t>(t.is_output));
  d.add_matrix(t.output_position);
  d.add(t.output_yaw_rad);
  d.add(t.label);
  d.add(t.label_score);
  d.add_matrix(t.size_m);
  d.add(t.size_var_m2);
  d.add(t.z_m);
  d.add(t.z_var_m2);
  d.add(t.box_yaw_rad);
  d.add(t.box_yaw_var_rad2);
  d.add(t.carried.x_m);
  d.add(t.carried.y_m);
  d.add(t.carried.index);
  d.add_matrix(t.carried_position);
  d.add(t.carried_yaw_rad);
  d.add(static_cast<std::uint32_t>(t.history.size()));
  for (std::size_t i = 0; i < t.history.size(); ++i) {
    d.add(t.history[i].frame);
    d.add(t.history[i].measurement_index);
    d.add(t.history[i].annotator_class);
    d.add(t.history[i].annotator_score);
  }
  d.add_matrix(t.first_position);
  d.add(t.frozen_noise_dt_s);
  d.add(static_cast<std::uint32_t>(t.speeds.size()));
  for (std::size_t i = 0; i < t.speeds.size(); ++i) d.add(t.speeds[i]);
}

/// The step's status, fault bits, time and counters.
inline void add_report(Digest& d, const FrameReport& r) {
  d.add(static_cast<std::int32_t>(r.status));
  d.add(r.faults);
  d.add(r.dt_s);
  d.add(r.frames_missed);
  const std::size_t counters[] = {r.tracks_gap_closed,    r.tracks_bridged,     r.measurements_used,
                                  r.measurements_below_score, r.measurements_dropped, r.measurements_non_finite,
                                  r.tracks_spawned,       r.spawns_refused,     r.gated_overflow,
                                  r.tracks_died,          r.tracks_exploded,    r.tracks_numerical,
                                  r.tracks_redundant,     r.live_tracks,        r.output_tracks};
  for (const std::size_t c : counters) d.add(static_cast<std::uint64_t>(c));
}

/// Every live track in slot order (slot included: the output order follows it).
inline void add_tracker(Digest& d, const Tracker& tracker) {
  for (std::size_t slot = 0; slot < tracker.slot_count(); ++slot) {
    if (!tracker.slot_alive(slot)) continue;
    d.add(static_cast<std::uint32_t>(slot));
    add_track(d, tracker.track(slot));
  }
}

}  // namespace otl::track::scenario

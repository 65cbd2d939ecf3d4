#pragma once
// Test helpers for the tracker tests: a tracker with its own arena buffer, frame runner,
// and a scenario simulator + evaluator with ground truth generated in the test.

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/posix/arena_owned.hpp"
#include "otl/track/tracker.hpp"

namespace otl::track::test {

/// A Tracker initialised on a heap buffer owned by the harness (host tests only).
struct TrackerHarness : otl::posix::ArenaOwned<Tracker> {
  explicit TrackerHarness(const TrackerConfig& c = TrackerConfig{}) : ArenaOwned(c), tracker(object) {}
  Tracker& tracker;
  FrameReport report;

  Status step(double t_s, std::uint32_t frame, const std::vector<Measurement>& m,
              const RigidTransform* pose = nullptr) {
    FrameInput in;
    in.timestamp_s = t_s;
    in.frame = frame;
    in.measurements = Span<const Measurement>(m.data(), m.size());
    in.sensor_to_world = pose;
    return tracker.step(in, report);
  }

  const Track* find(std::uint32_t id) const {
    for (std::size_t s = 0; s < tracker.slot_count(); ++s) {
      if (tracker.slot_alive(s) && tracker.track(s).id == id) return &tracker.track(s);
    }
    return nullptr;
  }

  std::vector<const Track*> alive() const {
    std::vector<const Track*> out;
    for (std::size_t s = 0; s < tracker.slot_count(); ++s) {
      if (tracker.slot_alive(s)) out.push_back(&tracker.track(s));
    }
    return out;
  }
};

inline Measurement measurement(float x, float y, std::uint32_t index, std::int32_t cls = kUnknownClass,
                               float score = 1.0F) {
  Measurement m;
  m.x_m = x;
  m.y_m = y;
  m.index = index;
  m.annotator_class = cls;
  m.annotator_score = score;
  m.box.center = Vec3f(x, y, 0.0F);
  m.box.size = Vec3f(4.0F, 1.8F, 1.5F);
  return m;
}

/// Ground truth of one target: position at each frame in [first, first + positions.size()).
struct TargetTruth {
  int first_frame = 0;
  std::vector<Vec2f> positions;
  bool present(int frame) const {
    return frame >= first_frame && frame < first_frame + static_cast<int>(positions.size());
  }
  Vec2f at(int frame) const { return positions[static_cast<std::size_t>(frame - first_frame)]; }
};

/// Integrates speed(t) along heading(t) (Euler, 1 ms sub-steps) and samples every dt.
inline TargetTruth integrate_target(int first_frame, int frames, double dt, Vec2f start,
                                    const std::function<double(double)>& speed,
                                    const std::function<double(double)>& heading) {
  TargetTruth truth;
  truth.first_frame = first_frame;
  double x = start.x();
  double y = start.y();
  const int sub = 100;
  for (int k = 0; k < frames; ++k) {
    truth.positions.push_back(Vec2f(static_cast<float>(x), static_cast<float>(y)));
    for (int s = 0; s < sub; ++s) {
      const double t = (k + s / static_cast<double>(sub)) * dt;
      x += speed(t) * std::cos(heading(t)) * dt / sub;
      y += speed(t) * std::sin(heading(t)) * dt / sub;
    }
  }
  return truth;
}

struct ScenarioOptions {
  int frames = 100;
  double dt_s = 0.1;
  float noise_sigma_m = 0.15F;
  float miss_probability = 0.0F;
  float clutter_fraction = 0.0F;  ///< expected clutter measurements per target measurement
  float clutter_extent_m = 60.0F; ///< clutter uniform in [-extent, extent]^2
  int warmup_frames = 10;         ///< per target, excluded from the RMSE
  std::uint64_t seed = 1;
};

struct TargetScore {
  int frames_present = 0;
  int frames_tracked = 0;    ///< a confirmed track within 2 m
  int majority_frames = 0;   ///< frames tracked by the most frequent id
  int id_switches = 0;
  double rmse_m = 0.0;
  std::uint32_t majority_id = 0;
  double majority_fraction() const { return frames_present > 0 ? double(majority_frames) / frames_present : 0.0; }
};

struct ScenarioResult {
  std::vector<TargetScore> targets;
  std::size_t max_live_tracks = 0;
  std::size_t final_live_tracks = 0;
  Status worst_status = Status::ok;
};

/// Runs the tracker over the simulated measurements of truths and scores every target by
/// nearest confirmed track (<= 2 m) per frame.
inline ScenarioResult run_scenario(const TrackerConfig& config, const std::vector<TargetTruth>& truths,
                                   const ScenarioOptions& o) {
  TrackerHarness h(config);
  ScenarioResult result;
  result.targets.resize(truths.size());
  std::vector<std::uint32_t> last_id(truths.size(), 0);
  std::vector<std::map<std::uint32_t, int>> id_frames(truths.size());
  std::vector<double> sq(truths.size(), 0.0);
  std::vector<int> sq_n(truths.size(), 0);
  Pcg32 rng(o.seed, 77);
  for (int f = 0; f < o.frames; ++f) {
    std::vector<Measurement> meas;
    int present = 0;
    for (std::size_t i = 0; i < truths.size(); ++i) {
      if (!truths[i].present(f)) continue;
      ++present;
      if (rng.uniform_float() < o.miss_probability) continue;
      const Vec2f p = truths[i].at(f);
      meas.push_back(measurement(p.x() + o.noise_sigma_m * static_cast<float>(rng.normal()),
                                 p.y() + o.noise_sigma_m * static_cast<float>(rng.normal()),
                                 static_cast<std::uint32_t>(i)));
    }
    const int clutter = static_cast<int>(rng.poisson(static_cast<double>(o.clutter_fraction) * present));
    for (int c = 0; c < clutter; ++c) {
      meas.push_back(measurement(o.clutter_extent_m * (2.0F * rng.uniform_float() - 1.0F),
                                 o.clutter_extent_m * (2.0F * rng.uniform_float() - 1.0F),
                                 static_cast<std::uint32_t>(1000 + c)));
    }
    const Status s = h.step(f * o.dt_s, static_cast<std::uint32_t>(f), meas);
    if (s != Status::ok) result.worst_status = s;
    result.max_live_tracks = std::max(result.max_live_tracks, h.tracker.live_tracks());
    for (std::size_t i = 0; i < truths.size(); ++i) {
      if (!truths[i].present(f)) continue;
      TargetScore& score = result.targets[i];
      ++score.frames_present;
      const Vec2f truth = truths[i].at(f);
      const Track* best = nullptr;
      float best_d = 2.0F;
      for (const Track* t : h.alive()) {
        if (t->stage < config.stable_stage) continue;
        const float d = (t->x.head<2>() - truth).norm();
        if (d < best_d) {
          best_d = d;
          best = t;
        }
      }
      if (best == nullptr) continue;
      ++score.frames_tracked;
      ++id_frames[i][best->id];
      if (last_id[i] != 0 && last_id[i] != best->id) ++score.id_switches;
      last_id[i] = best->id;
      if (f - truths[i].first_frame >= o.warmup_frames) {
        sq[i] += static_cast<double>(best_d) * static_cast<double>(best_d);
        ++sq_n[i];
      }
    }
  }
  for (std::size_t i = 0; i < truths.size(); ++i) {
    for (const auto& kv : id_frames[i]) {
      if (kv.second > result.targets[i].majority_frames) {
        result.targets[i].majority_frames = kv.second;
        result.targets[i].majority_id = kv.first;
      }
    }
    result.targets[i].rmse_m = sq_n[i] > 0 ? std::sqrt(sq[i] / sq_n[i]) : 1e9;
  }
  result.final_live_tracks = h.tracker.live_tracks();
  return result;
}

}  // namespace otl::track::test

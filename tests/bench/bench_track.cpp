// Tracker hot path: one frame of 64 confirmed tracks x 200 measurements (64 target
// detections 4 m apart + 136 clutter points, track_scenario.hpp's lanes; max_tracks = 64 so
// the clutter's refused spawns keep the table at 64 tracks).  Baseline in the same run: 64
// plain 4-state constant-velocity Kalman filters with nearest-neighbour gating over the same
// 200 measurements.  Each case prints the state digest of its last frame: a speed change
// built from another commit with this file must print the same digests at the same --repeat
// (docs/benchmarks.md "## track"; tests/test_track_digest.cpp checks fixed runs).
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench.hpp"
#include "otl/track/tracker.hpp"
#include "track_scenario.hpp"

namespace {

using namespace otl::track;

using scenario::kLaneTargets;
using scenario::ScenarioFrame;
constexpr double kDt = scenario::kLaneDt;
volatile std::size_t g_sink = 0;

/// The baseline: x = (px, py, vx, vy), F = CV, Q white acceleration, H = position.
struct CvKalman {
  Eigen::Matrix<float, 4, 1> x = Eigen::Matrix<float, 4, 1>::Zero();
  Eigen::Matrix<float, 4, 4> p = Eigen::Matrix<float, 4, 4>::Identity();

  void step(const std::vector<Measurement>& frame, float dt) {
    Eigen::Matrix<float, 4, 4> f = Eigen::Matrix<float, 4, 4>::Identity();
    f(0, 2) = dt;
    f(1, 3) = dt;
    const float q = 2.25F;
    Eigen::Matrix<float, 4, 4> qm = Eigen::Matrix<float, 4, 4>::Zero();
    qm(0, 0) = qm(1, 1) = dt * dt * dt * dt / 4.0F * q;
    qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = dt * dt * dt / 2.0F * q;
    qm(2, 2) = qm(3, 3) = dt * dt * q;
    x = f * x;
    p = f * p * f.transpose() + qm;
    Eigen::Matrix2f s = p.topLeftCorner<2, 2>() + 0.0225F * Eigen::Matrix2f::Identity();
    MeasCov s_inv;
    float det = 0.0F;
    if (!invert_spd2(s, s_inv, det)) return;
    float best = 9.22F;
    int best_i = -1;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const Eigen::Vector2f nu(frame[i].x_m - x(0), frame[i].y_m - x(1));
      const float d = nu.dot(s_inv * nu);
      if (d < best) {
        best = d;
        best_i = static_cast<int>(i);
      }
    }
    if (best_i < 0) return;
    const Eigen::Vector2f nu(frame[static_cast<std::size_t>(best_i)].x_m - x(0),
                             frame[static_cast<std::size_t>(best_i)].y_m - x(1));
    const Eigen::Matrix<float, 4, 2> k = p.leftCols<2>() * s_inv;
    x += k * nu;
    p = p - k * s * k.transpose();
  }
};

struct TrackerRun {
  explicit TrackerRun(const TrackerConfig& c) : buffer(Tracker::required_bytes(c)), arena(buffer.data(), buffer.size()) {
    tracker.init(c, arena);
  }
  std::vector<unsigned char> buffer;
  otl::Arena arena;
  Tracker tracker;
  FrameReport report;
  int frame = 0;

  void step(const std::vector<ScenarioFrame>& frames) {
    const FrameInput in = frames[static_cast<std::size_t>(frame)].input(static_cast<std::uint32_t>(frame));
    tracker.step(in, report);
    g_sink = report.live_tracks;
    ++frame;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const otl::bench::Options options = otl::bench::parse_options(argc, argv);
  const int warmup = 20;
  const int frames_needed = warmup + 2 * (options.repeat + 1) + 2;
  const auto frames = scenario::lane_frames(frames_needed);

  // Baseline: 64 CV Kalman filters initialised on the targets.
  std::vector<CvKalman> kfs(kLaneTargets);
  for (int i = 0; i < kLaneTargets; ++i) {
    const Measurement& z = frames[0].measurements[static_cast<std::size_t>(i)];
    kfs[static_cast<std::size_t>(i)].x << z.x_m, z.y_m, 5.0F, 0.0F;
  }
  int kf_frame = 1;
  const auto kf_time = otl::bench::time_runs(options.repeat, [&] {
    const auto& m = frames[static_cast<std::size_t>(kf_frame++ % frames_needed)].measurements;
    for (CvKalman& kf : kfs) kf.step(m, static_cast<float>(kDt));
  });

  const auto run_tracker = [&](TrackerConfig config, const char* name) {
    TrackerRun run(config);
    for (int f = 0; f < warmup; ++f) run.step(frames);
    const auto t = otl::bench::time_runs(options.repeat, [&] { run.step(frames); });
    // The state digest of the last frame (tests/test_track_digest.cpp checks fixed runs):
    // equal before and after a speed change at the same --repeat, or the tracks moved.
    scenario::Digest digest;
    scenario::add_report(digest, run.report);
    scenario::add_tracker(digest, run.tracker);
    std::printf("  (%s: %zu live tracks, %zu measurements, status %s, %d frames, state digest 0x%08x)\n", name,
                run.report.live_tracks, run.report.measurements_used, otl::to_string(run.report.status), run.frame,
                digest.value());
    return t;
  };
  TrackerConfig config;
  config.max_tracks = kLaneTargets;
  const auto imm_time = run_tracker(config, "nearest");
  config.association = Association::all_gated;
  const auto all_time = run_tracker(config, "all_gated");
  TrackerConfig full;  // default caps: clutter spawns fill the table to 128
  const auto full_time = run_tracker(full, "default caps");

  otl::bench::report("64 CV Kalman filters x 200 measurements (baseline)", kf_time);
  otl::bench::report("IMM-UKF-PDA 64 tracks x 200 meas, nearest", imm_time, &kf_time);
  otl::bench::report("IMM-UKF-PDA 64 tracks x 200 meas, all_gated", all_time, &kf_time);
  otl::bench::report("IMM-UKF-PDA 200 meas, max_tracks 128 (clutter spawns)", full_time, &kf_time);
  return 0;
}

// Tracker hot path: one frame of 64 confirmed tracks x 200 measurements (64 target
// detections 4 m apart
// + 136 clutter points; max_tracks = 64 so the clutter's refused spawns keep the
// table at 64 tracks).  Baseline in the same run: 64 plain 4-state constant-velocity Kalman
// filters with nearest-neighbour gating over the same 200 measurements.
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench.hpp"
#include "otl/core/random.hpp"
#include "otl/track/tracker.hpp"

namespace {

using namespace otl::track;

constexpr int kTargets = 64;
constexpr int kMeasurements = 200;
constexpr double kDt = 0.1;
volatile std::size_t g_sink = 0;

/// Frames of measurements: targets on a grid driving at 5..12 m/s, plus uniform clutter.
std::vector<std::vector<Measurement>> make_frames(int count) {
  otl::Pcg32 rng(6, 42);
  std::vector<std::vector<Measurement>> frames(static_cast<std::size_t>(count));
  for (int f = 0; f < count; ++f) {
    auto& m = frames[static_cast<std::size_t>(f)];
    for (int i = 0; i < kMeasurements; ++i) {
      Measurement z;
      if (i < kTargets) {
        const float speed = 5.0F + 0.11F * static_cast<float>(i);
        z.x_m = -60.0F + speed * static_cast<float>(f * kDt) + 0.15F * static_cast<float>(rng.normal());
        z.y_m = -126.0F + 4.0F * static_cast<float>(i) + 0.15F * static_cast<float>(rng.normal());
      } else {
        z.x_m = rng.uniform_float(-80.0F, 80.0F);
        z.y_m = rng.uniform_float(-130.0F, 130.0F);
      }
      z.index = static_cast<std::uint32_t>(i);
      m.push_back(z);
    }
  }
  return frames;
}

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

  void step(const std::vector<std::vector<Measurement>>& frames) {
    const auto& m = frames[static_cast<std::size_t>(frame)];
    FrameInput in;
    in.timestamp_s = frame * kDt;
    in.frame = static_cast<std::uint32_t>(frame);
    in.measurements = otl::Span<const Measurement>(m.data(), m.size());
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
  const auto frames = make_frames(frames_needed);

  // Baseline: 64 CV Kalman filters initialised on the targets.
  std::vector<CvKalman> kfs(kTargets);
  for (int i = 0; i < kTargets; ++i) {
    kfs[static_cast<std::size_t>(i)].x << frames[0][static_cast<std::size_t>(i)].x_m,
        frames[0][static_cast<std::size_t>(i)].y_m, 5.0F, 0.0F;
  }
  int kf_frame = 1;
  const auto kf_time = otl::bench::time_runs(options.repeat, [&] {
    const auto& m = frames[static_cast<std::size_t>(kf_frame++ % frames_needed)];
    for (CvKalman& kf : kfs) kf.step(m, static_cast<float>(kDt));
  });

  const auto run_tracker = [&](TrackerConfig config, const char* name) {
    TrackerRun run(config);
    for (int f = 0; f < warmup; ++f) run.step(frames);
    const auto t = otl::bench::time_runs(options.repeat, [&] { run.step(frames); });
    std::printf("  (%s: %zu live tracks, %zu measurements, status %s)\n", name, run.report.live_tracks,
                run.report.measurements_used, otl::to_string(run.report.status));
    return t;
  };
  TrackerConfig config;
  config.max_tracks = kTargets;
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

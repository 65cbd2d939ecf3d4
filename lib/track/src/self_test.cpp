#include <cmath>

#include "otl/track/tracker.hpp"

namespace otl::track {
namespace {

bool near(float a, float b, float tol) noexcept { return std::fabs(a - b) <= tol; }

/// One stationary target at (10, 5), five frames: Init, 2, 3, Stable, Stable with id 1.
bool tracker_run() noexcept {
  alignas(16) static unsigned char buffer[8192];
  TrackerConfig config;
  config.max_tracks = 4;
  config.max_measurements = 4;
  if (Tracker::required_bytes(config) > sizeof(buffer)) return false;
  Arena arena(buffer, sizeof(buffer));
  static Tracker tracker;
  if (tracker.init(config, arena) != Status::ok) return false;
  Measurement m;
  m.x_m = 10.0F;
  m.y_m = 5.0F;
  FrameReport report;
  for (std::uint32_t k = 0; k < 5; ++k) {
    FrameInput in;
    in.timestamp_s = 0.1 * k;
    in.frame = k;
    in.measurements = Span<const Measurement>(&m, 1);
    if (tracker.step(in, report) != Status::ok) return false;
  }
  if (tracker.live_tracks() != 1 || !tracker.slot_alive(0)) return false;
  const Track& t = tracker.track(0);
  return t.id == 1 && t.phase == TrackPhase::confirmed && near(t.x(kPx), 10.0F, 1e-3F) && near(t.x(kPy), 5.0F, 1e-3F);
}

}  // namespace

std::uint32_t self_test() noexcept {
  std::uint32_t failures = 0;
  // UKF step, CV model, x = (1, 2, 3, 0, 0), P = I, dt = 0.1, Q = 0 (hand computation in
  // docs/design/track.md).  px = 1 + v dt cos(yaw): the yaw sigma points at +-s bend it by
  // v dt (cos s - 1) ~ -v dt s^2 / 2 each, so the mean gets the second-order term
  // -v dt var(yaw) / 2 = -0.15: px = 1.15.  P(px, px) = 1 + dt^2 var(v) + (beta - alpha^2) 0.15^2
  // = 1.055, P(py, py) = 1 + (v dt)^2 = 1.09, P(px, v) = dt = 0.1, P(py, yaw) = v dt = 0.3,
  // P(yaw rate) = 0 (CV forces it to 0); neglected terms are O(s^2) ~ 3e-5.
  UnscentedWeights w;
  if (UnscentedWeights::make(0.0025, 2.0, 0.0, w) != Status::ok) failures |= kTrackSelfTestWeights;
  StateVec x;
  x << 1.0F, 2.0F, 3.0F, 0.0F, 0.0F;
  StateCov p = StateCov::Identity();
  if (ukf_predict(w, MotionModel::cv, 0.1F, StateCov::Zero(), x, p) != Status::ok) failures |= kTrackSelfTestUkfStatus;
  const float tol = 1e-4F;
  if (!near(x(kPx), 1.15F, tol) || !near(x(kPy), 2.0F, tol) || !near(p(kPx, kPx), 1.055F, tol) ||
      !near(p(kPy, kPy), 1.09F, 2e-4F) || !near(p(kPx, kSpeed), 0.1F, tol) || !near(p(kPy, kYaw), 0.3F, tol) ||
      !near(p(kYawRate, kYawRate), 0.0F, tol)) {
    failures |= kTrackSelfTestUkfValues;
  }
  // Kalman update of P = I with R = 0.0225 I at z = (2, 2): gain 1 / 1.0225 on the position.
  StateVec y = StateVec::Zero();
  StateCov q = StateCov::Identity();
  PositionInnovation inn;
  MeasCov r = MeasCov::Identity() * 0.0225F;
  if (position_innovation(y, q, r, inn) != Status::ok) failures |= kTrackSelfTestKalman;
  kalman_update(inn, MeasVec(2.0F, 2.0F), y, q);
  if (!near(y(kPx), 2.0F / 1.0225F, tol) || !near(q(kPx, kPx), 0.0225F / 1.0225F, tol)) failures |= kTrackSelfTestKalman;
  if (!tracker_run()) failures |= kTrackSelfTestTracker;
  return failures;
}

}  // namespace otl::track

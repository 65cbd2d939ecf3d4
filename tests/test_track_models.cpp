// Motion models, process noise, unscented weights and the fixed-size Cholesky against
// hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>

#include "otl/track/motion_model.hpp"
#include "otl/track/ukf.hpp"

using namespace otl::track;

namespace {

StateVec state(float px, float py, float v, float yaw, float yaw_rate) {
  StateVec x;
  x << px, py, v, yaw, yaw_rate;
  return x;
}

}  // namespace

TEST_CASE("wrap_angle maps to [-pi, pi]", "[track][models]") {
  CHECK(wrap_angle(3.5F) == Approx(3.5 - 2.0 * kPi).margin(1e-6));
  CHECK(wrap_angle(-3.5F) == Approx(-3.5 + 2.0 * kPi).margin(1e-6));
  CHECK(wrap_angle(7.0F) == Approx(7.0 - 2.0 * kPi).margin(1e-6));
  CHECK(wrap_angle(0.25F) == 0.25F);
  CHECK(std::fabs(wrap_angle(100.0)) <= kPi);
}

TEST_CASE("CV prediction: straight line at the current heading, yaw rate forced to 0", "[track][models]") {
  // 3-4-5 heading: cos = 0.6, sin = 0.8; v = 5, dt = 0.5 -> +1.5, +2.0.
  const StateVec x = predict_state(MotionModel::cv, state(1.0F, 2.0F, 5.0F, std::atan2(4.0F, 3.0F), 0.7F), 0.5F);
  CHECK(x(kPx) == Approx(2.5F).margin(1e-6));
  CHECK(x(kPy) == Approx(4.0F).margin(1e-6));
  CHECK(x(kSpeed) == 5.0F);
  CHECK(x(kYaw) == Approx(std::atan2(4.0F, 3.0F)));
  CHECK(x(kYawRate) == 0.0F);
}

TEST_CASE("CTRV prediction: arc of radius v / yaw rate", "[track][models]") {
  // v = 2, yaw rate 0.5, dt = 1 from yaw 0: px = 4 sin 0.5 = 1.917702, py = 4 (1 - cos 0.5) = 0.489670.
  const StateVec x = predict_state(MotionModel::ctrv, state(0.0F, 0.0F, 2.0F, 0.0F, 0.5F), 1.0F);
  CHECK(x(kPx) == Approx(1.917702F).margin(1e-5));
  CHECK(x(kPy) == Approx(0.489670F).margin(1e-5));
  CHECK(x(kYaw) == Approx(0.5F));
  CHECK(x(kYawRate) == 0.5F);
  CHECK(x(kSpeed) == 2.0F);

  SECTION("heading is wrapped") {
    const StateVec w = predict_state(MotionModel::ctrv, state(0.0F, 0.0F, 1.0F, 3.0F, 1.0F), 0.5F);
    CHECK(w(kYaw) == Approx(3.5 - 2.0 * kPi).margin(1e-6));
  }
  SECTION("|yaw rate| <= 0.001 falls back to the straight line") {
    const StateVec s = predict_state(MotionModel::ctrv, state(0.0F, 0.0F, 2.0F, 0.0F, 0.0005F), 1.0F);
    CHECK(s(kPx) == Approx(2.0F).margin(1e-6));
    CHECK(s(kPy) == 0.0F);
    CHECK(s(kYaw) == Approx(0.0005F));
  }
}

TEST_CASE("RM prediction: stands still, speed and yaw rate forced to 0", "[track][models]") {
  const StateVec x = predict_state(MotionModel::rm, state(3.0F, -2.0F, 4.0F, 1.0F, 0.3F), 0.1F);
  CHECK(x(kPx) == 3.0F);
  CHECK(x(kPy) == -2.0F);
  CHECK(x(kSpeed) == 0.0F);
  CHECK(x(kYaw) == 1.0F);
  CHECK(x(kYawRate) == 0.0F);
}

TEST_CASE("process noise: white-acceleration blocks, resolved along the heading", "[track][models]") {
  // sigma_a = 1.5 (var 2.25), sigma_yaw_acc = 1.5, dt = 0.1.
  const StateCov q0 = process_noise(1.5F, 1.5F, 0.0F, 0.1F);
  CHECK(q0(kPx, kPx) == Approx(1e-4 / 4.0 * 2.25));
  CHECK(q0(kPy, kPy) == Approx(0.0).margin(1e-12));
  CHECK(q0(kPx, kSpeed) == Approx(1e-3 / 2.0 * 2.25));
  CHECK(q0(kSpeed, kSpeed) == Approx(0.01 * 2.25));
  CHECK(q0(kYaw, kYaw) == Approx(1e-4 / 4.0 * 2.25));
  CHECK(q0(kYaw, kYawRate) == Approx(1e-3 / 2.0 * 2.25));
  CHECK(q0(kYawRate, kYawRate) == Approx(0.01 * 2.25));
  CHECK(q0(kPx, kYaw) == 0.0F);
  // At heading pi/2 the position noise moves to py (the reference's yaw-0 Q never does).
  const StateCov q90 = process_noise(1.5F, 1.5F, static_cast<float>(kPi / 2.0), 0.1F);
  CHECK(q90(kPx, kPx) == Approx(0.0).margin(1e-10));
  CHECK(q90(kPy, kPy) == Approx(1e-4 / 4.0 * 2.25));
  CHECK(q90(kPy, kSpeed) == Approx(1e-3 / 2.0 * 2.25));
  CHECK((q90 - q90.transpose()).cwiseAbs().maxCoeff() == 0.0F);
}

TEST_CASE("unscented weights of the reference (alpha 0.0025, beta 2, kappa 0)", "[track][ukf]") {
  UnscentedWeights w;
  REQUIRE(UnscentedWeights::make(0.0025, 2.0, 0.0, w) == otl::Status::ok);
  CHECK(w.lambda == Approx(-4.99996875).epsilon(1e-12));
  CHECK(w.mean_center == Approx(-159999.0).epsilon(1e-9));
  CHECK(w.outer == Approx(16000.0).epsilon(1e-9));
  CHECK(w.cov_center == Approx(-159996.0000063).epsilon(1e-12));
  CHECK(w.spread == Approx(std::sqrt(3.125e-5)).epsilon(1e-9));
  CHECK(w.mean_center + 2.0 * kStateDim * w.outer == Approx(1.0).epsilon(1e-9));
  SECTION("n + lambda <= 0 is rejected") {
    CHECK(UnscentedWeights::make(0.0, 2.0, 0.0, w) == otl::Status::invalid_config);
    CHECK(UnscentedWeights::make(1.0, 2.0, -5.0, w) == otl::Status::invalid_config);
    CHECK(UnscentedWeights::make(std::nan(""), 2.0, 0.0, w) == otl::Status::invalid_config);
  }
}

TEST_CASE("fixed-size Cholesky: L L^T == A, failure reported on non-SPD input", "[track][ukf]") {
  StateCovT<double> b;
  b << 4, 1, 0, 2, 1,  //
      0, 3, 1, 0, 2,   //
      1, 0, 5, 1, 0,   //
      2, 1, 0, 6, 1,   //
      0, 2, 1, 1, 7;
  const StateCovT<double> a = b * b.transpose() + StateCovT<double>::Identity();
  StateCovT<double> l;
  REQUIRE(cholesky_lower(a, l));
  CHECK((l * l.transpose() - a).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(l(0, 1) == 0.0);
  CHECK(l(0, 0) > 0.0);

  StateCovT<double> singular = a;
  singular(2, 2) = -1.0;
  CHECK_FALSE(cholesky_lower(singular, l));
  StateCovT<double> not_finite = a;
  not_finite(3, 3) = std::nan("");
  CHECK_FALSE(cholesky_lower(not_finite, l));
}

TEST_CASE("closed-form 2x2 inverse", "[track][ukf]") {
  MeasCov m;
  m << 2.0F, 0.5F, 0.5F, 1.0F;
  MeasCov inv;
  float det = 0.0F;
  REQUIRE(invert_spd2(m, inv, det));
  CHECK(det == Approx(1.75F));
  CHECK((m * inv - MeasCov::Identity()).cwiseAbs().maxCoeff() < 1e-6F);
  MeasCov indefinite;
  indefinite << 1.0F, 2.0F, 2.0F, 1.0F;
  CHECK_FALSE(invert_spd2(indefinite, inv, det));
}

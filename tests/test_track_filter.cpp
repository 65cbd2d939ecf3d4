// The unscented transform against a textbook double-precision oracle and against the
// Kalman filter on a linear model; PDA and IMM steps against hand-computed numbers.
#include <catch2/catch.hpp>

#include <cmath>

#include "imm_pda.hpp"
#include "otl/core/random.hpp"
#include "otl/track/tracker.hpp"

using namespace otl::track;

namespace {

using Vec5d = StateVecT<double>;
using Mat5d = StateCovT<double>;

/// Textbook UKF prediction over absolute sigma points, in double (docs/design/track.md).
void oracle_predict(double alpha, double beta, double kappa, MotionModel model, double dt, const Mat5d& q, Vec5d& x,
                    Mat5d& p) {
  const double n = kStateDim;
  const double lambda = alpha * alpha * (n + kappa) - n;
  Mat5d l;
  REQUIRE(cholesky_lower(p, l));
  Vec5d sigma[2 * kStateDim + 1];
  double wm[2 * kStateDim + 1];
  double wc[2 * kStateDim + 1];
  sigma[0] = x;
  wm[0] = lambda / (n + lambda);
  wc[0] = wm[0] + 1.0 - alpha * alpha + beta;
  for (int k = 0; k < kStateDim; ++k) {
    sigma[1 + k] = x + std::sqrt(n + lambda) * l.col(k);
    sigma[1 + kStateDim + k] = x - std::sqrt(n + lambda) * l.col(k);
  }
  Vec5d mean = Vec5d::Zero();
  for (int i = 0; i < 2 * kStateDim + 1; ++i) {
    if (i > 0) wm[i] = wc[i] = 1.0 / (2.0 * (n + lambda));
    sigma[i](kYaw) = wrap_angle(sigma[i](kYaw));
    sigma[i] += state_increment<double>(model, sigma[i], dt);
    mean += wm[i] * sigma[i];
  }
  mean(kYaw) = wrap_angle(mean(kYaw));
  Mat5d cov = q;
  for (int i = 0; i < 2 * kStateDim + 1; ++i) {
    Vec5d d = sigma[i] - mean;
    d(kYaw) = wrap_angle(d(kYaw));
    cov += wc[i] * d * d.transpose();
  }
  x = mean;
  p = cov;
}

StateCov random_spd(otl::Pcg32& rng, float scale) {
  StateCov b;
  for (int r = 0; r < kStateDim; ++r) {
    for (int c = 0; c < kStateDim; ++c) b(r, c) = rng.uniform_float() - 0.5F;
  }
  return scale * (b * b.transpose() + 0.2F * StateCov::Identity());
}

}  // namespace

TEST_CASE("self_test passes (one UKF step and one Kalman update, hand-computed)", "[track][ukf]") {
  CHECK(self_test() == 0U);
}

TEST_CASE("unscented_predict equals the textbook double UKF (alpha = 1, nonlinear models)", "[track][ukf]") {
  // alpha = 1 keeps the textbook form well conditioned in double, so it is an exact oracle.
  otl::Pcg32 rng(6, 1);
  UnscentedWeights w;
  REQUIRE(UnscentedWeights::make(1.0, 2.0, 0.0, w) == otl::Status::ok);
  for (int model = 0; model < kModelCount; ++model) {
    for (int trial = 0; trial < 20; ++trial) {
      StateVec x;
      x << 30.0F * rng.uniform_float() - 15.0F, 30.0F * rng.uniform_float() - 15.0F, 10.0F * rng.uniform_float(),
          4.0F * rng.uniform_float() - 2.0F, rng.uniform_float() - 0.5F;
      const StateCov p = random_spd(rng, 0.05F);
      const StateCov q = process_noise(1.5F, 1.5F, x(kYaw), 0.1F);
      StateVec x_ours = x;
      StateCov p_ours = p;
      REQUIRE(ukf_predict(w, static_cast<MotionModel>(model), 0.1F, q, x_ours, p_ours) == otl::Status::ok);
      Vec5d x_ref = x.cast<double>();
      Mat5d p_ref = p.cast<double>();
      oracle_predict(1.0, 2.0, 0.0, static_cast<MotionModel>(model), 0.1, q.cast<double>(), x_ref, p_ref);
      StateVec dx = x_ours - x_ref.cast<float>();
      dx(kYaw) = wrap_angle(dx(kYaw));
      CHECK(dx.cwiseAbs().maxCoeff() < 2e-5F);
      CHECK((p_ours - p_ref.cast<float>()).cwiseAbs().maxCoeff() < 2e-5F * (1.0F + p_ours.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("reference alpha 0.0025 in float stays close to the double oracle far from the origin", "[track][ukf]") {
  // The naive float sum over weights -159999 / 16000 would be off by ~0.5 m at 50 m.
  UnscentedWeights w;
  REQUIRE(UnscentedWeights::make(0.0025, 2.0, 0.0, w) == otl::Status::ok);
  StateVec x;
  x << 250.0F, -180.0F, 12.0F, 2.9F, 0.4F;
  otl::Pcg32 rng(6, 2);
  const StateCov p = random_spd(rng, 0.1F);
  const StateCov q = process_noise(1.5F, 1.5F, x(kYaw), 0.1F);
  StateVec x_ours = x;
  StateCov p_ours = p;
  REQUIRE(ukf_predict(w, MotionModel::ctrv, 0.1F, q, x_ours, p_ours) == otl::Status::ok);
  Vec5d x_ref = x.cast<double>();
  Mat5d p_ref = p.cast<double>();
  oracle_predict(0.0025, 2.0, 0.0, MotionModel::ctrv, 0.1, q.cast<double>(), x_ref, p_ref);
  CHECK(std::fabs(x_ours(kPx) - static_cast<float>(x_ref(kPx))) < 1e-4F);
  CHECK(std::fabs(x_ours(kPy) - static_cast<float>(x_ref(kPy))) < 1e-4F);
  CHECK((p_ours - p_ref.cast<float>()).cwiseAbs().maxCoeff() < 1e-4F);
}

TEST_CASE("UKF on a linear model equals the Kalman filter", "[track][ukf]") {
  // x' = A x + w: the unscented transform of a linear map is exact, so predicting with
  // the UKF and predicting with A P A^T + Q must agree over a whole filter run.
  StateCov a = StateCov::Identity();
  a(kPx, kSpeed) = 0.1F;
  a(kPy, kYaw) = 0.05F;
  a(kYaw, kYawRate) = 0.1F;
  a(kSpeed, kPx) = -0.02F;
  a(kYaw, kYaw) = 0.9F;  // mean-reverting heading and yaw rate: the heading stays far from +-pi
  a(kYawRate, kYawRate) = 0.9F;
  // Small Q keeps the yaw spread of the sigma points far from +-pi, where the heading wrap
  // (the one nonlinearity the UKF keeps even for a linear map) would start to matter.
  const StateCov q = 0.1F * process_noise(1.0F, 0.3F, 0.4F, 0.1F) + 1e-4F * StateCov::Identity();
  const auto increment = [&a](const StateVecT<double>& s) -> StateVecT<double> {
    return (a.cast<double>() - StateCovT<double>::Identity()) * s;
  };
  const MeasCov r = MeasCov::Identity() * 0.0225F;
  for (const double alpha : {0.0025, 0.5, 1.0}) {
    UnscentedWeights w;
    REQUIRE(UnscentedWeights::make(alpha, 2.0, 0.0, w) == otl::Status::ok);
    StateVec x_ukf;
    x_ukf << 1.0F, 2.0F, 0.5F, 0.2F, 0.1F;
    StateCov p_ukf = 0.5F * StateCov::Identity();
    StateVec x_kf = x_ukf;
    StateCov p_kf = p_ukf;
    otl::Pcg32 rng(6, 3);
    for (int step = 0; step < 30; ++step) {
      REQUIRE(unscented_predict(w, increment, q, x_ukf, p_ukf) == otl::Status::ok);
      x_kf = a * x_kf;
      p_kf = a * p_kf * a.transpose() + q;
      INFO("alpha " << alpha << " step " << step);
      CHECK((x_ukf - x_kf).cwiseAbs().maxCoeff() < 1e-4F);
      CHECK((p_ukf - p_kf).cwiseAbs().maxCoeff() < 1e-4F);
      const MeasVec z(x_kf(kPx) + 0.15F * static_cast<float>(rng.normal()),
                        x_kf(kPy) + 0.15F * static_cast<float>(rng.normal()));
      PositionInnovation inn_ukf;
      PositionInnovation inn_kf;
      REQUIRE(position_innovation(x_ukf, p_ukf, r, inn_ukf) == otl::Status::ok);
      REQUIRE(position_innovation(x_kf, p_kf, r, inn_kf) == otl::Status::ok);
      kalman_update(inn_ukf, z, x_ukf, p_ukf);
      kalman_update(inn_kf, z, x_kf, p_kf);
    }
    // The textbook gain on the same numbers: K = P H^T (H P H^T + R)^-1.
    PositionInnovation inn;
    REQUIRE(position_innovation(x_kf, p_kf, r, inn) == otl::Status::ok);
    const Eigen::Matrix<float, kStateDim, kMeasurementDim> pht = p_kf.leftCols<2>();
    const MeasCov s = p_kf.topLeftCorner<2, 2>() + r;
    CHECK((inn.gain * s - pht).cwiseAbs().maxCoeff() < 1e-5F);
  }
}

TEST_CASE("unscented_predict reports a non-positive-definite covariance and leaves the state", "[track][ukf]") {
  UnscentedWeights w;
  REQUIRE(UnscentedWeights::make(0.0025, 2.0, 0.0, w) == otl::Status::ok);
  StateVec x = StateVec::Constant(1.0F);
  StateCov p = StateCov::Identity();
  p(kYaw, kYaw) = -1.0F;
  const StateVec x_before = x;
  const StateCov p_before = p;
  CHECK(ukf_predict(w, MotionModel::cv, 0.1F, StateCov::Zero(), x, p) == otl::Status::numerical_failure);
  CHECK(x == x_before);
  CHECK(p == p_before);
  p = StateCov::Identity();
  p(kPx, kPx) = std::nanf("");
  CHECK(ukf_predict(w, MotionModel::cv, 0.1F, StateCov::Zero(), x, p) == otl::Status::numerical_failure);
  PositionInnovation inn;
  CHECK(position_innovation(x, p, MeasCov::Identity(), inn) == otl::Status::numerical_failure);
}

TEST_CASE("PDA update with one measurement, hand-computed", "[track][pda]") {
  // P = I, R = 0.0225 I -> S = 1.0225 I, K = [I / 1.0225; 0].  nu = (0.5, 0).
  ModelState mode;
  mode.x = StateVec::Zero();
  mode.p = StateCov::Identity();
  PositionInnovation inn;
  REQUIRE(position_innovation(mode.x, mode.p, MeasCov::Identity() * 0.0225F, inn) == otl::Status::ok);
  const detail::PdaParams params;  // gamma 9.22, P_G 0.99, P_D 0.9, reference formulas
  const double b = 2.0 * (1.0 - 0.9 * 0.99) / (9.22 * 0.9);  // 0.0262714
  const double e = std::exp(-0.5 * 0.25 / 1.0225);            // 0.884921
  const double beta1 = e / (b + e);
  const double beta0 = b / (b + e);
  const double k = 1.0 / 1.0225;
  const MeasVec z(0.5F, 0.0F);
  const float volume = detail::gate_volume(inn.determinant, params);
  CHECK(volume == Approx(kPi * std::sqrt(9.22 * 1.0225 * 1.0225)));
  const float likelihood = detail::pda_update(mode, inn, &z, 1, volume, params);
  CHECK(b == Approx(0.0262714).epsilon(1e-5));
  CHECK(mode.x(kPx) == Approx(k * beta1 * 0.5).epsilon(1e-5));
  CHECK(mode.x(kPy) == Approx(0.0).margin(1e-7));
  const double p_xx = beta0 * 1.0 + (1.0 - beta0) * (1.0 - k) + k * k * (beta1 - beta1 * beta1) * 0.25;
  CHECK(mode.p(kPx, kPx) == Approx(p_xx).epsilon(1e-5));
  CHECK(mode.p(kPy, kPy) == Approx(beta0 + (1.0 - beta0) * (1.0 - k)).epsilon(1e-5));
  CHECK(mode.p(kSpeed, kSpeed) == Approx(1.0));
  const double expected_likelihood =
      (1.0 - 0.9 * 0.99) / static_cast<double>(volume) + 0.9 * e / std::sqrt(2.0 * kPi * 1.0225 * 1.0225);
  CHECK(likelihood == Approx(expected_likelihood).epsilon(1e-5));
}

TEST_CASE("PDA without a measurement: reference shrinks P, fixed keeps it", "[track][pda]") {
  ModelState mode;
  mode.p = StateCov::Identity();
  PositionInnovation inn;
  REQUIRE(position_innovation(mode.x, mode.p, MeasCov::Identity() * 0.0225F, inn) == otl::Status::ok);
  detail::PdaParams params;
  const float lambda = detail::pda_update(mode, inn, nullptr, 0, 1.0F, params);
  CHECK(lambda == Approx(1.0 - 0.9 * 0.99));
  CHECK(mode.p(kPx, kPx) == Approx(1.0 - 1.0 / 1.0225).epsilon(1e-5));
  ModelState fixed_mode;
  fixed_mode.p = StateCov::Identity();
  params.reference_missed_covariance = false;
  detail::pda_update(fixed_mode, inn, nullptr, 0, 1.0F, params);
  CHECK(fixed_mode.p == StateCov::Identity());
  CHECK(fixed_mode.x == StateVec::Zero());
}

TEST_CASE("PDA with the textbook gate volume and normaliser", "[track][pda]") {
  detail::PdaParams params;
  params.reference_likelihood = false;
  CHECK(detail::gate_volume(4.0F, params) == Approx(kPi * 9.22 * 2.0));
  ModelState mode;
  mode.p = StateCov::Identity();
  PositionInnovation inn;
  REQUIRE(position_innovation(mode.x, mode.p, MeasCov::Identity() * 0.0225F, inn) == otl::Status::ok);
  const MeasVec z(0.0F, 0.0F);
  const float lambda = detail::pda_update(mode, inn, &z, 1, 10.0F, params);
  CHECK(lambda == Approx((1.0 - 0.891) / 10.0 + 0.9 / (2.0 * kPi * 1.0225)).epsilon(1e-5));
}

TEST_CASE("PDA over several gated measurements: beta-weighted innovation", "[track][pda]") {
  // Two measurements symmetric about the prediction: the combined innovation is 0, the
  // spread term inflates P along the measurement axis.
  ModelState mode;
  mode.p = StateCov::Identity();
  PositionInnovation inn;
  REQUIRE(position_innovation(mode.x, mode.p, MeasCov::Identity() * 0.0225F, inn) == otl::Status::ok);
  const MeasVec z[2] = {MeasVec(0.4F, 0.0F), MeasVec(-0.4F, 0.0F)};
  detail::PdaParams params;
  detail::pda_update(mode, inn, z, 2, 1.0F, params);
  CHECK(mode.x(kPx) == Approx(0.0).margin(1e-7));
  CHECK(mode.p(kPx, kPx) > mode.p(kPy, kPy));
}

TEST_CASE("IMM mixing with hand-computed weights, heading kept per mode", "[track][imm]") {
  const float transition[3][3] = {{0.9F, 0.05F, 0.05F}, {0.05F, 0.9F, 0.05F}, {0.05F, 0.05F, 0.9F}};
  const float mu[3] = {0.5F, 0.3F, 0.2F};
  ModelState in[3];
  for (int i = 0; i < 3; ++i) {
    in[i].x = StateVec::Zero();
    in[i].x(kPx) = static_cast<float>(i);
    in[i].x(kYaw) = 0.1F * static_cast<float>(i + 1);
    in[i].p = StateCov::Identity();
  }
  ModelState out[3];
  float predicted[3];
  detail::imm_mix(transition, mu, in, out, predicted);
  CHECK(predicted[0] == Approx(0.475));
  // Mode 0: c = 0.5*0.9 + 0.3*0.05 + 0.2*0.05 = 0.475; weights 0.947368, 0.031579, 0.021053.
  const double w0 = 0.45 / 0.475, w1 = 0.015 / 0.475, w2 = 0.010 / 0.475;
  const double px0 = w1 * 1.0 + w2 * 2.0;
  CHECK(out[0].x(kPx) == Approx(px0).epsilon(1e-5));
  CHECK(out[0].x(kYaw) == 0.1F);
  CHECK(out[2].x(kYaw) == 0.3F);
  const double spread = w0 * px0 * px0 + w1 * (1.0 - px0) * (1.0 - px0) + w2 * (2.0 - px0) * (2.0 - px0);
  CHECK(out[0].p(kPx, kPx) == Approx(1.0 + spread).epsilon(1e-5));
  // Heading differences are wrapped: modes at +3.1 and -3.1 rad are 0.083 rad apart.
  in[0].x(kYaw) = -3.1F;
  in[1].x(kYaw) = 3.1F;
  in[2].x(kYaw) = -3.0F;
  detail::imm_mix(transition, mu, in, out, predicted);
  CHECK(out[0].p(kYaw, kYaw) < 1.01F);
}

TEST_CASE("IMM merge, mode probabilities and floor", "[track][imm]") {
  ModelState models[3];
  for (int i = 0; i < 3; ++i) {
    models[i].x = StateVec::Zero();
    models[i].x(kPy) = static_cast<float>(i);
    models[i].x(kYaw) = 0.5F * static_cast<float>(i);
    models[i].p = StateCov::Identity();
  }
  float mu[3] = {0.2F, 0.7F, 0.1F};
  StateVec x;
  StateCov p;
  detail::imm_merge(models, mu, x, p);
  CHECK(x(kPy) == Approx(0.7 + 0.2));
  CHECK(x(kYaw) == 0.5F);  // heading of the most probable mode
  CHECK(detail::most_probable(mu) == 1);
  const float likelihood[3] = {1.0F, 1e-9F, 1.0F};
  const float prior[3] = {mu[0], mu[1], mu[2]};
  detail::update_mode_probabilities(mu, prior, likelihood, 1e-4F);
  CHECK(mu[0] == Approx(0.2 / 0.3).epsilon(1e-4));
  CHECK(mu[1] == 1e-4F);
  CHECK(mu[2] == Approx(0.1 / 0.3).epsilon(1e-4));
  const float nothing[3] = {0.0F, 0.0F, 0.0F};
  const float before = mu[0];
  detail::update_mode_probabilities(mu, prior, nothing, 1e-4F);
  CHECK(mu[0] == before);
}

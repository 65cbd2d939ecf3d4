#pragma once
// Unscented transform for the additive-noise UKF (n = 5, 2n + 1 = 11 sigma points) and
// the linear position measurement.  docs/design/track.md.
//
// Numerics.  With the reference alpha = 0.0025 the weights are W0 = -159999 and
// Wi = 16000: summing them over absolute sigma points in float loses everything (a 50 m
// position carries an error of about 160000 * 6e-8 * 50 m ~ 0.5 m).  unscented_predict()
// therefore works on deviations d_i = f(X_i) - f(X_0) only, with the algebraically
// identical forms
//     mean = f(X_0) + dbar,              dbar = sum_{i>=1} Wi d_i
//     P    = sum_{i>=1} Wi d_i d_i^T + (beta - alpha^2) dbar dbar^T + Q,
// and evaluates the sigma points in double (the second-order term dbar is amplified by
// 1/alpha^2, so it needs the extra bits; the Cortex-M7 target has a double FPU).  State and
// covariance are stored in float.  The square root of P is a hand-written fixed-size
// Cholesky that reports failure instead of asserting (no Eigen LLT, no heap).

#include <cmath>

#include "otl/core/status.hpp"
#include "otl/track/motion_model.hpp"
#include "otl/track/state.hpp"

namespace otl::track {

/// Scaled unscented-transform weights for n = kStateDim.
struct UnscentedWeights {
  double lambda = 0.0;            ///< alpha^2 (n + kappa) - n
  double spread = 0.0;            ///< sqrt(n + lambda): sigma points sit at x +- spread * L_i
  double mean_center = 0.0;       ///< W0 (mean)
  double cov_center = 0.0;        ///< W0 (covariance) = W0 + 1 - alpha^2 + beta
  double outer = 0.0;             ///< Wi, i = 1..2n (mean and covariance)
  double center_excess = 0.0;     ///< beta - alpha^2: the dbar dbar^T coefficient of the deviation form

  /// Weights for (alpha, beta, kappa); Status::invalid_config when n + lambda <= 0 or an
  /// argument is not finite.
  static Status make(double alpha, double beta, double kappa, UnscentedWeights& out) noexcept;
};

/// Lower Cholesky factor L (A = L L^T) of a symmetric N x N matrix; false (l unspecified)
/// when A is not numerically positive definite or not finite.  Only the lower triangle of a
/// is read.
template <class Scalar, int N>
bool cholesky_lower(const Eigen::Matrix<Scalar, N, N>& a, Eigen::Matrix<Scalar, N, N>& l) noexcept {
  l.setZero();
  for (int j = 0; j < N; ++j) {
    Scalar diag = a(j, j);
    for (int k = 0; k < j; ++k) diag -= l(j, k) * l(j, k);
    if (!(diag > Scalar(0)) || !std::isfinite(diag)) return false;
    const Scalar root = std::sqrt(diag);
    l(j, j) = root;
    for (int i = j + 1; i < N; ++i) {
      Scalar sum = a(i, j);
      for (int k = 0; k < j; ++k) sum -= l(i, k) * l(j, k);
      l(i, j) = sum / root;
    }
  }
  return true;
}

/// Closed-form inverse of a symmetric 2 x 2 matrix; false when its determinant is not
/// positive and finite (a covariance must be positive definite).  det_out receives det(m).
bool invert_spd2(const MeasCov& m, MeasCov& inverse, float& det_out) noexcept;

/// UKF prediction with an arbitrary increment function inc(x) = f(x) - x (double in,
/// double out; see state_increment), additive noise q.  On success x, p hold the predicted
/// mean (yaw wrapped) and the symmetrised covariance; Status::numerical_failure (x, p
/// untouched) when p has no Cholesky factor or the result is not finite.
template <class Increment>
Status unscented_predict(const UnscentedWeights& w, const Increment& increment, const StateCov& q, StateVec& x,
                         StateCov& p) noexcept {
  using Vec = StateVecT<double>;
  using Mat = StateCovT<double>;
  const Vec x0 = x.cast<double>();
  Mat root;
  if (!cholesky_lower(Mat(p.cast<double>()), root)) return Status::numerical_failure;
  const Vec base = increment(x0);
  Vec deviation[2 * kStateDim];
  Vec mean_deviation = Vec::Zero();
  for (int k = 0; k < kStateDim; ++k) {
    for (int side = 0; side < 2; ++side) {
      const Vec delta = (side == 0 ? w.spread : -w.spread) * root.col(k);
      Vec sigma = x0 + delta;
      sigma(kYaw) = wrap_angle(sigma(kYaw));
      Vec d = delta + (increment(sigma) - base);
      d(kYaw) = wrap_angle(d(kYaw));
      deviation[2 * k + side] = d;
      mean_deviation += w.outer * d;
    }
  }
  Mat cov = w.center_excess * (mean_deviation * mean_deviation.transpose());
  for (const Vec& d : deviation) cov += w.outer * (d * d.transpose());
  Vec mean = x0 + base + mean_deviation;
  mean(kYaw) = wrap_angle(mean(kYaw));
  const StateVec mean_f = mean.cast<float>();
  const StateCov cov_f = symmetrized<float, kStateDim>(cov.cast<float>() + q);
  if (!all_finite(mean_f) || !all_finite(cov_f)) return Status::numerical_failure;
  x = mean_f;
  p = cov_f;
  return Status::ok;
}

/// unscented_predict() with one of the three motion models.
Status ukf_predict(const UnscentedWeights& w, MotionModel model, float dt_s, const StateCov& q, StateVec& x,
                   StateCov& p) noexcept;

/// Predicted position measurement of a state: z = H x (H selects px, py), S = H P H^T + R,
/// the gain K = P H^T S^-1 and S^-1.  Linear, so the unscented transform of it is exact.
struct PositionInnovation {
  MeasVec predicted = MeasVec::Zero();
  MeasCov covariance = MeasCov::Identity();  ///< S
  MeasCov inverse = MeasCov::Identity();     ///< S^-1
  float determinant = 1.0F;                  ///< det S
  KalmanGain gain = KalmanGain::Zero();      ///< K

  /// Squared Mahalanobis distance (NIS) of measurement z.
  float nis(const MeasVec& z) const noexcept {
    const MeasVec nu = z - predicted;
    return nu.dot(inverse * nu);
  }
};

/// Fills out for state (x, p) and measurement noise r; Status::numerical_failure when S is
/// not positive definite.
Status position_innovation(const StateVec& x, const StateCov& p, const MeasCov& r, PositionInnovation& out) noexcept;

/// Plain Kalman update with one measurement z (yaw wrapped, covariance in Joseph-free form
/// P - K S K^T, symmetrised).
void kalman_update(const PositionInnovation& inn, const MeasVec& z, StateVec& x, StateCov& p) noexcept;

}  // namespace otl::track

#include "otl/track/ukf.hpp"

#include <cmath>

namespace otl::track {

Status UnscentedWeights::make(double alpha, double beta, double kappa, UnscentedWeights& out) noexcept {
  if (!std::isfinite(alpha) || !std::isfinite(beta) || !std::isfinite(kappa)) return Status::invalid_config;
  const double n = kStateDim;
  // n + lambda = alpha^2 (n + kappa) computed directly: forming lambda first and adding n
  // back cancels ~11 digits at alpha = 0.0025.
  const double scale = alpha * alpha * (n + kappa);
  if (!(scale > 0.0)) return Status::invalid_config;
  out.lambda = scale - n;
  out.spread = std::sqrt(scale);
  out.mean_center = 1.0 - n / scale;
  out.cov_center = out.mean_center + (1.0 - alpha * alpha + beta);
  out.outer = 1.0 / (2.0 * scale);
  out.center_excess = beta - alpha * alpha;
  return Status::ok;
}

bool invert_spd2(const MeasCov& m, MeasCov& inverse, float& det_out) noexcept {
  const float det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  det_out = det;
  if (!(det > 0.0F) || !std::isfinite(det) || !(m(0, 0) > 0.0F)) return false;
  inverse(0, 0) = m(1, 1) / det;
  inverse(1, 1) = m(0, 0) / det;
  inverse(0, 1) = -m(0, 1) / det;
  inverse(1, 0) = -m(1, 0) / det;
  return true;
}

Status ukf_predict(const UnscentedWeights& w, MotionModel model, float dt_s, const StateCov& q, StateVec& x,
                   StateCov& p) noexcept {
  const double dt = static_cast<double>(dt_s);
  // One instantiation per model: the model's branch is resolved once, not per sigma point.
  switch (model) {
    case MotionModel::cv:
      return unscented_predict(w, [dt](const StateVecT<double>& s) { return state_increment(MotionModel::cv, s, dt); },
                               q, x, p);
    case MotionModel::ctrv:
      return unscented_predict(w, [dt](const StateVecT<double>& s) { return state_increment(MotionModel::ctrv, s, dt); },
                               q, x, p);
    case MotionModel::rm:
      return unscented_predict(w, [dt](const StateVecT<double>& s) { return state_increment(MotionModel::rm, s, dt); },
                               q, x, p);
  }
  return unscented_predict(w, [model, dt](const StateVecT<double>& s) { return state_increment(model, s, dt); }, q,
                           x, p);
}

Status position_innovation(const StateVec& x, const StateCov& p, const MeasCov& r, PositionInnovation& out) noexcept {
  out.predicted = x.head<kMeasurementDim>();
  out.covariance = symmetrized<float, kMeasurementDim>(p.topLeftCorner<kMeasurementDim, kMeasurementDim>() + r);
  if (!invert_spd2(out.covariance, out.inverse, out.determinant)) return Status::numerical_failure;
  out.gain = p.leftCols<kMeasurementDim>() * out.inverse;
  return Status::ok;
}

void kalman_update(const PositionInnovation& inn, const MeasVec& z, StateVec& x, StateCov& p) noexcept {
  x += inn.gain * (z - inn.predicted);
  x(kYaw) = wrap_angle(x(kYaw));
  p = symmetrized<float, kStateDim>(p - inn.gain * inn.covariance * inn.gain.transpose());
}

}  // namespace otl::track

#pragma once
// The tracker's state vector and its vocabulary: x = [px, py, v, yaw, yaw_rate]
// (position in the tracking frame, speed along the heading, heading, heading rate),
// addressed by name (StateIndex), never by number.

#include <cmath>

#include "otl/core/eigen.hpp"

namespace otl::track {

/// Index of each state component in StateVec / StateCov.
enum StateIndex : int {
  kPx = 0,       ///< m, x in the tracking frame
  kPy = 1,       ///< m, y in the tracking frame
  kSpeed = 2,    ///< m/s along the heading (may be negative)
  kYaw = 3,      ///< rad, heading from +x, kept in [-pi, pi]
  kYawRate = 4,  ///< rad/s
  kStateDim = 5
};

/// Index of each component of the position measurement z = (px, py).
enum MeasurementIndex : int { kMx = 0, kMy = 1, kMeasurementDim = 2 };

template <class Scalar>
using StateVecT = Eigen::Matrix<Scalar, kStateDim, 1>;
template <class Scalar>
using StateCovT = Eigen::Matrix<Scalar, kStateDim, kStateDim>;

using StateVec = StateVecT<float>;
using StateCov = StateCovT<float>;
using MeasVec = Eigen::Matrix<float, kMeasurementDim, 1>;
using MeasCov = Eigen::Matrix<float, kMeasurementDim, kMeasurementDim>;
using KalmanGain = Eigen::Matrix<float, kStateDim, kMeasurementDim>;

static_assert(kStateDim == 5 && kMeasurementDim == 2, "the models below are written for this layout");
static_assert(kPx + 1 == kPy, "the measurement is the leading position block of the state");

constexpr double kPi = 3.14159265358979323846;

/// a wrapped to [-pi, pi] (IEEE remainder: exact, the same on every platform).  An angle
/// already within half the period is its own remainder (quotient 0; +-half rounds to the even
/// quotient 0), so it skips the library call — the same value bit for bit, and the tracker's
/// angles nearly always are.
template <class Scalar>
Scalar wrap_angle_to(Scalar a, Scalar period) noexcept {
  return std::fabs(a) <= period * Scalar(0.5) ? a : std::remainder(a, period);
}
inline float wrap_angle(float a) noexcept { return wrap_angle_to(a, static_cast<float>(2.0 * kPi)); }
inline double wrap_angle(double a) noexcept { return wrap_angle_to(a, 2.0 * kPi); }

/// True when every coefficient is finite.
template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) return false;
    }
  }
  return true;
}

/// (m + m^T) / 2: keeps a covariance exactly symmetric after a numerically asymmetric update.
template <class Scalar, int N>
Eigen::Matrix<Scalar, N, N> symmetrized(const Eigen::Matrix<Scalar, N, N>& m) noexcept {
  return (m + m.transpose()) * Scalar(0.5);
}

}  // namespace otl::track

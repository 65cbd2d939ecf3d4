#pragma once
// The three motion models of the IMM (CV, CTRV, RM) and their additive process noise.
// docs/design/track.md gives the equations.

#include <cstdint>

#include "otl/track/state.hpp"

namespace otl::track {

/// IMM mode order is fixed: CV, CTRV, RM (the order of the transition matrix rows).
enum class MotionModel : std::uint8_t {
  cv = 0,    ///< constant velocity: heading and speed kept, yaw rate forced to 0
  ctrv = 1,  ///< constant turn rate and velocity
  rm = 2,    ///< random motion: stands still, speed and yaw rate forced to 0
};
constexpr int kModelCount = 3;

/// CTRV falls back to the straight-line motion below this |yaw rate| (rad/s), like the reference.
constexpr float kCtrvMinYawRate = 0.001F;

/// f(x) - x for one model over dt: the increment of every component (the yaw increment is
/// not wrapped).  Position never enters the increment, which lets the unscented transform
/// work on sigma-point deviations only (see ukf.hpp).
template <class Scalar>
StateVecT<Scalar> state_increment(MotionModel model, const StateVecT<Scalar>& x, Scalar dt) noexcept;

/// f(x) itself, heading wrapped to [-pi, pi].
StateVec predict_state(MotionModel model, const StateVec& x, float dt) noexcept;

/// Additive process noise of a model driven by white longitudinal acceleration (sigma_a,
/// m/s^2) and white yaw acceleration (sigma_yaw_acc, rad/s^2) over dt, with the
/// acceleration resolved along heading yaw_rad.
StateCov process_noise(float sigma_a_mps2, float sigma_yaw_acc_radps2, float yaw_rad, float dt_s) noexcept;

}  // namespace otl::track

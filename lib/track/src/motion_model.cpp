#include "otl/track/motion_model.hpp"

#include <cmath>

namespace otl::track {

StateVec predict_state(MotionModel model, const StateVec& x, float dt) noexcept {
  StateVec out = x + state_increment(model, x, dt);
  out(kYaw) = wrap_angle(out(kYaw));
  return out;
}

StateCov process_noise(float sigma_a_mps2, float sigma_yaw_acc_radps2, float yaw_rad, float dt_s) noexcept {
  const float c = std::cos(yaw_rad);
  const float s = std::sin(yaw_rad);
  const float dt2 = dt_s * dt_s;
  const float dt3 = dt2 * dt_s;
  const float dt4 = dt3 * dt_s;
  const float var_a = sigma_a_mps2 * sigma_a_mps2;
  const float var_yaw = sigma_yaw_acc_radps2 * sigma_yaw_acc_radps2;
  StateCov q = StateCov::Zero();
  q(kPx, kPx) = dt4 / 4.0F * c * c * var_a;
  q(kPx, kPy) = dt4 / 4.0F * c * s * var_a;
  q(kPy, kPx) = q(kPx, kPy);
  q(kPy, kPy) = dt4 / 4.0F * s * s * var_a;
  q(kPx, kSpeed) = dt3 / 2.0F * c * var_a;
  q(kSpeed, kPx) = q(kPx, kSpeed);
  q(kPy, kSpeed) = dt3 / 2.0F * s * var_a;
  q(kSpeed, kPy) = q(kPy, kSpeed);
  q(kSpeed, kSpeed) = dt2 * var_a;
  q(kYaw, kYaw) = dt4 / 4.0F * var_yaw;
  q(kYaw, kYawRate) = dt3 / 2.0F * var_yaw;
  q(kYawRate, kYaw) = q(kYaw, kYawRate);
  q(kYawRate, kYawRate) = dt2 * var_yaw;
  return q;
}

}  // namespace otl::track

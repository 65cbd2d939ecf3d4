#include "otl/synth/det_trig.hpp"

#include <cmath>

namespace otl::synth {

double wrap_angle(double a) noexcept {
  if (!std::isfinite(a)) return a;
  const double turns = std::floor((a + kPi) / (2.0 * kPi));
  double w = a - turns * (2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  if (w > kPi) w -= 2.0 * kPi;
  return w;
}

}  // namespace otl::synth

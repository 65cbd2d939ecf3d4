#pragma once
// Deterministic trigonometry for the generator: the same bits on every platform, because
// only IEEE-754 + - * / and floor are used (with -ffp-contract=off).  libm's sin/cos/atan
// may differ in the last bit between glibc versions and architectures, and every value
// the generator writes (poses, rays, oxts) goes through these, so same seed -> same bytes
// on x86-64 and aarch64.  Accuracy: a few ulp in double for |x| < 1e5.

namespace otl::synth {

constexpr double kPi = 3.14159265358979323846;

double det_sin(double x) noexcept;
double det_cos(double x) noexcept;
/// atan(x) in (-pi/2, pi/2).
double det_atan(double x) noexcept;
/// atan2(y, x) in (-pi, pi]; 0 for (0, 0).
double det_atan2(double y, double x) noexcept;
/// Wraps an angle to (-pi, pi].
double wrap_angle(double a) noexcept;
/// Degrees to radians.
constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }

}  // namespace otl::synth

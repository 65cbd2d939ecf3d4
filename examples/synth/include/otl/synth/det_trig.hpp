#pragma once
// Deterministic trigonometry for the generator: every value it writes (poses, rays, oxts)
// goes through otl/core/det_math.hpp's det_sin/det_cos/det_atan/det_atan2 (the same bits on
// every platform), so same seed -> same bytes on x86-64 and aarch64.

#include "otl/core/det_math.hpp"

namespace otl::synth {

using otl::det_atan;
using otl::det_atan2;
using otl::det_cos;
using otl::det_sin;

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a) noexcept;
/// Degrees to radians.
constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }

}  // namespace otl::synth

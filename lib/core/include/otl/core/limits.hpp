#pragma once
// Every compile-time capacity of otl in one place.  Each can be lowered (or raised) with
// -D at build time; runtime configs may only ask for less, never for more.
// Modules add their caps here as they land.

#include <cstddef>

#ifndef OTL_MAX_POINTS_PER_FRAME
/// Largest LiDAR frame accepted (a KITTI HDL-64E sweep has about 120 000 points).
#define OTL_MAX_POINTS_PER_FRAME 131072
#endif

namespace otl {

constexpr std::size_t kMaxPointsPerFrame = OTL_MAX_POINTS_PER_FRAME;

static_assert(kMaxPointsPerFrame > 0, "OTL_MAX_POINTS_PER_FRAME must be positive");
static_assert(kMaxPointsPerFrame < (std::size_t{1} << 31), "point indices are 32-bit");

}  // namespace otl

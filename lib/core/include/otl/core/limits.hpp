#pragma once
// The frame-wide compile-time capacities (points, clusters); the tracker's and the
// forest's are in otl/track/limits.hpp and otl/orf/orf_limits.hpp (all listed in
// docs/architecture.md, "Limits").  Each can be lowered (or raised) with -D at build time;
// runtime configs may only ask for less, never for more.

#include <cstddef>

#ifndef OTL_MAX_POINTS_PER_FRAME
/// Largest LiDAR frame accepted (a KITTI HDL-64E sweep has about 120 000 points); at most
/// 2^23 (the grid clusterer packs a point index into 23 bits of its sort entries).
#define OTL_MAX_POINTS_PER_FRAME 131072
#endif

// --- cluster ---
#ifndef OTL_MAX_CLUSTERS_PER_FRAME
/// Most clusters one frame may produce (the runtime default asks for 1024).
#define OTL_MAX_CLUSTERS_PER_FRAME 8192
#endif
// --- end cluster ---

namespace otl {

constexpr std::size_t kMaxPointsPerFrame = OTL_MAX_POINTS_PER_FRAME;

constexpr std::size_t kMaxClustersPerFrame = OTL_MAX_CLUSTERS_PER_FRAME;  // cluster
static_assert(kMaxClustersPerFrame > 0, "OTL_MAX_CLUSTERS_PER_FRAME must be positive");  // cluster

static_assert(kMaxPointsPerFrame > 0, "OTL_MAX_POINTS_PER_FRAME must be positive");
static_assert(kMaxPointsPerFrame < (std::size_t{1} << 31), "point indices are 32-bit");

}  // namespace otl

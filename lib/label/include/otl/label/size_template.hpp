#pragma once
// Camera-free labeller for the `volumetric-only` wiring (issue 9, paper Fig. 5 ablation):
// a cluster is labelled by its box size alone.
//
// Default ranges (m), from the KITTI object statistics (car l 3.9 +- 0.4, w 1.6 +- 0.1,
// h 1.5 +- 0.1; pedestrian l 0.8 +- 0.2, w 0.7 +- 0.1, h 1.8 +- 0.1; cyclist l 1.8 +- 0.2,
// w 0.6 +- 0.1, h 1.7 +- 0.1), widened for what a LiDAR cluster measures: only the visible
// sides (a car seen from behind is short), the ground removal and the [-2, 0] m z clip shave
// 0.2-0.4 m of height, and the minimum-area rectangle of a sparse cluster can be loose.
// The defaults overlap only on a boundary (car width >= 1.2 > 1.0 >= ped/cyc width; ped and
// cyclist share the length 1.2 exactly), so "more than one fits" (-> unknown) is a corner case
// unless a user configuration makes the templates overlap.
//   car        length [2.2, 5.5]  width [1.2, 2.2]  height [0.8, 2.0]
//   pedestrian length [0.2, 1.2]  width [0.2, 1.0]  height [1.0, 2.0]
//   cyclist    length [1.2, 2.2]  width [0.2, 1.0]  height [1.0, 2.0]
// Length is the larger and width the smaller of the box's two horizontal sizes, whatever its
// yaw convention.

#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/status.hpp"
#include "otl/label/classes.hpp"

namespace otl::label {

/// Closed interval [min_m, max_m].
struct SizeRange {
  float min_m = 0.0F;
  float max_m = 0.0F;
  constexpr bool contains(float v) const noexcept { return v >= min_m && v <= max_m; }
};

/// One class's box: all three sizes must be inside their ranges.
struct SizeTemplate {
  SizeRange length;  ///< larger horizontal size
  SizeRange width;   ///< smaller horizontal size
  SizeRange height;
};

struct SizeTemplateConfig {
  /// Per class (car, pedestrian, cyclist); see the header comment for why these.
  SizeTemplate templates[kClassCount] = {
      {{2.2F, 5.5F}, {1.2F, 2.2F}, {0.8F, 2.0F}},
      {{0.2F, 1.2F}, {0.2F, 1.0F}, {1.0F, 2.0F}},
      {{1.2F, 2.2F}, {0.2F, 1.0F}, {1.0F, 2.0F}},
  };
  /// A disabled class is never returned.
  bool enabled[kClassCount] = {true, true, true};

  /// invalid_config when a range is not finite, negative or has min > max.
  Status validate() const noexcept;
};

/// The one enabled class whose template fits box, or kUnknownClass when none or more than
/// one fits (or box is not finite).
std::int32_t classify_by_size(const Box3& box, const SizeTemplateConfig& config) noexcept;

}  // namespace otl::label

#pragma once
// The object classes every module speaks of (docs/design/label.md): 0 car, 1 pedestrian,
// 2 cyclist, and kUnknownClass for "no label".  The same ids flow through the tracker, the
// label generator, the features' consumers and the forest, so they are defined here once;
// modules refer to these (label:: and track:: re-export them by name, never redefine them).

#include <cstddef>
#include <cstdint>

namespace otl {

/// "No label": a cluster no detection matched, a track without enough evidence.
constexpr std::int32_t kUnknownClass = -1;

/// Number of known classes; class ids are 0 .. kClassCount - 1.
constexpr std::size_t kClassCount = 3;

constexpr std::int32_t kCarClass = 0;
constexpr std::int32_t kPedestrianClass = 1;
constexpr std::int32_t kCyclistClass = 2;

/// True for 0 .. kClassCount - 1 (not for kUnknownClass or anything else).
constexpr bool is_known_class(std::int32_t class_id) noexcept {
  return class_id >= 0 && static_cast<std::size_t>(class_id) < kClassCount;
}

/// "car", "pedestrian", "cyclist", or "unknown" for any other id; never null.
const char* class_name(std::int32_t class_id) noexcept;

}  // namespace otl

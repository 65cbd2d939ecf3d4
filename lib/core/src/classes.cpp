#include "otl/core/classes.hpp"

namespace otl {

const char* class_name(std::int32_t class_id) noexcept {
  switch (class_id) {
    case kCarClass:
      return "car";
    case kPedestrianClass:
      return "pedestrian";
    case kCyclistClass:
      return "cyclist";
    default:
      return "unknown";
  }
}

}  // namespace otl

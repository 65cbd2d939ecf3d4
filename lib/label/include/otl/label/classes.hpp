#pragma once
// The label generator's names for the shared class vocabulary (otl/core/classes.hpp):
// re-exported so label code can say label::kUnknownClass; nothing is defined here.

#include "otl/core/classes.hpp"

namespace otl::label {

using otl::class_name;
using otl::is_known_class;
using otl::kCarClass;
using otl::kClassCount;
using otl::kCyclistClass;
using otl::kPedestrianClass;
using otl::kUnknownClass;

}  // namespace otl::label

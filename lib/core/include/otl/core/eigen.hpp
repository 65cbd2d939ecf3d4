#pragma once
// The only way otl code includes Eigen: eigen_assert is routed to OTL_ASSERT, so Eigen's
// own checks (index ranges, size mismatches) obey the same build-time policy and hook.
// Include this header before any Eigen header in every translation unit.

#include "otl/core/assert.hpp"

#ifndef eigen_assert
#define eigen_assert(x) OTL_ASSERT(x)
#endif

#include <Eigen/Core>
#include <Eigen/Geometry>

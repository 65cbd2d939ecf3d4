#pragma once
// Extraction of the 61-float descriptor of a point cluster (paper Table II).
// Pure functions over caller-owned views: no state, no allocation, no I/O.
//
// A cluster is a list of indices into a frame's points.  The batch form takes the
// clusters of a frame in compressed-row form: cluster k is
// indices[offsets[k] .. offsets[k + 1]), so offsets has (cluster count + 1) entries.

#include <cstddef>
#include <cstdint>

#include "otl/core/geometry.hpp"
#include "otl/core/span.hpp"
#include "otl/core/status.hpp"
#include "otl/features/feature_config.hpp"
#include "otl/features/feature_layout.hpp"

namespace otl::features {

/// Coordinates beyond ±100 km are refused (invalid_argument): no sensor sees that far, and
/// the bound keeps every squared term of the float computation finite.
constexpr float kMaxAbsCoordinateM = 1.0e5F;

/// Writes the descriptor of the cluster points[indices[i]] into out (kFeatureCount floats).
/// sensor_origin is the sensor position in the points' frame (f2 is measured from it).
/// Returns
///   ok                 out holds the descriptor (every value finite)
///   invalid_config     config.validate() failed
///   invalid_argument   out.size() != kFeatureCount (out is left untouched), or see below
///   empty_input        fewer than config.minimum_points indices
///   out_of_bounds      an index >= points.size()
///   non_finite_input   a referenced point has a NaN/Inf coordinate or intensity, or
///                      sensor_origin is not finite
///   invalid_argument   a referenced point has |x|, |y| or |z| > kMaxAbsCoordinateM
///   numerical_failure  a value overflowed to Inf (an intensity beyond ~1e19)
/// On every status but invalid_argument, out is written: the descriptor on ok, zeros otherwise.
Status extract(const FeatureConfig& config, PointView points, Span<const std::uint32_t> indices,
               const Vec3f& sensor_origin, Span<float> out) noexcept;

/// What extract_batch did.
struct BatchSummary {
  /// ok; invalid_config; invalid_argument (offsets empty, decreasing or past the end of
  /// indices: nothing written); capacity_exceeded (more clusters than output rows: the
  /// rows that fit were written, the rest counted in `dropped`).  Per-cluster outcomes
  /// are in the caller's row_status array, not here.
  Status status = Status::ok;
  std::size_t described = 0;       ///< rows with Status::ok
  std::size_t too_few_points = 0;  ///< rows with Status::empty_input
  std::size_t rejected = 0;        ///< rows with another failure (bad index, NaN/Inf, overflow)
  std::size_t dropped = 0;         ///< clusters without an output row
};

/// Describes every cluster of a frame: row k of `rows` (kFeatureCount floats each, row
/// major) and row_status[k] receive extract()'s output and status for cluster k, so rows
/// keep the clusters' order.  Capacity = min(rows.size() / kFeatureCount, row_status.size()).
BatchSummary extract_batch(const FeatureConfig& config, PointView points,
                           Span<const std::uint32_t> indices, Span<const std::uint32_t> offsets,
                           const Vec3f& sensor_origin, Span<float> rows,
                           Span<Status> row_status) noexcept;

}  // namespace otl::features

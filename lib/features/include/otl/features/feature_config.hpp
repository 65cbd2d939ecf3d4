#pragma once
// Configuration of the cluster descriptor.  The two conventions differ only in f3, f4 and
// the f6 histogram (docs/design/features.md; Q14-Q16 of docs/design/reference-code.md):
//   paper      covariance about the centroid in the sensor frame; inertia tensor of the
//              centred points divided by N; histogram as fractions of N; a constant
//              intensity puts all its mass in bin 0.
//   reference  the released research code value for value: f3 = PCA variances / N + c cᵀ,
//              f4 = unnormalised inertia tensor in the PCA frame, raw histogram counts,
//              a constant intensity puts all N points in bin 24.

#include <cstdint>

#include "otl/core/status.hpp"

namespace otl::features {

enum class Convention : std::uint8_t {
  paper = 0,      ///< the paper's and its sources' definitions (default)
  reference = 1,  ///< the released research code's definitions, for comparison with its samples
};

/// Short stable name ("paper", "reference"); never null.
const char* to_string(Convention convention) noexcept;

struct FeatureConfig {
  /// Which definitions of f3, f4 and the f6 histogram to use.
  Convention convention = Convention::paper;
  /// Clusters with fewer points are not described (Status::empty_input).  Paper and
  /// reference: 5.  At least 3 (the cluster PCA needs 3 points).
  std::uint32_t minimum_points = 5;

  /// invalid_config when convention is unknown or minimum_points is below 3 or above
  /// kMaxPointsPerFrame; ok otherwise.
  Status validate() const noexcept;
};

}  // namespace otl::features

// f6: the intensity distribution over the cluster's own range [I_min, I_max].
#include <cmath>

#include "cluster_view.hpp"
#include "otl/features/feature_layout.hpp"

namespace otl::features::detail {
namespace {

constexpr int kTopBin = static_cast<int>(kHistogramBins) - 1;

/// bin(I) = min(24, floor((I − I_min) / ((I_max − I_min) / 25))), as the reference computes
/// it (the width first), so values on bin edges land where the reference puts them.
int bin_of(float intensity, float intensity_min, float bin_width) noexcept {
  const float k = (intensity - intensity_min) / bin_width;  // >= 0
  return k >= static_cast<float>(kTopBin) ? kTopBin : static_cast<int>(k);
}

/// Bin of every point of a constant-intensity cluster (where the formula is 0/0): the
/// reference's NaN clamps to the top bin; the paper's value sits at the bottom of its range.
int constant_intensity_bin(Convention convention) noexcept {
  return convention == Convention::reference ? kTopBin : 0;
}

}  // namespace

void write_intensity_distribution(const ClusterView& cluster, const ClusterMoments& moments,
                                  Convention convention, float* out) noexcept {
  std::uint32_t counts[kHistogramBins] = {};
  const float bin_width = (moments.intensity_max - moments.intensity_min) / static_cast<float>(kHistogramBins);
  if (bin_width > 0.0F) {
    for (std::size_t i = 0; i < cluster.size(); ++i) {
      ++counts[bin_of(cluster[i].intensity, moments.intensity_min, bin_width)];
    }
  } else {
    // Constant intensity, or a range so small that its 25th part underflows to 0.
    counts[constant_intensity_bin(convention)] = static_cast<std::uint32_t>(cluster.size());
  }
  // Paper: fractions of N; reference: raw counts (its "normalized" comment notwithstanding).
  const float divisor = convention == Convention::paper ? static_cast<float>(cluster.size()) : 1.0F;
  for (std::size_t b = 0; b < kHistogramBins; ++b) out[b] = static_cast<float>(counts[b]) / divisor;
  const float variance = moments.intensity_squared_deviation / static_cast<float>(cluster.size());
  out[kHistogramBins] = std::sqrt(variance);
  out[kHistogramBins + 1] = moments.intensity_mean;
}

}  // namespace otl::features::detail

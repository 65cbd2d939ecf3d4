// f6: the intensity distribution over the cluster's own range [I_min, I_max].
#include <cmath>

#include "cluster_view.hpp"

namespace otl::features::detail {
namespace {

constexpr std::size_t kTopBinIndex = kHistogramBins - 1;

/// Bin of every point of a constant-intensity cluster (where the formula is 0/0): the
/// reference's NaN clamps to the top bin; the paper's value sits at the bottom of its range.
std::size_t constant_intensity_bin(Convention convention) noexcept {
  return convention == Convention::reference ? kTopBinIndex : 0;
}

}  // namespace

IntensityAccumulator::IntensityAccumulator(const FirstMoments& moments) noexcept
    : count_(moments.count),
      mean_(moments.intensity_mean),
      minimum_(moments.intensity_min),
      bin_width_((moments.intensity_max - moments.intensity_min) / static_cast<float>(kHistogramBins)) {}

void IntensityAccumulator::write(Convention convention, float* out) const noexcept {
  std::uint32_t counts[kHistogramBins];
  for (std::size_t b = 0; b < kHistogramBins; ++b) counts[b] = counts_[b];
  // Constant intensity, or a range so small that its 25th part underflows to 0.
  if (!(bin_width_ > 0.0F)) counts[constant_intensity_bin(convention)] = static_cast<std::uint32_t>(count_);
  // Paper: fractions of N; reference: raw counts (its "normalized" comment notwithstanding).
  const float divisor = convention == Convention::paper ? static_cast<float>(count_) : 1.0F;
  for (std::size_t b = 0; b < kHistogramBins; ++b) out[b] = static_cast<float>(counts[b]) / divisor;
  out[kHistogramBins] = std::sqrt(squared_deviation_ / static_cast<float>(count_));
  out[kHistogramBins + 1] = mean_;
}

}  // namespace otl::features::detail

#pragma once
// The layout of the 61-float cluster descriptor (paper Table II, docs/design/features.md):
// index constants, one name per value (CSV/LIBSVM headers, docs) and the six groups.
// LIBSVM writes value i under index i + 1 (libsvm_index).

#include <cstddef>

namespace otl::features {

constexpr std::size_t kFeatureCount = 61;    ///< floats per descriptor
constexpr std::size_t kSliceCount = 10;      ///< f5: horizontal slices along the sensor z axis
constexpr std::size_t kHistogramBins = 25;   ///< f6: bins over the cluster's own intensity range
constexpr std::size_t kSymmetricValues = 6;  ///< f3, f4: upper triangle xx, xy, xz, yy, yz, zz

// First index of each value or block (0-based).
constexpr std::size_t kIndexNumPoints = 0;       ///< f1: N
constexpr std::size_t kIndexMinRange = 1;        ///< f2: min 3D distance to the sensor, m
constexpr std::size_t kIndexCovariance = 2;      ///< f3: 6 values, xx xy xz yy yz zz
constexpr std::size_t kIndexInertia = 8;         ///< f4: 6 values, same order
constexpr std::size_t kIndexSlices = 14;         ///< f5: slice k (0 = lowest) at 14+2k (axis 1), 15+2k (axis 2)
constexpr std::size_t kIndexHistogram = 34;      ///< f6: bins 0..24
constexpr std::size_t kIndexIntensityStd = 59;   ///< f6: population standard deviation of intensity
constexpr std::size_t kIndexIntensityMean = 60;  ///< f6: mean intensity

/// One of the paper's six features: its name and the block of values it fills.
struct FeatureGroup {
  const char* name;
  std::size_t first;
  std::size_t count;
};

inline constexpr FeatureGroup kFeatureGroups[] = {
    {"f1 number of points", kIndexNumPoints, 1},
    {"f2 minimum range", kIndexMinRange, 1},
    {"f3 3D covariance", kIndexCovariance, kSymmetricValues},
    {"f4 moment of inertia tensor", kIndexInertia, kSymmetricValues},
    {"f5 slice extents", kIndexSlices, 2 * kSliceCount},
    {"f6 intensity distribution", kIndexHistogram, kHistogramBins + 2},
};
constexpr std::size_t kFeatureGroupCount = sizeof(kFeatureGroups) / sizeof(kFeatureGroups[0]);

/// Stable column names, index i names value i (used for CSV headers and the docs table).
inline constexpr const char* kFeatureNames[kFeatureCount] = {
    "f1_num_points", "f2_min_range", "f3_cov_xx", "f3_cov_xy", "f3_cov_xz", "f3_cov_yy", "f3_cov_yz",
    "f3_cov_zz", "f4_inertia_xx", "f4_inertia_xy", "f4_inertia_xz", "f4_inertia_yy", "f4_inertia_yz",
    "f4_inertia_zz", "f5_slice0_axis1", "f5_slice0_axis2", "f5_slice1_axis1", "f5_slice1_axis2",
    "f5_slice2_axis1", "f5_slice2_axis2", "f5_slice3_axis1", "f5_slice3_axis2", "f5_slice4_axis1",
    "f5_slice4_axis2", "f5_slice5_axis1", "f5_slice5_axis2", "f5_slice6_axis1", "f5_slice6_axis2",
    "f5_slice7_axis1", "f5_slice7_axis2", "f5_slice8_axis1", "f5_slice8_axis2", "f5_slice9_axis1",
    "f5_slice9_axis2", "f6_bin00", "f6_bin01", "f6_bin02", "f6_bin03", "f6_bin04", "f6_bin05", "f6_bin06",
    "f6_bin07", "f6_bin08", "f6_bin09", "f6_bin10", "f6_bin11", "f6_bin12", "f6_bin13", "f6_bin14",
    "f6_bin15", "f6_bin16", "f6_bin17", "f6_bin18", "f6_bin19", "f6_bin20", "f6_bin21", "f6_bin22",
    "f6_bin23", "f6_bin24", "f6_intensity_std", "f6_intensity_mean",
};

/// The LIBSVM feature index of value i (LIBSVM counts from 1).
constexpr std::size_t libsvm_index(std::size_t i) noexcept { return i + 1; }

namespace detail {
constexpr bool groups_tile_layout() noexcept {
  std::size_t next = 0;
  for (const FeatureGroup& group : kFeatureGroups) {
    if (group.first != next) return false;
    next += group.count;
  }
  return next == kFeatureCount;
}
}  // namespace detail

static_assert(detail::groups_tile_layout(), "the six groups must tile the 61 values in order");
static_assert(kIndexSlices + 2 * kSliceCount == kIndexHistogram, "f5 block size");
static_assert(kIndexHistogram + kHistogramBins == kIndexIntensityStd, "f6 histogram block size");
static_assert(kIndexIntensityMean + 1 == kFeatureCount, "mean intensity is the last value");

}  // namespace otl::features

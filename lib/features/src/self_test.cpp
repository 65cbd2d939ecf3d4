// Start-up self-test: a box of 8 points whose every feature is known in closed form.
#include "otl/features/self_test.hpp"

#include <cmath>

#include "otl/features/extractor.hpp"
#include "otl/features/symmetric_eigen3.hpp"

namespace otl::features {
namespace {

bool close(float got, float want) noexcept {
  return std::fabs(got - want) <= 1e-5F * (1.0F + std::fabs(want));
}

bool eigen_ok() noexcept {
  // [[2 1 0] [1 2 0] [0 0 5]]: eigenvalues 5, 3, 1 with vectors e_z, (1,1,0)/√2, (1,-1,0)/√2.
  const detail::SymmetricEigen3 e = detail::symmetric_eigen3(detail::Sym3{2.0F, 1.0F, 0.0F, 2.0F, 0.0F, 5.0F});
  const float h = std::sqrt(0.5F);
  const float want_vectors[3][3] = {{0.0F, h, h}, {0.0F, h, -h}, {1.0F, 0.0F, 0.0F}};
  bool ok = close(e.values(0), 5.0F) && close(e.values(1), 3.0F) && close(e.values(2), 1.0F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) ok = ok && close(e.vectors(r, c), want_vectors[r][c]);
  }
  return ok;
}

/// Corners of a 4 x 2 x 1 m box centred at (10, 4, -1), intensities j/32 (exact floats).
struct BoxCluster {
  PointXYZI points[8];
  std::uint32_t indices[8];

  BoxCluster() noexcept {
    const float intensity_32nds[8] = {0.0F, 0.0F, 4.0F, 4.0F, 8.0F, 12.0F, 16.0F, 25.0F};
    for (std::uint32_t i = 0; i < 8; ++i) {
      const float sx = (i & 1U) != 0 ? 1.0F : -1.0F;
      const float sy = (i & 2U) != 0 ? 1.0F : -1.0F;
      const float sz = (i & 4U) != 0 ? 1.0F : -1.0F;
      points[i] = PointXYZI{10.0F + 2.0F * sx, 4.0F + sy, -1.0F + 0.5F * sz, intensity_32nds[i] / 32.0F};
      indices[i] = i;
    }
  }
};

/// The values both conventions share: f1, f2, f5, the f6 std and mean.
bool common_ok(const float* f) noexcept {
  bool ok = close(f[kIndexNumPoints], 8.0F) && close(f[kIndexMinRange], std::sqrt(73.25F));
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const bool occupied = k == 0 || k == kSliceCount - 1;  // bottom and top faces
    ok = ok && close(f[kIndexSlices + 2 * k], occupied ? 4.0F : 0.0F) &&
         close(f[kIndexSlices + 2 * k + 1], occupied ? 2.0F : 0.0F);
  }
  return ok && close(f[kIndexIntensityStd], 0.2533648F) && close(f[kIndexIntensityMean], 0.26953125F);
}

bool box_ok(Convention convention, const float (&want_tensors)[12], float histogram_unit) noexcept {
  const BoxCluster box;
  float f[kFeatureCount];
  FeatureConfig config;
  config.convention = convention;
  if (extract(config, PointView(box.points), Span<const std::uint32_t>(box.indices), Vec3f::Zero(),
              Span<float>(f)) != Status::ok) {
    return false;
  }
  bool ok = common_ok(f);
  for (std::size_t i = 0; i < 12; ++i) ok = ok && close(f[kIndexCovariance + i], want_tensors[i]);
  const float want_counts[kHistogramBins] = {2, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1};
  for (std::size_t b = 0; b < kHistogramBins; ++b) ok = ok && close(f[kIndexHistogram + b], want_counts[b] * histogram_unit);
  return ok;
}

bool bad_input_ok() noexcept {
  BoxCluster box;
  float f[kFeatureCount];
  const FeatureConfig config;
  const Span<const std::uint32_t> four(box.indices, 4);
  const bool too_few = extract(config, PointView(box.points), four, Vec3f::Zero(), Span<float>(f)) == Status::empty_input;
  box.points[3].intensity = NAN;
  const bool nan = extract(config, PointView(box.points), Span<const std::uint32_t>(box.indices), Vec3f::Zero(),
                           Span<float>(f)) == Status::non_finite_input;
  return too_few && nan;
}

}  // namespace

std::uint32_t self_test() noexcept {
  // Scatter diag(32, 8, 2), centroid c = (10, 4, -1), N = 8.
  const float paper[12] = {4.0F, 0.0F, 0.0F, 1.0F, 0.0F, 0.25F, 1.25F, 0.0F, 0.0F, 4.25F, 0.0F, 5.0F};
  const float reference[12] = {104.0F, 40.0F, -10.0F, 17.0F, -4.0F, 1.25F, 10.0F, 0.0F, 0.0F, 34.0F, 0.0F, 40.0F};
  std::uint32_t failures = 0;
  if (!eigen_ok()) failures |= kSelfTestEigenSolver;
  if (!box_ok(Convention::paper, paper, 1.0F / 8.0F)) failures |= kSelfTestPaperBox;
  if (!box_ok(Convention::reference, reference, 1.0F)) failures |= kSelfTestReferenceBox;
  if (!bad_input_ok()) failures |= kSelfTestBadInput;
  return failures;
}

}  // namespace otl::features

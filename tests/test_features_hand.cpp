// A 10-point cluster whose 61 values were worked out by hand, in both conventions.
//
// Around the axis (10, 4) (offsets dx, dy), all coordinates and intensities exact floats:
//   bottom  z = -2      (±2, ±1)                  4 points -> slice 0
//   middle  z = -1.375  (±0.5, 0)                 2 points -> slice 5 ((z - z_min) / h = 5 exactly)
//   top     z = -0.75   (±1, 0), (0, ±0.5)        4 points -> slice 9 ((z - z_min) / h = 10, clamped)
// with h = (z_max - z_min) / 10 = 0.125.  Intensities j/32, j = 0 0 3 5 | 5 5 | 12 24 24.5 25.
//
// Centroid c = (10, 4, -1.375) (z: (4(-2) + 2(-1.375) + 4(-0.75)) / 10).  The set is symmetric
// under dx -> -dx and dy -> -dy, so the scatter S = Σ (p - c)(p - c)ᵀ is diagonal:
//   S_xx = 4·4 + 2·0.25 + 2·1 = 18.5,  S_yy = 4·1 + 2·0.25 = 4.5,  S_zz = 8·0.625² = 3.125,
// and the PCA frame is the sensor frame: s = (18.5, 4.5, 3.125).
#include <catch2/catch.hpp>

#include <vector>

#include "test_features_support.hpp"

using namespace otl::features;
using otl::PointXYZI;

namespace {

std::vector<PointXYZI> hand_cluster() {
  return {{8.0F, 3.0F, -2.0F, 0.0F / 32},      {12.0F, 3.0F, -2.0F, 0.0F / 32},
          {8.0F, 5.0F, -2.0F, 3.0F / 32},      {12.0F, 5.0F, -2.0F, 5.0F / 32},
          {9.5F, 4.0F, -1.375F, 5.0F / 32},    {10.5F, 4.0F, -1.375F, 5.0F / 32},
          {9.0F, 4.0F, -0.75F, 12.0F / 32},    {11.0F, 4.0F, -0.75F, 24.0F / 32},
          {10.0F, 3.5F, -0.75F, 24.5F / 32},   {10.0F, 4.5F, -0.75F, 25.0F / 32}};
}

struct Expected {
  float tensors[12];    // f3 then f4
  float bin_unit;       // 1/N for fractions, 1 for counts
};

template <class Array>
void check_common(const Array& f) {
  CHECK(f[kIndexNumPoints] == Approx(10.0));
  CHECK(f[kIndexMinRange] == Approx(8.774964387).epsilon(1e-6));  // sqrt(8² + 3² + 2²)
  // f5: slice 0 is a 4 x 2 rectangle, slice 5 has only 2 points, slice 9 a 2 x 1 rhombus.
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const double axis1 = k == 0 ? 4.0 : (k == 9 ? 2.0 : 0.0);
    const double axis2 = k == 0 ? 2.0 : (k == 9 ? 1.0 : 0.0);
    INFO("slice " << k);
    CHECK(f[kIndexSlices + 2 * k] == Approx(axis1).margin(1e-6));
    CHECK(f[kIndexSlices + 2 * k + 1] == Approx(axis2).margin(1e-6));
  }
  // f6: mean of j = 103.5 / 10, variance of j = 95.8025; the width is 1/32, so j/32 sits
  // exactly on the lower edge of bin floor(j) (24.5 -> 24; 25 is the top edge -> bin 24).
  CHECK(f[kIndexIntensityMean] == Approx(10.35 / 32).epsilon(1e-6));
  CHECK(f[kIndexIntensityStd] == Approx(9.787875152 / 32).epsilon(1e-6));
}

template <class Array>
void check_convention(const Array& f, const Expected& want) {
  check_common(f);
  for (std::size_t i = 0; i < 12; ++i) {
    INFO(kFeatureNames[kIndexCovariance + i]);
    CHECK(f[kIndexCovariance + i] == Approx(want.tensors[i]).epsilon(1e-6).margin(1e-6));
  }
  const double counts[kHistogramBins] = {2, 0, 0, 1, 0, 3, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 3};
  for (std::size_t b = 0; b < kHistogramBins; ++b) {
    INFO("bin " << b);
    CHECK(f[kIndexHistogram + b] == Approx(counts[b] * double{want.bin_unit}).epsilon(1e-6));
  }
}

// Paper: f3 = S / N; f4 = (tr S · I - S) / N with tr S = 26.125.
const Expected kPaper = {{1.85F, 0, 0, 0.45F, 0, 0.3125F, 0.7625F, 0, 0, 2.1625F, 0, 2.3F}, 0.1F};
// Reference: f3 = diag(s) / N + c cᵀ; f4 = diag(s2 + s3, s1 + s3, s1 + s2), unnormalised.
const Expected kReference = {
    {101.85F, 40.0F, -13.75F, 16.45F, -5.5F, 2.203125F, 7.625F, 0, 0, 21.625F, 0, 23.0F}, 1.0F};

}  // namespace

TEST_CASE("hand cluster: every feature, paper convention") {
  const auto d = test::describe(hand_cluster(), Convention::paper);
  REQUIRE(d.status == otl::Status::ok);
  check_convention(d.f, kPaper);
}

TEST_CASE("hand cluster: every feature, reference convention") {
  const auto d = test::describe(hand_cluster(), Convention::reference);
  REQUIRE(d.status == otl::Status::ok);
  check_convention(d.f, kReference);
}

TEST_CASE("hand cluster: the double oracle agrees with the hand values (so it can judge real data)") {
  check_convention(test::oracle_features(hand_cluster(), Convention::paper), kPaper);
  check_convention(test::oracle_features(hand_cluster(), Convention::reference), kReference);
}

TEST_CASE("hand cluster: f2 is measured from the given sensor origin") {
  const auto d = test::describe(hand_cluster(), Convention::paper, otl::Vec3f(8.0F, 3.0F, -2.5F));
  REQUIRE(d.status == otl::Status::ok);
  CHECK(d.f[kIndexMinRange] == Approx(0.5));  // (8, 3, -2) is 0.5 m above the origin
}

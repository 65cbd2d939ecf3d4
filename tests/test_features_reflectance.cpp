// Hostile reflectance (issue 17): NaN, infinities, values far outside the sensor's [0, 1]
// and ranges whose width overflows float.  Every row that comes back is finite, the status
// follows the rule of docs/design/features.md ("Reflectance"), and nothing is read or
// written outside the histogram (the asan preset runs this file).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "test_features_support.hpp"

using namespace otl::features;
using otl::PointView;
using otl::PointXYZI;
using otl::Span;
using otl::Status;
using otl::Vec3f;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// 12 points on a 2 x 1 x 1 m staircase with ordinary reflectances in [0, 0.9].
std::vector<PointXYZI> staircase() {
  std::vector<PointXYZI> out;
  for (std::size_t i = 0; i < 12; ++i) {
    const float t = static_cast<float>(i) / 11.0F;
    out.push_back({10.0F + 2.0F * t, static_cast<float>(i % 3) * 0.3F, -1.0F + t, 0.1F * static_cast<float>(i % 10)});
  }
  return out;
}

bool all_finite(const test::Features& f) {
  for (float v : f) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool all_zero(const test::Features& f) {
  for (float v : f) {
    if (v != 0.0F) return false;
  }
  return true;
}

/// The status the documented rule gives a cluster whose point 5 has reflectance v (the
/// others ordinary): NaN / Inf refused, a value whose squared deviation overflows float
/// refused as numerical_failure, any other finite value described.
Status expected_status(float v) {
  if (!std::isfinite(v)) return Status::non_finite_input;
  return std::fabs(v) > 1e19F ? Status::numerical_failure : Status::ok;
}

}  // namespace

TEST_CASE("reflectance: NaN, Inf, +-3e38, -1 and 2 give finite rows and the documented status") {
  for (const float v : {kNaN, kInf, -kInf, 3e38F, -3e38F, std::numeric_limits<float>::max(),
                        -std::numeric_limits<float>::max(), -1.0F, 2.0F}) {
    for (const Convention convention : {Convention::paper, Convention::reference}) {
      auto cluster = staircase();
      cluster[5].intensity = v;
      INFO("reflectance " << v << ", convention " << to_string(convention));
      const auto d = test::describe(cluster, convention);
      CHECK(d.status == expected_status(v));
      CHECK(all_finite(d.f));
      if (d.status != Status::ok) CHECK(all_zero(d.f));
    }
  }
}

TEST_CASE("reflectance: a range whose width overflows float (+3e38 and -3e38 in one cluster) is refused, in bounds") {
  // (I_max - I_min) / 25 is +Inf, so (I - I_min) / w is NaN for the top point: the bin
  // index must be clamped before the conversion (this case wrote far outside the histogram).
  for (const Convention convention : {Convention::paper, Convention::reference}) {
    for (const bool constant_rest : {false, true}) {
      auto cluster = staircase();
      if (constant_rest) {
        for (PointXYZI& p : cluster) p.intensity = 0.25F;
      }
      cluster[2].intensity = 3e38F;
      cluster[9].intensity = -3e38F;
      INFO("convention " << to_string(convention) << ", constant rest " << constant_rest);
      const auto d = test::describe(cluster, convention);
      CHECK(d.status == Status::numerical_failure);
      CHECK(all_zero(d.f));
    }
  }
  // Every point at the extremes: the same, in both orders.
  auto extremes = staircase();
  for (std::size_t i = 0; i < extremes.size(); ++i) extremes[i].intensity = (i % 2 == 0 ? 1.0F : -1.0F) * 3.4e38F;
  for (const Convention convention : {Convention::paper, Convention::reference}) {
    const auto d = test::describe(extremes, convention);
    CHECK(d.status == Status::numerical_failure);
    CHECK(all_zero(d.f));
  }
}

TEST_CASE("reflectance: a constant huge value is described (all mass in one bin, std 0, mean kept)") {
  auto cluster = staircase();
  for (PointXYZI& p : cluster) p.intensity = 3e38F;
  const auto paper = test::describe(cluster, Convention::paper);
  const auto reference = test::describe(cluster, Convention::reference);
  REQUIRE(paper.status == Status::ok);
  REQUIRE(reference.status == Status::ok);
  CHECK(all_finite(paper.f));
  CHECK(all_finite(reference.f));
  CHECK(paper.f[kIndexHistogram] == 1.0F);
  CHECK(reference.f[kIndexHistogram + kHistogramBins - 1] == 12.0F);
  CHECK(paper.f[kIndexIntensityStd] == 0.0F);
  CHECK(paper.f[kIndexIntensityMean] == 3e38F);
}

TEST_CASE("reflectance: values outside [0, 1] are binned over the cluster's own range like any other") {
  // -1 is the minimum (bin 0) and 2 the maximum (bin 24); the ordinary values 0 .. 0.9 fall
  // in between: w = 3 / 25 = 0.12, so 0.1 k lands in bin floor((0.1 k + 1) / 0.12).
  auto cluster = staircase();
  cluster[0].intensity = -1.0F;
  cluster[11].intensity = 2.0F;
  const auto d = test::describe(cluster, Convention::reference);
  REQUIRE(d.status == Status::ok);
  CHECK(all_finite(d.f));
  CHECK(d.f[kIndexHistogram] == 1.0F);
  CHECK(d.f[kIndexHistogram + kHistogramBins - 1] == 1.0F);
  float total = 0.0F;
  for (std::size_t b = 0; b < kHistogramBins; ++b) total += d.f[kIndexHistogram + b];
  CHECK(total == 12.0F);
  const float width = (2.0F - -1.0F) / static_cast<float>(kHistogramBins);
  for (std::size_t i = 1; i < 11; ++i) {
    const auto bin = static_cast<std::size_t>((cluster[i].intensity - -1.0F) / width);
    CHECK(d.f[kIndexHistogram + bin] >= 1.0F);
  }
}

TEST_CASE("reflectance: in a batch, hostile clusters are refused one by one and the others described") {
  std::vector<PointXYZI> points;
  const float values[] = {0.5F, kNaN, 3e38F, -kInf, -1.0F};
  for (float v : values) {
    auto cluster = staircase();
    cluster[4].intensity = v;
    points.insert(points.end(), cluster.begin(), cluster.end());
  }
  points[2 * 12 + 7].intensity = -3e38F;  // cluster 2 now spans +-3e38
  std::vector<std::uint32_t> indices(points.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::uint32_t>(i);
  const std::vector<std::uint32_t> offsets = {0, 12, 24, 36, 48, 60};
  for (const Convention convention : {Convention::paper, Convention::reference}) {
    FeatureConfig config;
    config.convention = convention;
    std::vector<float> rows(5 * kFeatureCount, 7.0F);
    std::vector<Status> status(5, Status::ok);
    const BatchSummary summary =
        extract_batch(config, PointView(points.data(), points.size()), Span<const std::uint32_t>(indices.data(), indices.size()),
                      Span<const std::uint32_t>(offsets.data(), offsets.size()), Vec3f::Zero(),
                      Span<float>(rows.data(), rows.size()), Span<Status>(status.data(), status.size()));
    CHECK(summary.status == Status::ok);
    CHECK(summary.described == 2);
    CHECK(summary.rejected == 3);
    CHECK(status == std::vector<Status>{Status::ok, Status::non_finite_input, Status::numerical_failure,
                                        Status::non_finite_input, Status::ok});
    for (float v : rows) CHECK(std::isfinite(v));
  }
}

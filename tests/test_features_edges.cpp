// Edge cases: slices, histogram edges, the point minimum, bad input, config, the batch form.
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

/// n points on a 3 x 1 x 1 m diagonal staircase: every slice has points, no two collinear.
std::vector<PointXYZI> staircase(std::size_t n) {
  std::vector<PointXYZI> out;
  for (std::size_t i = 0; i < n; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(n - 1);
    out.push_back({10.0F + 3.0F * t, static_cast<float>(i % 3) * 0.3F, -1.0F + t, 0.1F * static_cast<float>(i % 4)});
  }
  return out;
}

std::vector<std::uint32_t> iota(std::size_t n) {
  std::vector<std::uint32_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint32_t>(i);
  return out;
}

Status extract_all(const std::vector<PointXYZI>& points, const std::vector<std::uint32_t>& indices,
                   test::Features& f, const FeatureConfig& config = FeatureConfig{}) {
  return extract(config, PointView(points.data(), points.size()),
                 Span<const std::uint32_t>(indices.data(), indices.size()), Vec3f::Zero(),
                 Span<float>(f.data(), f.size()));
}

}  // namespace

TEST_CASE("slices: the top point lands in slice 9, and a slice with 2 points gives 0, 0") {
  // h = 1.25 / 10 = 0.125 exactly: 3 points at z = 0 (slice 0), 2 at z = 0.6875 (5.5 h:
  // slice 5), 3 at z = 1.25 ((z - z_min) / h = 10 exactly, clamped to slice 9).
  const std::vector<PointXYZI> cluster = {{5, 0, 0, 0},       {6, 0, 0, 0},       {5, 1, 0, 0},
                                          {5, 0, 0.6875F, 0}, {6, 0, 0.6875F, 0}, {5, 0, 1.25F, 0},
                                          {6.5F, 0, 1.25F, 0}, {5.75F, 0.5F, 1.25F, 0}};
  const auto d = test::describe(cluster, Convention::paper);
  REQUIRE(d.status == Status::ok);
  CHECK(d.f[kIndexSlices + 0] > 1.0F);   // slice 0 described
  CHECK(d.f[kIndexSlices + 10] == 0.0F);  // slice 5: only 2 points
  CHECK(d.f[kIndexSlices + 11] == 0.0F);
  // Slice 9: an isosceles triangle, 1.5 m along x (its first axis) and 0.5 m along y.
  CHECK(d.f[kIndexSlices + 18] == Approx(1.5).epsilon(1e-5));
  CHECK(d.f[kIndexSlices + 19] == Approx(0.5).epsilon(1e-5));
  for (std::size_t k = 1; k < 9; ++k) {
    if (k != 5) CHECK(d.f[kIndexSlices + 2 * k] == 0.0F);
  }
}

TEST_CASE("histogram: constant intensity is one full bin with std 0 (bin 0 paper, bin 24 reference)") {
  auto cluster = staircase(12);
  for (PointXYZI& p : cluster) p.intensity = 0.37F;
  const auto paper = test::describe(cluster, Convention::paper);
  const auto reference = test::describe(cluster, Convention::reference);
  REQUIRE(paper.status == Status::ok);
  REQUIRE(reference.status == Status::ok);
  for (std::size_t b = 0; b < kHistogramBins; ++b) {
    CHECK(paper.f[kIndexHistogram + b] == (b == 0 ? 1.0F : 0.0F));
    CHECK(reference.f[kIndexHistogram + b] == (b == 24 ? 12.0F : 0.0F));
  }
  for (const auto* d : {&paper, &reference}) {
    CHECK(d->f[kIndexIntensityStd] == 0.0F);
    CHECK(d->f[kIndexIntensityMean] == Approx(0.37).epsilon(1e-6));
  }
}

TEST_CASE("histogram: values on bin edges go to the upper bin, the maximum to bin 24, counts sum to N") {
  // Range [0, 25/32]: width 1/32 exactly, so intensity j/32 is the lower edge of bin j.
  auto cluster = staircase(26);
  for (std::size_t i = 0; i < cluster.size(); ++i) cluster[i].intensity = static_cast<float>(i) / 32.0F;
  const auto d = test::describe(cluster, Convention::reference);
  REQUIRE(d.status == Status::ok);
  float sum = 0.0F;
  for (std::size_t b = 0; b < kHistogramBins; ++b) {
    CHECK(d.f[kIndexHistogram + b] == (b == 24 ? 2.0F : 1.0F));  // j = 24 and j = 25 share the top bin
    sum += d.f[kIndexHistogram + b];
  }
  CHECK(sum == 26.0F);
  // A monotone ramp over an inexact width still sums to N, fractions to 1.
  for (std::size_t i = 0; i < cluster.size(); ++i) cluster[i].intensity = 0.013F * static_cast<float>(i * i);
  const auto paper = test::describe(cluster, Convention::paper);
  double fraction = 0.0;
  for (std::size_t b = 0; b < kHistogramBins; ++b) fraction += double{paper.f[kIndexHistogram + b]};
  CHECK(fraction == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("minimum points: 4 points give empty_input and zeros, 5 points are described") {
  const auto cluster = staircase(5);
  test::Features f;
  f.fill(7.0F);
  CHECK(extract_all(cluster, iota(4), f) == Status::empty_input);
  for (float v : f) CHECK(v == 0.0F);
  CHECK(extract_all(cluster, iota(5), f) == Status::ok);
  CHECK(f[kIndexNumPoints] == 5.0F);
  CHECK(extract_all(cluster, {}, f) == Status::empty_input);
  FeatureConfig larger;
  larger.minimum_points = 6;
  CHECK(extract_all(cluster, iota(5), f, larger) == Status::empty_input);
}

TEST_CASE("bad input: NaN/Inf values, bad indices, a bad origin, a wrong output size, a bad config") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  test::Features f;
  for (int field = 0; field < 4; ++field) {
    for (float bad : {nan, inf, -inf}) {
      auto cluster = staircase(8);
      float* values[] = {&cluster[3].x, &cluster[3].y, &cluster[3].z, &cluster[3].intensity};
      *values[field] = bad;
      INFO("field " << field << " value " << bad);
      f.fill(7.0F);
      CHECK(extract_all(cluster, iota(8), f) == Status::non_finite_input);
      CHECK(f[0] == 0.0F);
    }
  }
  const auto cluster = staircase(8);
  std::vector<std::uint32_t> indices = iota(8);
  indices[6] = 8;  // one past the end
  CHECK(extract_all(cluster, indices, f) == Status::out_of_bounds);
  indices[6] = 0xFFFFFFFFU;
  CHECK(extract_all(cluster, indices, f) == Status::out_of_bounds);
  const auto all = iota(8);
  const Span<const std::uint32_t> view(all.data(), all.size());
  const PointView points(cluster.data(), cluster.size());
  CHECK(extract(FeatureConfig{}, points, view, Vec3f(nan, 0, 0), Span<float>(f.data(), f.size())) ==
        Status::non_finite_input);
  f.fill(7.0F);
  CHECK(extract(FeatureConfig{}, points, view, Vec3f::Zero(), Span<float>(f.data(), 60)) == Status::invalid_argument);
  CHECK(f[0] == 7.0F);  // untouched
  FeatureConfig bad;
  bad.minimum_points = 2;
  CHECK(bad.validate() == Status::invalid_config);
  CHECK(extract_all(cluster, all, f, bad) == Status::invalid_config);
  bad.minimum_points = 5;
  bad.convention = static_cast<Convention>(7);
  CHECK(bad.validate() == Status::invalid_config);
  CHECK(FeatureConfig{}.validate() == Status::ok);
  CHECK(std::string(to_string(Convention::paper)) == "paper");
  CHECK(std::string(to_string(Convention::reference)) == "reference");
}

TEST_CASE("overflow: coordinates beyond the bound are refused, an overflowing intensity is caught") {
  test::Features f;
  for (float far : {kMaxAbsCoordinateM * 1.001F, -kMaxAbsCoordinateM * 1.001F, 1e37F}) {
    for (int axis = 0; axis < 3; ++axis) {
      auto cluster = staircase(8);
      float* values[] = {&cluster[2].x, &cluster[2].y, &cluster[2].z};
      *values[axis] = far;
      f.fill(7.0F);
      CHECK(extract_all(cluster, iota(8), f) == Status::invalid_argument);
      CHECK(f[0] == 0.0F);
    }
  }
  auto at_bound = staircase(8);
  at_bound[0].x = kMaxAbsCoordinateM;
  at_bound[1].y = -kMaxAbsCoordinateM;
  CHECK(extract_all(at_bound, iota(8), f) == Status::ok);
  auto bright = staircase(8);
  bright[4].intensity = 3e19F;  // its squared deviation overflows float
  CHECK(extract_all(bright, iota(8), f) == Status::numerical_failure);
  for (float v : f) CHECK(v == 0.0F);
}

TEST_CASE("batch: row k describes cluster k, small, bad and dropped clusters are counted") {
  auto points = staircase(40);
  points[35].intensity = std::numeric_limits<float>::quiet_NaN();
  // Clusters: [0, 10) ok, [10, 13) too small, [13, 30) ok, [30, 40) has the NaN, then an empty one.
  const std::vector<std::uint32_t> indices = iota(40);
  const std::vector<std::uint32_t> offsets = {0, 10, 13, 30, 40, 40};
  const PointView view(points.data(), points.size());
  const Span<const std::uint32_t> index_view(indices.data(), indices.size());
  std::vector<float> rows(5 * kFeatureCount, 7.0F);
  std::vector<Status> status(5, Status::ok);
  const FeatureConfig config;
  const BatchSummary all = extract_batch(config, view, index_view, Span<const std::uint32_t>(offsets.data(), offsets.size()),
                                         Vec3f::Zero(), Span<float>(rows.data(), rows.size()),
                                         Span<Status>(status.data(), status.size()));
  CHECK(all.status == Status::ok);
  CHECK(all.described == 2);
  CHECK(all.too_few_points == 2);
  CHECK(all.rejected == 1);
  CHECK(all.dropped == 0);
  CHECK(status == std::vector<Status>{Status::ok, Status::empty_input, Status::ok, Status::non_finite_input,
                                      Status::empty_input});
  // Row 2 equals a single extract() of cluster 2.
  test::Features single;
  REQUIRE(extract(config, view, index_view.subspan(13, 17), Vec3f::Zero(), Span<float>(single.data(), single.size())) ==
          Status::ok);
  for (std::size_t i = 0; i < kFeatureCount; ++i) CHECK(rows[2 * kFeatureCount + i] == single[i]);
  CHECK(rows[1 * kFeatureCount] == 0.0F);

  SECTION("more clusters than rows: the rows that fit are written, the rest dropped") {
    std::vector<float> two_rows(2 * kFeatureCount + 30);  // a partial third row is not a row
    const BatchSummary capped = extract_batch(config, view, index_view,
                                              Span<const std::uint32_t>(offsets.data(), offsets.size()), Vec3f::Zero(),
                                              Span<float>(two_rows.data(), two_rows.size()),
                                              Span<Status>(status.data(), status.size()));
    CHECK(capped.status == Status::capacity_exceeded);
    CHECK(capped.described + capped.too_few_points == 2);
    CHECK(capped.dropped == 3);
    const BatchSummary few_status = extract_batch(config, view, index_view,
                                                  Span<const std::uint32_t>(offsets.data(), offsets.size()),
                                                  Vec3f::Zero(), Span<float>(rows.data(), rows.size()),
                                                  Span<Status>(status.data(), 1));
    CHECK(few_status.status == Status::capacity_exceeded);
    CHECK(few_status.dropped == 4);
  }
  SECTION("malformed offsets and configs are refused before anything is written") {
    const std::vector<std::vector<std::uint32_t>> bad_offsets = {{}, {0, 10, 5}, {0, 41}};
    for (const auto& bad : bad_offsets) {
      const BatchSummary refused = extract_batch(config, view, index_view,
                                                 Span<const std::uint32_t>(bad.data(), bad.size()), Vec3f::Zero(),
                                                 Span<float>(rows.data(), rows.size()),
                                                 Span<Status>(status.data(), status.size()));
      CHECK(refused.status == Status::invalid_argument);
      CHECK(refused.described + refused.too_few_points + refused.rejected == 0);
    }
    FeatureConfig bad_config;
    bad_config.minimum_points = 0;
    CHECK(extract_batch(bad_config, view, index_view, Span<const std::uint32_t>(offsets.data(), offsets.size()),
                        Vec3f::Zero(), Span<float>(rows.data(), rows.size()), Span<Status>(status.data(), status.size()))
              .status == Status::invalid_config);
    const std::vector<std::uint32_t> no_clusters = {0};
    const BatchSummary none = extract_batch(config, view, index_view,
                                            Span<const std::uint32_t>(no_clusters.data(), 1), Vec3f::Zero(),
                                            Span<float>(), Span<Status>());
    CHECK(none.status == Status::ok);
    CHECK(none.described == 0);
  }
}

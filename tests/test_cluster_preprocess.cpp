// Preprocessing chain: drops, range crop, voxel grid (against a map-based oracle), z clip,
// seeded RANSAC ground removal, and the input -> output origin map.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "otl/cluster/preprocess.hpp"
#include "otl/core/random.hpp"
#include "test_cluster_oracle.hpp"

using namespace otl;
using namespace otl::cluster;

namespace {

using Runner = oracle::PreprocessHarness;

PreprocessConfig only(bool range, bool voxel, bool clip, bool ground) {
  PreprocessConfig c = PreprocessConfig::minimal();
  c.range_crop = range;
  c.voxel_grid = voxel;
  c.z_clip = clip;
  c.remove_ground = ground;
  return c;
}

}  // namespace

TEST_CASE("always-on drops: non-finite, zero range, out of range", "[cluster][preprocess]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<PointXYZI> in{{1.0F, 2.0F, 3.0F, 0.5F},  {nan, 0.0F, 0.0F, 0.0F},   {0.0F, 0.0F, 0.0F, 0.0F},
                                  {1e30F, 0.0F, 0.0F, 0.0F}, {1.0F, 1.0F, 1.0F, nan},  {4.0F, 5.0F, 6.0F, 0.1F}};
  Runner r(PreprocessConfig::minimal());
  REQUIRE(r.init_status == Status::ok);
  CHECK(r.run(in) == Status::ok);
  REQUIRE(r.out.size() == 2);
  CHECK(r.pre.stats().non_finite_points == 2);
  CHECK(r.pre.stats().zero_range_points == 1);
  CHECK(r.pre.stats().out_of_range_points == 1);
  CHECK(r.origin == std::vector<std::uint32_t>{0, kRemoved, kRemoved, kRemoved, kRemoved, 1});
  CHECK(r.run({}) == Status::empty_input);
}

TEST_CASE("range crop is strict on both sides", "[cluster][preprocess]") {
  const std::vector<PointXYZI> in{{2.0F, 0.0F, 0.0F, 0.0F},  {0.0F, 2.0001F, 0.0F, 0.0F}, {100.0F, 0.0F, 0.0F, 0.0F},
                                  {99.99F, 0.0F, 0.0F, 0.0F}, {1.0F, 1.0F, 5.0F, 0.0F}};
  Runner r(only(true, false, false, false));
  r.run(in);
  CHECK(r.out.size() == 2);
  CHECK(r.pre.stats().range_cropped == 3);
  CHECK(r.origin == std::vector<std::uint32_t>{kRemoved, 0, kRemoved, 1, kRemoved});
}

TEST_CASE("voxel grid = per-voxel mean of x, y, z and intensity (map oracle)", "[cluster][preprocess]") {
  Pcg32 rng(17);
  std::vector<PointXYZI> in;
  for (int k = 0; k < 4000; ++k) {
    in.push_back(PointXYZI{rng.uniform_float(-3.0F, 3.0F), rng.uniform_float(-3.0F, 3.0F),
                           rng.uniform_float(-1.0F, 1.0F), rng.uniform_float()});
  }
  PreprocessConfig config = only(false, true, false, false);
  config.voxel_leaf_m = 0.5F;
  Runner r(config);
  REQUIRE(r.run(in) == Status::ok);
  using Key = std::array<long, 3>;
  std::map<Key, std::array<double, 5>> oracle;
  auto key_of = [](const PointXYZI& p) {
    return Key{static_cast<long>(std::floor(p.x * 2.0F)), static_cast<long>(std::floor(p.y * 2.0F)),
               static_cast<long>(std::floor(p.z * 2.0F))};
  };
  for (const auto& p : in) {
    auto& acc = oracle[key_of(p)];
    acc[0] += static_cast<double>(p.x);
    acc[1] += static_cast<double>(p.y);
    acc[2] += static_cast<double>(p.z);
    acc[3] += static_cast<double>(p.intensity);
    acc[4] += 1.0;
  }
  REQUIRE(r.out.size() == oracle.size());
  CHECK(r.pre.stats().voxel_merged == in.size() - oracle.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    REQUIRE(r.origin[i] < r.out.size());
    const PointXYZI& v = r.out[r.origin[i]];
    const auto& acc = oracle[key_of(in[i])];
    CHECK(v.x == Approx(acc[0] / acc[4]).margin(1e-5));
    CHECK(v.y == Approx(acc[1] / acc[4]).margin(1e-5));
    CHECK(v.z == Approx(acc[2] / acc[4]).margin(1e-5));
    CHECK(v.intensity == Approx(acc[3] / acc[4]).margin(1e-5));
  }
}

TEST_CASE("z clip is inclusive", "[cluster][preprocess]") {
  const std::vector<PointXYZI> in{{5.0F, 0.0F, -2.0F, 0.0F}, {5.0F, 0.0F, 0.0F, 0.0F}, {5.0F, 0.0F, 0.001F, 0.0F},
                                  {5.0F, 0.0F, -2.001F, 0.0F}};
  Runner r(only(false, false, true, false));
  r.run(in);
  CHECK(r.out.size() == 2);
  CHECK(r.pre.stats().z_clipped == 2);
}

namespace {

/// Ground z = -1.73 + 0.03 x (+-4 cm noise), a box on it, and a larger vertical wall.
std::vector<PointXYZI> ground_scene(std::uint64_t seed, std::size_t& ground, std::size_t& objects) {
  Pcg32 rng(seed);
  std::vector<PointXYZI> in;
  for (int k = 0; k < 4000; ++k) {
    const float x = rng.uniform_float(-20.0F, 20.0F), y = rng.uniform_float(-20.0F, 20.0F);
    in.push_back(PointXYZI{x, y, -1.73F + 0.03F * x + rng.uniform_float(-0.04F, 0.04F), 0.2F});
  }
  ground = in.size();
  for (int k = 0; k < 300; ++k) {  // a car-sized box 0.5 .. 1.5 m above the ground
    const float x = rng.uniform_float(8.0F, 12.0F);
    in.push_back(PointXYZI{x, rng.uniform_float(1.0F, 2.8F), -1.73F + 0.03F * x + rng.uniform_float(0.5F, 1.5F), 0.3F});
  }
  for (int k = 0; k < 6000; ++k) {  // a wall x = 15 with more points than the ground
    in.push_back(PointXYZI{15.0F + rng.uniform_float(-0.02F, 0.02F), rng.uniform_float(-20.0F, 20.0F),
                           rng.uniform_float(-1.2F, 3.0F), 0.4F});
  }
  objects = in.size() - ground;
  return in;
}

}  // namespace

TEST_CASE("RANSAC removes the tilted ground, not the larger wall, seeded", "[cluster][preprocess][ransac]") {
  std::size_t ground = 0, objects = 0;
  const auto in = ground_scene(3, ground, objects);
  Runner r(only(false, false, false, true));
  REQUIRE(r.run(in) == Status::ok);
  REQUIRE(r.pre.stats().ground_found);
  const Vec4f plane = r.pre.stats().ground_plane;
  const float norm = std::sqrt(1.0F + 0.03F * 0.03F);
  CHECK(plane.x() == Approx(-0.03F / norm).margin(3e-3));
  CHECK(plane.y() == Approx(0.0F).margin(3e-3));
  CHECK(plane.z() == Approx(1.0F / norm).margin(1e-4));
  CHECK(plane.w() == Approx(1.73F / norm).margin(0.02));
  CHECK(r.pre.stats().ground_points >= ground);
  CHECK(r.pre.stats().ground_points <= ground + 400);  // at most the wall foot (~170 points)
  for (std::size_t i = 0; i < ground; ++i) CHECK(r.origin[i] == kRemoved);
  for (std::size_t i = ground; i < ground + 300; ++i) CHECK(r.origin[i] != kRemoved);
  // Same seed, same bits; another seed, the same plane within noise.
  Runner again(only(false, false, false, true));
  again.run(in);
  CHECK(again.pre.stats().ground_plane == plane);
  CHECK(again.out.size() == r.out.size());
  PreprocessConfig other = only(false, false, false, true);
  other.ground_seed = 99;
  Runner reseeded(other);
  reseeded.run(in);
  CHECK(reseeded.pre.stats().ground_plane.z() == Approx(plane.z()).margin(1e-3));
  // Fewer than three points: nothing found, nothing removed.
  Runner tiny(only(false, false, false, true));
  tiny.run({{1.0F, 1.0F, -1.7F, 0.0F}, {2.0F, 1.0F, -1.7F, 0.0F}});
  CHECK_FALSE(tiny.pre.stats().ground_found);
  CHECK(tiny.out.size() == 2);
}

TEST_CASE("the paper chain composes and maps every input point", "[cluster][preprocess]") {
  std::size_t ground = 0, objects = 0;
  const auto in = ground_scene(5, ground, objects);
  Runner r(PreprocessConfig::paper());
  REQUIRE(r.run(in) == Status::ok);
  const auto& s = r.pre.stats();
  CHECK(s.output_points == r.out.size());
  CHECK(s.input_points == in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (r.origin[i] == kRemoved) continue;
    REQUIRE(r.origin[i] < r.out.size());
    const PointXYZI& v = r.out[r.origin[i]];
    CHECK(std::fabs(v.x - in[i].x) <= 0.1F);  // within its voxel
    CHECK(std::fabs(v.z - in[i].z) <= 0.1F);
    CHECK(v.z >= -2.0F);
    CHECK(v.z <= 0.0F);
  }
}

TEST_CASE("preprocess caps and config validation", "[cluster][preprocess][caps]") {
  PreprocessConfig config = PreprocessConfig::minimal();
  config.max_input_points = 10;
  Runner r(config);
  std::vector<PointXYZI> in(15, PointXYZI{5.0F, 5.0F, -1.0F, 0.0F});
  CHECK(r.run(in) == Status::capacity_exceeded);
  CHECK(r.out.size() == 10);
  CHECK(r.pre.stats().over_capacity_points == 5);
  CHECK(r.origin[12] == kRemoved);
  std::vector<std::uint32_t> short_map(3);
  CHECK(r.pre.run(PointView(in.data(), in.size()), r.out, Span<std::uint32_t>(short_map.data(), 3)) ==
        Status::invalid_argument);
  PreprocessConfig bad;
  bad.voxel_leaf_m = 0.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = PreprocessConfig{};
  bad.min_range_m = 200.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = PreprocessConfig{};
  bad.z_min_m = std::nanf("");
  CHECK(bad.validate() == Status::invalid_config);
  bad = PreprocessConfig{};
  bad.ground_iterations = 0;
  CHECK(bad.validate() == Status::invalid_config);
  CHECK(cluster::detail::deterministic_cos(0.1F) == Approx(std::cos(0.1)).margin(1e-7));
  CHECK(cluster::detail::deterministic_cos(1.5F) == Approx(std::cos(1.5)).margin(1e-6));
}

TEST_CASE("max_voxels caps the cloud after the voxel grid: kept voxels exact, the rest counted", "[cluster][preprocess][caps]") {
  Pcg32 rng(29);
  std::vector<PointXYZI> in;
  for (int i = 0; i < 3000; ++i) {
    const float x = 5.0F + 10.0F * rng.uniform_float();
    const float y = -5.0F + 10.0F * rng.uniform_float();
    in.push_back(PointXYZI{x, y, -1.0F + 0.5F * rng.uniform_float(), rng.uniform_float()});
  }
  PreprocessConfig config = only(false, true, false, false);
  config.max_input_points = 4000;
  Runner full(config);
  REQUIRE(full.run(in) == Status::ok);
  REQUIRE(full.out.size() > 200);
  config.max_voxels = 200;
  REQUIRE(config.validate() == Status::ok);
  CHECK(config.cloud_capacity() == 200);
  PreprocessConfig uncapped = config;
  uncapped.max_voxels = 0;
  CHECK(Preprocessor::required_bytes(config) < Preprocessor::required_bytes(uncapped));
  Runner capped(config);
  REQUIRE(capped.init_status == Status::ok);
  CHECK(capped.run(in) == Status::capacity_exceeded);
  REQUIRE(capped.out.size() == 200);
  // The first 200 voxels (in order of their first point) are kept with all their points.
  for (std::size_t v = 0; v < 200; ++v) {
    CHECK(capped.out[v].x == full.out[v].x);
    CHECK(capped.out[v].z == full.out[v].z);
    CHECK(capped.out[v].intensity == full.out[v].intensity);
  }
  std::uint32_t dropped = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (full.origin[i] >= 200) {
      CHECK(capped.origin[i] == kRemoved);
      ++dropped;
    } else {
      CHECK(capped.origin[i] == full.origin[i]);
    }
  }
  CHECK(capped.pre.stats().over_capacity_points == dropped);
  CHECK(capped.pre.stats().voxel_merged + dropped + 200 == in.size());
  config.max_voxels = 4001;
  CHECK(config.validate() == Status::invalid_config);
}

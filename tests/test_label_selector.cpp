// Sample selection (class balance), size templates and the module self-test.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/label/sample_selector.hpp"
#include "otl/label/self_test.hpp"
#include "otl/label/size_template.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_label_support.hpp"

using namespace otl;
using namespace otl::label;

namespace {

/// A shuffled stream with the given per-class counts (seeded).
std::vector<std::int32_t> stream(std::size_t cars, std::size_t peds, std::size_t cycs, std::uint64_t seed) {
  std::vector<std::int32_t> s;
  s.insert(s.end(), cars, kCarClass);
  s.insert(s.end(), peds, kPedestrianClass);
  s.insert(s.end(), cycs, kCyclistClass);
  Pcg32 rng(seed);
  for (std::size_t i = s.size(); i > 1; --i) {
    std::swap(s[i - 1], s[rng.uniform_u32(static_cast<std::uint32_t>(i))]);
  }
  return s;
}

/// Offers every sample and learns each one kept.
void run(SampleSelector& selector, const std::vector<std::int32_t>& samples) {
  for (std::int32_t c : samples) {
    if (selector.keep(c)) selector.count_learned(c);
  }
}

Box3 sized(float l, float w, float h) { return otl::label::test::make_box(Vec3f(10, 0, -1), Vec3f(l, w, h)); }

}  // namespace

TEST_CASE("selector config validation", "[label][selector]") {
  CHECK(SampleSelectorConfig{}.validate() == Status::ok);
  CHECK(SampleSelectorConfig{}.balance == Balance::adaptive);
  SampleSelectorConfig bad;
  bad.keep_probability[2] = 1.5F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = SampleSelectorConfig{};
  bad.adaptive_warmup = 0.5F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = SampleSelectorConfig{};
  bad.adaptive_ratio = std::numeric_limits<float>::quiet_NaN();
  CHECK(bad.validate() == Status::invalid_config);
  SampleSelector selector;
  CHECK(selector.init(bad) == Status::invalid_config);
  CHECK_FALSE(selector.keep(kCarClass));
}

TEST_CASE("fixed reference preset: kept fractions within binomial bounds", "[label][selector]") {
  SampleSelector selector;
  REQUIRE(selector.init(SampleSelectorConfig::reference_preset()) == Status::ok);
  const std::size_t n = 16000;
  run(selector, stream(n, n, n, 3));
  // 5 sigma: car p = 1/16 (sigma 30.6), pedestrian p = 1/2 (sigma 63.2), cyclist always.
  const double cars = static_cast<double>(selector.kept(kCarClass));
  const double peds = static_cast<double>(selector.kept(kPedestrianClass));
  CHECK(std::fabs(cars - n / 16.0) < 5.0 * std::sqrt(n * (1.0 / 16) * (15.0 / 16)));
  CHECK(std::fabs(peds - n / 2.0) < 5.0 * std::sqrt(n * 0.25));
  CHECK(selector.kept(kCyclistClass) == n);
  CHECK(selector.offered(kCarClass) == n);
  CHECK(selector.learned(kPedestrianClass) == selector.kept(kPedestrianClass));
}

TEST_CASE("Balance::none keeps every known class, never unknown", "[label][selector]") {
  SampleSelectorConfig config;
  config.balance = Balance::none;
  SampleSelector selector;
  REQUIRE(selector.init(config) == Status::ok);
  for (int i = 0; i < 100; ++i) CHECK(selector.keep(i % 3));
  CHECK_FALSE(selector.keep(kUnknownClass));
  CHECK_FALSE(selector.keep(3));
  CHECK(selector.offered_unknown() == 2);
  CHECK(selector.keep_probability(kUnknownClass) == 0.0F);
}

TEST_CASE("adaptive balance keeps learned counts balanced on a 16:2:1 stream", "[label][selector]") {
  SampleSelector selector;
  REQUIRE(selector.init(SampleSelectorConfig{}) == Status::ok);
  run(selector, stream(16000, 2000, 1000, 11));
  const double cyc = static_cast<double>(selector.learned(kCyclistClass));
  const double ped = static_cast<double>(selector.learned(kPedestrianClass));
  const double car = static_cast<double>(selector.learned(kCarClass));
  INFO("learned car " << car << " pedestrian " << ped << " cyclist " << cyc);
  CHECK(cyc >= 950.0);  // the rarest class is (nearly) always kept
  // Balanced: within warm-up + 15 % of the rarest class (the floors 1/16 and 1/2 alone keep
  // ~1000 of each on this stream, the feedback's draws come on top), not starved below 90 %.
  for (double n : {car, ped}) {
    CHECK(n <= 1.15 * cyc + 20.0);
    CHECK(n >= 0.9 * cyc);
  }
  // Without balancing the stream would have learned 16x as many cars.
  CHECK(car < 0.1 * 16000);
}

TEST_CASE("adaptive balance does not hold classes back for a class that has not appeared", "[label][selector]") {
  SampleSelector selector;
  REQUIRE(selector.init(SampleSelectorConfig{}) == Status::ok);
  run(selector, stream(500, 0, 0, 5));
  CHECK(selector.learned(kCarClass) == 500);  // only cars so far: all kept
  run(selector, stream(500, 50, 0, 6));
  // Pedestrians appeared: every one is kept; cars are throttled to the pedestrians' pace,
  // but not below the floor of 1/16 (~31 of the 500).
  CHECK(selector.learned(kPedestrianClass) == 50);
  CHECK(selector.learned(kCarClass) < 500 + 60);
  CHECK(selector.keep_probability(kCyclistClass) == 1.0F);
}

TEST_CASE("selector: 500 cars then a first cyclist: car learning goes on at the fixed rate", "[label][selector]") {
  SampleSelector selector;
  REQUIRE(selector.init(SampleSelectorConfig{}) == Status::ok);
  run(selector, stream(500, 0, 0, 21));
  REQUIRE(selector.learned(kCarClass) == 500);
  run(selector, {kCyclistClass});
  CHECK(selector.learned(kCyclistClass) == 1);
  // Without the floor q_car = 20 / 501 * 1/500 ~ 8e-5 here, and ~0 of the next cars would be
  // learned; with it, at least the reference's 1/16.
  CHECK(selector.keep_probability(kCarClass) >= 1.0F / 16.0F);
  const std::uint64_t before = selector.learned(kCarClass);
  run(selector, stream(1600, 0, 0, 22));
  const std::uint64_t learned = selector.learned(kCarClass) - before;
  INFO("cars learned of the next 1600: " << learned);
  CHECK(learned >= 70);  // 1600 / 16 = 100 expected, binomial sd ~ 9.7
  // The floor is a config field in [0, 1].
  SampleSelectorConfig bad;
  bad.adaptive_floor[0] = -0.1F;
  CHECK(bad.validate() == Status::invalid_config);
  bad.adaptive_floor[0] = std::numeric_limits<float>::infinity();
  CHECK(bad.validate() == Status::invalid_config);
}

TEST_CASE("selector decisions are deterministic for a seed and resume from a saved state", "[label][selector]") {
  const std::vector<std::int32_t> s = stream(3000, 600, 100, 21);
  SampleSelector a;
  SampleSelector b;
  REQUIRE(a.init(SampleSelectorConfig{}) == Status::ok);
  REQUIRE(b.init(SampleSelectorConfig{}) == Status::ok);
  std::vector<bool> da;
  std::vector<bool> db;
  for (std::int32_t c : s) {
    da.push_back(a.keep(c));
    db.push_back(b.keep(c));
    if (da.back()) a.count_learned(c);
    if (db.back()) b.count_learned(c);
  }
  CHECK(da == db);

  SampleSelectorConfig other_seed;
  other_seed.seed = 99;
  SampleSelector c;
  REQUIRE(c.init(other_seed) == Status::ok);
  std::vector<bool> dc;
  for (std::int32_t k : s) {
    dc.push_back(c.keep(k));
    if (dc.back()) c.count_learned(k);
  }
  CHECK(dc != da);

  // Save mid-stream, continue, restore into a fresh selector: the same decisions follow.
  const SampleSelectorState saved = a.state();
  std::vector<bool> continued;
  for (std::int32_t k : s) continued.push_back(a.keep(k));
  SampleSelector restored;
  REQUIRE(restored.init(SampleSelectorConfig{}) == Status::ok);
  restored.restore(saved);
  std::vector<bool> replayed;
  for (std::int32_t k : s) replayed.push_back(restored.keep(k));
  CHECK(replayed == continued);
  CHECK(restored.learned(kCarClass) == a.learned(kCarClass));
}

TEST_CASE("keep allocates nothing", "[label][selector][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  SampleSelector selector;
  REQUIRE(selector.init(SampleSelectorConfig{}) == Status::ok);
  std::size_t kept = 0;
  otl::test::AllocRegion region;
  for (int i = 0; i < 10000; ++i) {
    const std::int32_t c = (i % 19) < 16 ? kCarClass : ((i % 19) < 18 ? kPedestrianClass : kCyclistClass);
    if (selector.keep(c)) {
      selector.count_learned(c);
      ++kept;
    }
  }
  const std::size_t allocations = region.allocations();
  CHECK(allocations == 0);
  CHECK(kept > 0);
}

TEST_CASE("size templates label KITTI-typical boxes and refuse the rest", "[label][size_template]") {
  const SizeTemplateConfig config;
  REQUIRE(config.validate() == Status::ok);
  CHECK(classify_by_size(sized(3.9F, 1.6F, 1.3F), config) == kCarClass);
  CHECK(classify_by_size(sized(1.6F, 3.9F, 1.3F), config) == kCarClass);  // size order irrelevant
  CHECK(classify_by_size(sized(0.8F, 0.6F, 1.6F), config) == kPedestrianClass);
  CHECK(classify_by_size(sized(1.8F, 0.6F, 1.5F), config) == kCyclistClass);
  CHECK(classify_by_size(sized(12.0F, 2.5F, 3.5F), config) == kUnknownClass);  // bus
  CHECK(classify_by_size(sized(0.3F, 0.3F, 0.4F), config) == kUnknownClass);   // bollard
  CHECK(classify_by_size(sized(1.2F, 0.6F, 1.5F), config) == kUnknownClass);   // boundary: ped and cyclist
  Box3 nan_box = sized(3.9F, 1.6F, 1.3F);
  nan_box.size.y() = std::numeric_limits<float>::quiet_NaN();
  CHECK(classify_by_size(nan_box, config) == kUnknownClass);

  SizeTemplateConfig no_cars = config;
  no_cars.enabled[kCarClass] = false;
  CHECK(classify_by_size(sized(3.9F, 1.6F, 1.3F), no_cars) == kUnknownClass);
  SizeTemplateConfig overlapping = config;
  overlapping.templates[kCyclistClass].length = {0.2F, 2.2F};
  CHECK(classify_by_size(sized(0.8F, 0.6F, 1.6F), overlapping) == kUnknownClass);
  SizeTemplateConfig bad = config;
  bad.templates[1].height = {2.0F, 1.0F};
  CHECK(bad.validate() == Status::invalid_config);
}

TEST_CASE("label self-test passes", "[label][self_test]") { CHECK(self_test() == 0U); }

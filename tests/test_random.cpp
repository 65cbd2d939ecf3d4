#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/core/self_test.hpp"

TEST_CASE("PCG32 reproduces the reference sequence", "[core][random]") {
  // pcg32_srandom_r(42, 54) of the PCG reference implementation (pcg32-demo).
  otl::Pcg32 rng(42U, 54U);
  const std::uint32_t expected[] = {0xa15c02b7U, 0x7b47f409U, 0xba1d3330U,
                                    0x83d2f293U, 0xbfa4784bU, 0xcbed606eU};
  for (std::uint32_t want : expected) CHECK(rng.next_u32() == want);
}

TEST_CASE("state save and restore continues the same sequence", "[core][random]") {
  otl::Pcg32 a(7U);
  for (int i = 0; i < 10; ++i) a.next_u32();
  otl::Pcg32 b(0U);
  b.set_state(a.state(), a.increment());
  for (int i = 0; i < 10; ++i) CHECK(a.next_u32() == b.next_u32());
}

TEST_CASE("uniform distributions stay in range and are unbiased", "[core][random]") {
  otl::Pcg32 rng(1U);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const std::uint32_t v = rng.uniform_u32(7);
    REQUIRE(v < 7);
    ++counts[v];
  }
  for (int c : counts) CHECK(std::abs(c - 10000) < 500);
  for (int i = 0; i < 10000; ++i) {
    const float f = rng.uniform_float();
    REQUIRE(f >= 0.0F);
    REQUIRE(f < 1.0F);
    const float g = rng.uniform_float(-2.0F, 3.0F);
    REQUIRE(g >= -2.0F);
    REQUIRE(g < 3.0F);
    const std::int32_t k = rng.uniform_int(-3, 3);
    REQUIRE(k >= -3);
    REQUIRE(k <= 3);
    const double d = rng.uniform_double();
    REQUIRE(d >= 0.0);
    REQUIRE(d < 1.0);
  }
  CHECK(rng.uniform_u32(0) == 0);
  CHECK(rng.uniform_int(5, 5) == 5);
  CHECK(rng.uniform_int(5, 1) == 5);
}

TEST_CASE("Poisson and normal have the right moments", "[core][random]") {
  otl::Pcg32 rng(2U);
  for (double lambda : {0.5, 1.0, 4.0, 30.0}) {
    double sum = 0;
    double sum2 = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const double k = rng.poisson(lambda);
      sum += k;
      sum2 += k * k;
    }
    const double mean = sum / n;
    const double var = sum2 / n - mean * mean;
    CHECK(std::abs(mean - lambda) < 0.05 * lambda + 0.02);
    CHECK(std::abs(var - lambda) < 0.08 * lambda + 0.03);
  }
  CHECK(rng.poisson(0.0) == 0);
  CHECK(rng.poisson(-1.0) == 0);
  CHECK(rng.poisson(1e9) == 0);
  double sum = 0;
  double sum2 = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
  }
  CHECK(std::abs(sum / n) < 0.03);
  CHECK(std::abs(sum2 / n - 1.0) < 0.04);
}

TEST_CASE("derived sequences are identical on every platform", "[core][random]") {
  // The golden fingerprint was recorded on x86-64; this test also runs on aarch64 and
  // armhf under qemu, and core_self_test() runs it on the Cortex-M7 image.
  CHECK(otl::random_fingerprint(2021U, 7U, 1000) == otl::kRandomGoldenFingerprint);
  CHECK(otl::random_fingerprint(2022U, 7U, 10) != otl::random_fingerprint(2021U, 7U, 10));
  CHECK(otl::core_self_test() == 0U);
}

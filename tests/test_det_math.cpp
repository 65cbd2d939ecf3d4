#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "otl/core/crc32.hpp"
#include "otl/core/det_math.hpp"

TEST_CASE("det_exp matches e^x to a few ulp", "[core][det_math]") {
  for (double x = -700.0; x <= 700.0; x += 0.7317) {
    const double want = std::exp(x);
    CHECK(std::abs(otl::det_exp(x) - want) <= 4e-16 * want);
  }
  CHECK(otl::det_exp(0.0) == 1.0);
  CHECK(otl::det_exp(-800.0) == 0.0);
  CHECK(std::isinf(otl::det_exp(800.0)));
  CHECK(std::isnan(otl::det_exp(std::nan(""))));
}

TEST_CASE("det_log matches ln x to a few ulp", "[core][det_math]") {
  for (double x = 1e-300; x < 1e300; x *= 3.7) {
    const double want = std::log(x);
    CHECK(std::abs(otl::det_log(x) - want) <= 4e-16 * std::abs(want) + 1e-300);
  }
  for (double x = 0.5; x < 2.0; x += 0.0131) {
    CHECK(std::abs(otl::det_log(x) - std::log(x)) <= 1e-16 + 2e-16 * std::abs(std::log(x)));
  }
  CHECK(otl::det_log(1.0) == 0.0);
  CHECK(std::isinf(otl::det_log(0.0)));
  CHECK(std::isnan(otl::det_log(-1.0)));
}

TEST_CASE("det_sin, det_cos, det_atan, det_atan2 agree with libm to a few ulp", "[core][det_math]") {
  double worst = 0.0;
  for (int i = -20000; i <= 20000; ++i) {
    const double x = static_cast<double>(i) * 0.00731;  // about +-146 rad
    worst = std::max(worst, std::fabs(otl::det_sin(x) - std::sin(x)));
    worst = std::max(worst, std::fabs(otl::det_cos(x) - std::cos(x)));
    const double y = std::sin(static_cast<double>(i) * 0.37) * 50.0;
    const double z = std::cos(static_cast<double>(i) * 0.11) * 30.0;
    worst = std::max(worst, std::fabs(otl::det_atan2(y, z) - std::atan2(y, z)));
    worst = std::max(worst, std::fabs(otl::det_atan(y) - std::atan(y)));
  }
  CHECK(worst < 1e-14);
  // Every quadrant at radii from 1e-30 to 1e30 (the cluster's yaw takes unit axes, the
  // generator's azimuths metres).
  for (double a = -3.14159; a <= 3.14159; a += 0.000731) {
    for (double r : {1e-30, 0.37, 1.0, 2.5e3, 1e30}) {
      CHECK(std::fabs(otl::det_atan2(r * std::sin(a), r * std::cos(a)) - std::atan2(r * std::sin(a), r * std::cos(a))) <
            1e-14);
    }
  }
}

TEST_CASE("det trig special values", "[core][det_math]") {
  const double pi = 3.14159265358979323846;
  CHECK(otl::det_sin(0.0) == 0.0);
  CHECK(otl::det_cos(0.0) == 1.0);
  CHECK(otl::det_atan2(0.0, 0.0) == 0.0);
  CHECK(otl::det_atan2(1.0, 0.0) == Approx(pi / 2));
  CHECK(otl::det_atan2(-1.0, 0.0) == Approx(-pi / 2));
  CHECK(otl::det_atan2(0.0, -1.0) == Approx(pi));
  CHECK(otl::det_atan2(-1e-300, -1.0) == Approx(-pi));
  CHECK(std::isnan(otl::det_sin(std::nan(""))));
  CHECK(std::isnan(otl::det_cos(INFINITY)));
  CHECK(otl::det_atan(INFINITY) == Approx(pi / 2));
}

TEST_CASE("det_atan2f gives the same bits on every target (digest pinned on x86-64, the aarch64 and armhf presets run it)",
          "[core][det_math]") {
  // The float yaws of boxes go through det_atan2f; glibc's atan2f differs between x86-64 and
  // aarch64, which is why this exists.  The digest below was computed on x86-64; the aarch64
  // and armhf presets run this same test.
  otl::Crc32 crc;
  for (int i = 0; i < 20000; ++i) {
    const float y = static_cast<float>(i % 200 - 100) * 0.0137F + 1e-3F * static_cast<float>(i / 200);
    const float x = static_cast<float>((i * 7) % 173 - 86) * 0.0291F - 0.5F;
    const float angle = otl::det_atan2f(y, x);
    crc.update(&angle, sizeof angle);
  }
  CHECK(crc.value() == 0x236ddbf8U);
}

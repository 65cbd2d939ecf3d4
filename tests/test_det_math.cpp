#include <catch2/catch.hpp>

#include <cmath>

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

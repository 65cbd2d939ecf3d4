// Deterministic trigonometry and the normal table of otl synth, against libm.
#include <catch2/catch.hpp>

#include <cmath>

#include "otl/synth/det_trig.hpp"
#include "otl/synth/lidar.hpp"

using namespace otl::synth;

TEST_CASE("det_sin, det_cos, det_atan2 agree with libm to a few ulp", "[synth][trig]") {
  double worst = 0.0;
  for (int i = -20000; i <= 20000; ++i) {
    const double x = static_cast<double>(i) * 0.00731;  // about +-146 rad
    worst = std::max(worst, std::fabs(det_sin(x) - std::sin(x)));
    worst = std::max(worst, std::fabs(det_cos(x) - std::cos(x)));
    const double y = std::sin(static_cast<double>(i) * 0.37) * 50.0;
    const double z = std::cos(static_cast<double>(i) * 0.11) * 30.0;
    worst = std::max(worst, std::fabs(det_atan2(y, z) - std::atan2(y, z)));
    worst = std::max(worst, std::fabs(det_atan(y) - std::atan(y)));
  }
  CHECK(worst < 1e-14);
}

TEST_CASE("det trig special values", "[synth][trig]") {
  CHECK(det_sin(0.0) == 0.0);
  CHECK(det_cos(0.0) == 1.0);
  CHECK(det_atan2(0.0, 0.0) == 0.0);
  CHECK(det_atan2(1.0, 0.0) == Approx(kPi / 2));
  CHECK(det_atan2(-1.0, 0.0) == Approx(-kPi / 2));
  CHECK(det_atan2(0.0, -1.0) == Approx(kPi));
  CHECK(det_atan2(-1e-300, -1.0) == Approx(-kPi));
  CHECK(std::isnan(det_sin(std::nan(""))));
  CHECK(std::isnan(det_cos(INFINITY)));
  CHECK(det_atan(INFINITY) == Approx(kPi / 2));
}

TEST_CASE("wrap_angle maps every angle into -pi exclusive to pi inclusive", "[synth][trig]") {
  CHECK(wrap_angle(kPi) == Approx(kPi));
  CHECK(wrap_angle(-kPi) == Approx(kPi));
  CHECK(wrap_angle(3 * kPi + 0.5) == Approx(-kPi + 0.5));
  CHECK(wrap_angle(-7.0) == Approx(-7.0 + 2 * kPi));
  for (int i = -100; i <= 100; ++i) {
    const double w = wrap_angle(i * 0.9);
    CHECK(w > -kPi);
    CHECK(w <= kPi);
    CHECK(std::fabs(std::remainder(w - i * 0.9, 2 * kPi)) < 1e-12);
  }
}

TEST_CASE("NormalTable quantiles and moments", "[synth][trig]") {
  CHECK(NormalTable::quantile(0.5) == Approx(0.0).margin(1e-12));
  CHECK(NormalTable::quantile(0.975) == Approx(1.959963985).epsilon(1e-8));
  CHECK(NormalTable::quantile(0.001) == Approx(-3.090232306).epsilon(1e-8));
  CHECK(NormalTable::quantile(0.3) == Approx(-NormalTable::quantile(0.7)).epsilon(1e-9));
  NormalTable table;
  otl::Pcg32 rng(7);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = table.sample(rng);
    sum += v;
    sum2 += v * v;
  }
  CHECK(sum / n == Approx(0.0).margin(0.01));
  CHECK(sum2 / n == Approx(1.0).margin(0.015));
}

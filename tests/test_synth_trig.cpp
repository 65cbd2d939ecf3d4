// The generator's angle wrap and normal table (its trigonometry is core's, tested in
// test_det_math.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "otl/synth/det_trig.hpp"
#include "otl/synth/lidar.hpp"

using namespace otl::synth;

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

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "otl/report/summary.hpp"
#include "test_report_support.hpp"

using namespace otl::report;

TEST_CASE("evaluation_json carries the scores and the matrix", "[report][summary]") {
  const ConfusionMatrix m = test::hand_matrix();
  Json back;
  std::string error;
  REQUIRE(parse_json(to_json(evaluation_json(m)), back, error));
  CHECK(back.find("samples")->as_uint() == 13);
  CHECK(back.find("accuracy")->as_double() == accuracy(m));
  CHECK(back.find("macro_f1")->as_double() == Approx(46.0 / 105.0));
  const Json* car = back.find("per_class")->find("car");
  REQUIRE(car != nullptr);
  CHECK(car->find("precision")->as_double() == Approx(5.0 / 8.0));
  CHECK(car->find("support")->as_uint() == 6);
  CHECK(back.find("per_class")->find("cyclist")->find("f1")->as_double() == 0.0);
  CHECK(back.find("confusion")->at(1).at(0).as_uint() == 2);
  // Beyond the paper's classes the keys stay distinct.
  CHECK(evaluation_json(ConfusionMatrix(5)).find("per_class")->size() == 5);
}

TEST_CASE("pseudo_label_json: per-class precision and recall", "[report][summary]") {
  PseudoLabelQuality q(3);
  q.add(kCar, kCar, 4);
  q.add(kCar, kUnlabelled, 6);
  q.add(kUnlabelled, kCar);
  const Json j = pseudo_label_json(q);
  CHECK(j.find("precision")->find("car")->as_double() == Approx(0.8));
  CHECK(j.find("recall")->find("car")->as_double() == Approx(0.4));
  CHECK(j.find("labelled")->find("car")->as_uint() == 5);
  CHECK(j.find("unlabelled_truth")->find("car")->as_uint() == 6);
  CHECK(j.find("recall")->find("pedestrian")->as_double() == 0.0);
  CHECK(j.find("confusion")->size() == 4);
}

TEST_CASE("duration histogram: nearest-rank quantiles, exact below 128 us, within 0.4 % above", "[report][summary]") {
  DurationHistogram h;
  CHECK(std::isnan(h.quantile_ms(0.5)));
  CHECK(std::isnan(h.max_ms()));
  CHECK(to_json(timing_json(h)) == "{\n  \"count\": 0,\n  \"median\": null,\n  \"p99\": null,\n  \"max\": null\n}\n");
  for (std::uint32_t us = 100; us >= 1; --us) h.add(us);
  CHECK(h.count() == 100);
  CHECK(h.quantile_ms(0.5) == 0.050);
  CHECK(h.quantile_ms(0.99) == 0.099);
  CHECK(h.quantile_ms(1.0) == 0.100);
  CHECK(h.quantile_ms(0.0) == 0.001);
  CHECK(std::isnan(h.quantile_ms(1.5)));
  const Json t = timing_json(h);
  CHECK(t.find("count")->as_uint() == 100);
  CHECK(t.find("median")->as_double() == 0.050);
  CHECK(t.find("max")->as_double() == 0.100);

  // Above 128 us: every duration falls in its bucket, buckets are narrower than 1/128 of their
  // lower edge, and the quantile (the bucket's middle) is within 0.4 % of the duration.
  for (std::uint32_t us : {128U, 129U, 255U, 256U, 1000U, 12345U, 999999U, 4000000000U, 0xFFFFFFFFU}) {
    INFO(us);
    const std::size_t b = DurationHistogram::bucket_of(us);
    REQUIRE(b < DurationHistogram::kBuckets);
    CHECK(DurationHistogram::lower_edge_us(b) <= us);
    CHECK(us - DurationHistogram::lower_edge_us(b) < DurationHistogram::width_us(b));
    CHECK(DurationHistogram::width_us(b) * 128.0 <= DurationHistogram::lower_edge_us(b));
    DurationHistogram one;
    one.add(us);
    CHECK(one.quantile_ms(0.5) == us / 1000.0);  // clamped to [min, max]: one value is exact
  }
  DurationHistogram big;
  for (std::uint32_t us = 20000; us < 40000; us += 7) big.add(us);
  big.add(5);  // min and max bound the quantiles, max is exact
  big.add(123457);
  const double truth_median_ms = 29.996;  // the 1 430th of the 2 860 durations
  CHECK(big.quantile_ms(0.5) == Approx(truth_median_ms).epsilon(0.004));
  CHECK(big.max_ms() == 123.457);
  CHECK(big.quantile_ms(1.0) == 123.457);
  CHECK(big.quantile_ms(0.0) == 0.005);
}

TEST_CASE("comparator_json: macro-F1 over the classes present, the absent ones named", "[report][summary]") {
  ConfusionMatrix m(3);
  m.add(kCar, kCar, 8);
  m.add(kCar, kPedestrian, 2);  // a prediction of an absent class lowers the present class's recall
  m.add(kCyclist, kCyclist, 5);
  const Json j = comparator_json(m);
  const double car_f1 = 2.0 * 1.0 * 0.8 / 1.8;
  CHECK(j.find("macro_f1")->as_double() == Approx((car_f1 + 1.0) / 2.0));
  CHECK(j.find("macro_f1_all_classes")->as_double() == Approx((car_f1 + 1.0) / 3.0));
  CHECK(j.find("classes_absent")->size() == 1);
  CHECK(j.find("classes_absent")->at(0).as_string() == "pedestrian");
  CHECK(j.find("classes_present")->size() == 2);
  CHECK(absent_classes(m) == "pedestrian");
  CHECK(macro_f1_present(ConfusionMatrix(3)) == 0.0);
}

TEST_CASE("add_confusion_table writes the counts with class names", "[report][summary]") {
  ConfusionMatrix m(3);
  m.add(kCar, kCar, 9);
  m.add(kCyclist, kPedestrian, 2);
  HtmlReport report("r");
  add_confusion_table(report, "held-out", m);
  const std::string html = report.html();
  // car F1 1, cyclist F1 0, pedestrian absent: (1 + 0) / 2.
  CHECK(html.find("held-out (accuracy 0.8182, macro-F1 over the classes present 0.5000; absent: pedestrian)") !=
        std::string::npos);
  CHECK(html.find("<th>cyclist</th><td>0</td><td>2</td><td>0</td>") != std::string::npos);
}

#include <catch2/catch.hpp>

#include "otl/report/metrics.hpp"
#include "test_report_support.hpp"

using namespace otl::report;

using otl::report::test::hand_matrix;

TEST_CASE("confusion matrix counts sums and rows", "[report][metrics]") {
  const ConfusionMatrix m = hand_matrix();
  CHECK(m.total() == 13);
  CHECK(m.correct() == 8);
  CHECK(m.count(kCar, kPedestrian) == 1);
  CHECK(m.truth_count(kCar) == 6);
  CHECK(m.predicted_count(kCar) == 8);
  CHECK(m.predicted_count(kCyclist) == 0);
  const auto rows = m.rows();
  REQUIRE(rows.size() == 3);
  CHECK(rows[0] == std::vector<std::uint64_t>{5, 1, 0});
  CHECK(rows[1] == std::vector<std::uint64_t>{2, 3, 0});
  CHECK(rows[2] == std::vector<std::uint64_t>{1, 1, 0});
}

TEST_CASE("accuracy per-class scores and macro-F1 match the hand computation", "[report][metrics]") {
  const ConfusionMatrix m = hand_matrix();
  CHECK(accuracy(m) == Approx(8.0 / 13.0).epsilon(1e-15));
  const ClassScores car = class_scores(m, kCar);
  CHECK(car.precision == Approx(5.0 / 8.0));
  CHECK(car.recall == Approx(5.0 / 6.0));
  CHECK(car.f1 == Approx(5.0 / 7.0));
  CHECK(car.support == 6);
  const ClassScores pedestrian = class_scores(m, kPedestrian);
  CHECK(pedestrian.precision == Approx(3.0 / 5.0));
  CHECK(pedestrian.recall == Approx(3.0 / 5.0));
  CHECK(pedestrian.f1 == Approx(3.0 / 5.0));
  // Never predicted: precision undefined -> 0, recall 0, F1 0; it still counts in the mean.
  const ClassScores cyclist = class_scores(m, kCyclist);
  CHECK(cyclist.precision == 0.0);
  CHECK(cyclist.recall == 0.0);
  CHECK(cyclist.f1 == 0.0);
  CHECK(macro_f1(m) == Approx(46.0 / 105.0).epsilon(1e-15));
}

TEST_CASE("a class with no samples at all contributes F1 0 to the macro mean", "[report][metrics]") {
  ConfusionMatrix m(3);
  m.add(kCar, kCar, 4);
  m.add(kPedestrian, kPedestrian, 4);
  CHECK(accuracy(m) == 1.0);
  CHECK(macro_f1(m) == Approx(2.0 / 3.0));
}

TEST_CASE("empty matrices and out-of-range ids", "[report][metrics]") {
  ConfusionMatrix m(3);
  CHECK(accuracy(m) == 0.0);
  CHECK(macro_f1(m) == 0.0);
  m.add(3, kCar);
  m.add(kCar, kUnlabelled, 2);
  CHECK(m.total() == 0);
  CHECK(m.rejected() == 3);
  CHECK(m.count(7, 7) == 0);
  CHECK(class_scores(m, 9).f1 == 0.0);
  CHECK(macro_f1(ConfusionMatrix(0)) == 0.0);
}

TEST_CASE("merge adds counts - a different K is rejected not mixed", "[report][metrics]") {
  ConfusionMatrix sum(3);
  sum.merge(hand_matrix());
  sum.merge(hand_matrix());
  CHECK(sum.total() == 26);
  CHECK(sum.count(kCar, kCar) == 10);
  CHECK(macro_f1(sum) == Approx(46.0 / 105.0));  // scale-invariant
  ConfusionMatrix two(2);
  two.add(0, 1, 4);
  sum.merge(two);
  CHECK(sum.total() == 26);
  CHECK(sum.rejected() == 4);
}

TEST_CASE("pseudo-label quality: unlabelled is its own outcome", "[report][metrics]") {
  PseudoLabelQuality q(3);
  q.add(kCar, kCar, 4);
  q.add(kCar, kPedestrian);
  q.add(kCar, kUnlabelled, 5);
  q.add(kPedestrian, kPedestrian, 2);
  q.add(kPedestrian, kUnlabelled, 2);
  q.add(kUnlabelled, kCar);         // a label on a cluster without ground truth: false positive
  q.add(kUnlabelled, kUnlabelled, 10);  // neither: counts for nothing
  const ClassScores car = q.scores(kCar);
  CHECK(car.precision == Approx(4.0 / 5.0));
  CHECK(car.recall == Approx(4.0 / 10.0));
  CHECK(car.f1 == Approx(2.0 * 0.8 * 0.4 / 1.2));
  const ClassScores pedestrian = q.scores(kPedestrian);
  CHECK(pedestrian.precision == Approx(2.0 / 3.0));
  CHECK(pedestrian.recall == Approx(2.0 / 4.0));
  CHECK(q.scores(kCyclist).precision == 0.0);
  CHECK(q.scores(kCyclist).recall == 0.0);
  CHECK(q.labelled(kCar) == 5);
  CHECK(q.unlabelled_truth(kCar) == 5);
  CHECK(q.matrix().classes() == 4);
  q.add(5, kCar);
  q.add(kCar, 9);
  CHECK(q.rejected() == 2);
  CHECK(q.scores(kUnlabelled).precision == 0.0);
}

TEST_CASE("class names", "[report][metrics]") {
  CHECK(std::string(class_name(kCar)) == "car");
  CHECK(std::string(class_name(kPedestrian)) == "pedestrian");
  CHECK(std::string(class_name(kCyclist)) == "cyclist");
  CHECK(std::string(class_name(kUnlabelled)) == "unknown");
}

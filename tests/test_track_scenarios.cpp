// Scenario tests named for their geometry: ground truth generated here, measurements =
// truth + N(0, 0.15^2 I), scored by nearest confirmed track (test_track_support.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "test_track_support.hpp"

using namespace otl::track;
using namespace otl::track::test;
using otl::Vec2f;

namespace {

const auto constant = [](double value) { return [value](double) { return value; }; };

/// Prints every target's score and checks the thresholds on each.
void check_targets(const char* name, const ScenarioResult& r, double max_rmse_m, double min_majority) {
  for (std::size_t i = 0; i < r.targets.size(); ++i) {
    const TargetScore& s = r.targets[i];
    WARN(name << " target " << i << ": rmse " << s.rmse_m << " m, switches " << s.id_switches << ", majority "
              << s.majority_fraction() << ", tracked " << s.frames_tracked << "/" << s.frames_present);
    CHECK(s.rmse_m <= max_rmse_m);
    CHECK(s.id_switches == 0);
    CHECK(s.majority_fraction() >= min_majority);
  }
}

}  // namespace

TEST_CASE("scenario straight line: RMSE <= 0.3 m, one id", "[track][scenario]") {
  const std::vector<TargetTruth> truths = {
      integrate_target(0, 100, 0.1, Vec2f(5.0F, -3.0F), constant(10.0), constant(0.3)),
      integrate_target(0, 100, 0.1, Vec2f(-20.0F, 15.0F), constant(1.4), constant(-2.0)),  // pedestrian
  };
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, ScenarioOptions{});
  check_targets("straight", r, 0.3, 0.9);
}

TEST_CASE("scenario constant turn: RMSE <= 0.3 m, one id", "[track][scenario]") {
  const std::vector<TargetTruth> truths = {
      integrate_target(0, 100, 0.1, Vec2f(0.0F, 0.0F), constant(8.0), [](double t) { return 0.3 * t; }),
      integrate_target(0, 100, 0.1, Vec2f(30.0F, 0.0F), constant(5.0), [](double t) { return 1.0 - 0.5 * t; }),
  };
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, ScenarioOptions{});
  check_targets("turn", r, 0.3, 0.95);
}

TEST_CASE("scenario stop-and-go: one id through the stop", "[track][scenario]") {
  // 8 m/s for 3 s, brake at 4 m/s^2 to 0, stand 2 s, accelerate at 1.5 m/s^2 (= sigma_a of
  // CV/CTRV) to 6 m/s.  From standstill at 2 m/s^2 the filter lags by ~0.3 m, the 3-sigma gate
  // (~0.5 m) loses the target and a new id starts (docs/design/track.md, Known limits).
  const auto speed = [](double t) {
    if (t < 3.0) return 8.0;
    if (t < 5.0) return 8.0 - 4.0 * (t - 3.0);
    if (t < 7.0) return 0.0;
    return std::min(6.0, 1.5 * (t - 7.0));
  };
  const std::vector<TargetTruth> truths = {integrate_target(0, 120, 0.1, Vec2f(0.0F, 0.0F), speed, constant(0.5))};
  ScenarioOptions o;
  o.frames = 120;
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, o);
  check_targets("stop-and-go", r, 0.3, 0.95);
}

TEST_CASE("scenario two targets crossing at 2 m separation: no id switch", "[track][scenario]") {
  SECTION("opposite directions, lanes 2 m apart") {
    const std::vector<TargetTruth> truths = {
        integrate_target(0, 100, 0.1, Vec2f(-40.0F, 0.0F), constant(8.0), constant(0.0)),
        integrate_target(0, 100, 0.1, Vec2f(40.0F, 2.0F), constant(8.0), constant(kPi)),
    };
    const ScenarioResult r = run_scenario(TrackerConfig{}, truths, ScenarioOptions{});
    check_targets("passing", r, 0.3, 0.95);
    CHECK(r.targets[0].majority_id != r.targets[1].majority_id);
  }
  SECTION("X crossing at 90 degrees, closest approach 2 m") {
    // A along +x through the origin at t = 5 s; B along +y, at the origin at t = 5 s + 2 m
    // / (8 m/s * sqrt 2) ... chosen so that min |A - B| = 2 m: B lags by 2 sqrt(2) / 8 s.
    const double lag = 2.0 * std::sqrt(2.0) / 8.0;
    const std::vector<TargetTruth> truths = {
        integrate_target(0, 100, 0.1, Vec2f(-40.0F, 0.0F), constant(8.0), constant(0.0)),
        integrate_target(0, 100, 0.1, Vec2f(0.0F, static_cast<float>(-40.0 - 8.0 * lag)), constant(8.0),
                         constant(kPi / 2.0)),
    };
    double min_distance = 1e9;
    for (int f = 0; f < 100; ++f) min_distance = std::min(min_distance, double((truths[0].at(f) - truths[1].at(f)).norm()));
    CHECK(min_distance == Approx(2.0).margin(0.1));
    const ScenarioResult r = run_scenario(TrackerConfig{}, truths, ScenarioOptions{});
    check_targets("crossing", r, 0.3, 0.95);
    CHECK(r.targets[0].majority_id != r.targets[1].majority_id);
  }
}

TEST_CASE("scenario births and deaths: each target one id, dead targets' tracks end", "[track][scenario]") {
  const std::vector<TargetTruth> truths = {
      integrate_target(0, 60, 0.1, Vec2f(0.0F, 0.0F), constant(6.0), constant(0.0)),
      integrate_target(20, 80, 0.1, Vec2f(0.0F, 20.0F), constant(9.0), constant(-0.2)),
      integrate_target(50, 30, 0.1, Vec2f(-10.0F, -15.0F), constant(1.2), constant(1.2)),
  };
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, ScenarioOptions{});
  check_targets("births/deaths", r, 0.3, 0.9);
  CHECK(r.targets[0].majority_id != r.targets[1].majority_id);
  CHECK(r.targets[1].majority_id != r.targets[2].majority_id);
  CHECK(r.max_live_tracks <= 4);
  CHECK(r.final_live_tracks == 1);  // only target 1 is still present at frame 99
}

TEST_CASE("scenario with 10 % clutter: targets keep their ids, clutter tracks die", "[track][scenario]") {
  std::vector<TargetTruth> truths;
  for (int i = 0; i < 10; ++i) {
    truths.push_back(integrate_target(0, 100, 0.1, Vec2f(-30.0F, -25.0F + 5.0F * static_cast<float>(i)),
                                      constant(4.0 + 0.5 * i), constant(0.05 * (i - 5))));
  }
  ScenarioOptions o;
  o.clutter_fraction = 0.1F;
  o.seed = 11;
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, o);
  check_targets("clutter", r, 0.3, 0.9);
  CHECK(r.final_live_tracks <= 12);
}

TEST_CASE("scenario with 20 % missed detections: tracks coast through the gaps", "[track][scenario]") {
  std::vector<TargetTruth> truths;
  for (int i = 0; i < 5; ++i) {
    truths.push_back(integrate_target(0, 100, 0.1, Vec2f(0.0F, 8.0F * static_cast<float>(i)), constant(3.0 + 2.0 * i),
                                      [i](double t) { return 0.05 * i * t; }));
  }
  ScenarioOptions o;
  o.miss_probability = 0.2F;
  o.seed = 5;
  const ScenarioResult r = run_scenario(TrackerConfig{}, truths, o);
  check_targets("misses", r, 0.4, 0.8);  // RMSE includes coasting frames on turns up to 0.2 rad/s
}

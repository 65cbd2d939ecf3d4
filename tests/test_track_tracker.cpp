// Tracker bookkeeping: lifecycle table, ids, history and labels, redundancy removal, ego
// pose, every cap, bad input, numerical failure, zero allocations per frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "otl/test/alloc_counter.hpp"
#include "test_track_support.hpp"

using namespace otl::track;
using otl::Status;
using otl::Vec2f;
using otl::Vec3f;
using otl::track::test::measurement;
using otl::track::test::TrackerHarness;

namespace {

constexpr double kDt = 0.1;

/// count measurements 10 m apart on the x axis (each spawns its own track).
std::vector<Measurement> row_of(std::uint32_t count) {
  std::vector<Measurement> m;
  for (std::uint32_t i = 0; i < count; ++i) m.push_back(measurement(10.0F * static_cast<float>(i), 0.0F, i));
  return m;
}

/// Drives one stationary target at (10, 5): hit[k] says whether frame k has its measurement.
/// Returns the stage of the (single) track after each frame, 0 when there is none.
std::vector<int> stages_for(const std::vector<bool>& hit, TrackerHarness& h) {
  std::vector<int> stages;
  for (std::size_t k = 0; k < hit.size(); ++k) {
    std::vector<Measurement> m;
    if (hit[k]) m.push_back(measurement(10.0F, 5.0F, 0));
    h.step(static_cast<double>(k) * kDt, static_cast<std::uint32_t>(k), m);
    const auto alive = h.alive();
    stages.push_back(alive.empty() ? 0 : alive.front()->stage);
  }
  return stages;
}

}  // namespace

TEST_CASE("config defaults are the reference parameters and validate", "[track][config]") {
  const TrackerConfig c;
  CHECK(c.validate() == Status::ok);
  CHECK(c.max_tracks == 128);
  CHECK(c.max_measurements == 512);
  CHECK(c.gate_threshold == 9.22F);
  CHECK(c.gate_probability == 0.99F);
  CHECK(c.detection_probability == 0.9F);
  CHECK(c.measurement_sigma_m == 0.15F);
  CHECK(c.ukf_alpha == 0.0025F);
  CHECK(c.mode_transition[0][0] == 0.9F);
  CHECK(c.mode_transition[1][2] == 0.05F);
  CHECK(c.explosion_threshold == 1000.0F);
  CHECK(c.stable_stage == 4);
  CHECK(c.lost_stage == 10);
}

TEST_CASE("invalid configs are rejected and leave the tracker uninitialised", "[track][config]") {
  const auto rejected = [](auto mutate) {
    TrackerConfig c;
    mutate(c);
    TrackerHarness h(c);
    return c.validate() == Status::invalid_config && h.status == Status::invalid_config && !h.tracker.initialized();
  };
  CHECK(rejected([](TrackerConfig& c) { c.max_tracks = 0; }));
  CHECK(rejected([](TrackerConfig& c) { c.max_tracks = kMaxTracks + 1; }));
  CHECK(rejected([](TrackerConfig& c) { c.max_measurements = 0; }));
  CHECK(rejected([](TrackerConfig& c) { c.max_gated_per_track = kMaxGated + 1; }));
  CHECK(rejected([](TrackerConfig& c) { c.history_length = kMaxHistory + 1; }));
  CHECK(rejected([](TrackerConfig& c) { c.ukf_alpha = 0.0F; }));
  CHECK(rejected([](TrackerConfig& c) { c.mode_transition[0][1] = 0.5F; }));
  CHECK(rejected([](TrackerConfig& c) { c.gate_probability = 1.5F; }));
  CHECK(rejected([](TrackerConfig& c) { c.measurement_sigma_m = std::nanf(""); }));
  CHECK(rejected([](TrackerConfig& c) { c.lost_stage = c.stable_stage; }));
  CHECK(rejected([](TrackerConfig& c) { c.max_dt_s = -1.0F; }));
  CHECK(rejected([](TrackerConfig& c) { c.association = static_cast<Association>(7); }));
}

TEST_CASE("init reports an arena that is too small", "[track][caps]") {
  const TrackerConfig c;
  std::vector<unsigned char> buffer(Tracker::required_bytes(c) / 2);
  otl::Arena arena(buffer.data(), buffer.size());
  Tracker tracker;
  CHECK(tracker.init(c, arena) == Status::capacity_exceeded);
  CHECK_FALSE(tracker.initialized());
  FrameReport report;
  CHECK(tracker.step(FrameInput{}, report) == Status::not_initialized);
}

TEST_CASE("lifecycle: Init -> 2 -> 3 -> Stable, 6 misses survive, the 7th kills", "[track][lifecycle]") {
  TrackerHarness h;
  std::vector<bool> hit(5, true);
  hit.insert(hit.end(), 7, false);
  const std::vector<int> stages = stages_for(hit, h);
  const std::vector<int> expected = {1, 2, 3, 4, 4, 5, 6, 7, 8, 9, 10, 0};
  CHECK(stages == expected);
}

TEST_CASE("lifecycle: a re-detected coasting track returns to Stable, a Lost one dies", "[track][lifecycle]") {
  SECTION("occluded + hit -> Stable") {
    TrackerHarness h;
    const std::vector<int> stages = stages_for({true, true, true, true, false, false, true}, h);
    CHECK(stages == std::vector<int>{1, 2, 3, 4, 5, 6, 4});
  }
  SECTION("Lost + hit -> Die (reference), and the measurement spawns nothing that frame") {
    TrackerHarness h;
    std::vector<bool> hit(4, true);
    hit.insert(hit.end(), 6, false);
    hit.push_back(true);
    const std::vector<int> stages = stages_for(hit, h);
    CHECK(stages[9] == 10);
    CHECK(stages[10] == 0);
    CHECK(h.tracker.live_tracks() == 0);
  }
}

TEST_CASE("lifecycle: tentative tracks die on a miss, Init dies without a second measurement",
          "[track][lifecycle]") {
  SECTION("Init without measurement") {
    TrackerHarness h;
    CHECK(stages_for({true, false}, h) == std::vector<int>{1, 0});
    CHECK(h.report.tracks_died == 1);
  }
  SECTION("stage 2 and 3 miss") {
    TrackerHarness h2;
    CHECK(stages_for({true, true, false}, h2) == std::vector<int>{1, 2, 0});
    TrackerHarness h3;
    CHECK(stages_for({true, true, true, false}, h3) == std::vector<int>{1, 2, 3, 0});
  }
}

TEST_CASE("second initialisation sets speed and heading from the two measurements", "[track][lifecycle]") {
  TrackerHarness h;
  h.step(0.0, 0, {measurement(10.0F, 5.0F, 0)});
  h.step(0.1, 1, {measurement(10.6F, 5.8F, 0)});  // 1 m in 0.1 s at atan2(0.8, 0.6)
  const auto alive = h.alive();
  REQUIRE(alive.size() == 1);
  const Track& t = *alive.front();
  CHECK(t.stage == 2);
  CHECK(t.x(kSpeed) == Approx(10.0F).epsilon(1e-4));
  CHECK(t.x(kYaw) == Approx(std::atan2(0.8F, 0.6F)).epsilon(1e-5));
  CHECK(t.x(kPx) == 10.6F);
  for (const ModelState& m : t.models) CHECK(m.x(kSpeed) == t.x(kSpeed));
}

TEST_CASE("ids are unique, increasing and never reused, also across reset()", "[track][ids]") {
  TrackerHarness h;
  h.step(0.0, 0, {measurement(0.0F, 0.0F, 0), measurement(30.0F, 0.0F, 1)});
  CHECK(h.tracker.next_id() == 3);
  h.step(0.1, 1, {});  // both Init tracks die
  CHECK(h.tracker.live_tracks() == 0);
  h.step(0.2, 2, {measurement(0.0F, 0.0F, 0)});
  const auto alive = h.alive();
  REQUIRE(alive.size() == 1);
  CHECK(alive.front()->id == 3);
  h.tracker.reset();
  CHECK(h.tracker.live_tracks() == 0);
  h.step(0.0, 0, {measurement(5.0F, 0.0F, 0)});
  CHECK(h.alive().front()->id == 4);
}

TEST_CASE("history, carried measurement and sticky label", "[track][history]") {
  TrackerConfig c;
  c.history_length = 3;
  TrackerHarness h(c);
  const std::int32_t classes[5] = {kUnknownClass, 0, kUnknownClass, kUnknownClass, 1};
  for (std::uint32_t k = 0; k < 5; ++k) {
    Measurement m = measurement(10.0F, 5.0F, 40 + k, classes[k], classes[k] == kUnknownClass ? 1.0F : 0.8F);
    m.box.yaw_rad = 0.25F;
    h.step(k * kDt, 100 + k, {m});
    const Track& t = *h.alive().front();
    if (k == 0) CHECK(t.label == kUnknownClass);
    if (k == 1 || k == 2 || k == 3) CHECK(t.label == 0);
  }
  const Track& t = *h.alive().front();
  CHECK(t.label == 1);
  CHECK(t.label_score == 0.8F);
  REQUIRE(t.history.size() == 3);
  CHECK(t.history[0].frame == 102);
  CHECK(t.history[0].measurement_index == 42);
  CHECK(t.history[2].frame == 104);
  CHECK(t.history[2].annotator_class == 1);
  CHECK(t.history[2].annotator_score == 0.8F);
  CHECK(t.carried.index == 44);
  CHECK(t.carried.box.size.x() == 4.0F);
}

TEST_CASE("output set: tentative and confirmed tracks, static objects use the carried pose", "[track][output]") {
  TrackerHarness h;
  for (std::uint32_t k = 0; k < 12; ++k) h.step(k * kDt, k, {measurement(10.0F, 5.0F, 0)});
  otl::StaticVector<TrackOutput, 8> out;
  CHECK(h.tracker.collect_output(out) == Status::ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].phase == TrackPhase::confirmed);
  CHECK(out[0].is_static);
  CHECK(out[0].position == Vec2f(10.0F, 5.0F));
  for (std::uint32_t k = 12; k < 15; ++k) h.step(k * kDt, k, {});  // stage 5, 6, 7
  CHECK(h.tracker.collect_output(out) == Status::ok);
  CHECK(out.empty());  // coasting tracks beyond Occlusion are not output
  CHECK(h.tracker.live_tracks() == 1);
  otl::StaticVector<TrackOutput, 1> small;
  TrackerHarness two;
  two.step(0.0, 0, {measurement(0.0F, 0.0F, 0), measurement(20.0F, 0.0F, 1)});
  CHECK(two.tracker.collect_output(small) == Status::capacity_exceeded);
  CHECK(small.size() == 1);
}

TEST_CASE("collect_live: slot, this frame's measurement, spawn, last update time and state of every live track",
          "[track][output]") {
  TrackerHarness h;
  otl::StaticVector<TrackOutput, 8> live;
  otl::StaticVector<TrackOutput, 8> out;
  // A stands at (10, 5) from frame 0; B at (-20, 0) appears at frame 2; A misses frames 6 and 7.
  for (std::uint32_t k = 0; k < 10; ++k) {
    std::vector<Measurement> m;
    const bool a_seen = k != 6 && k != 7;
    if (a_seen) m.push_back(measurement(10.0F, 5.0F, 70 + k));
    if (k >= 2) m.push_back(measurement(-20.0F, 0.0F, 90 + k));
    const double t_s = 1.5 + k * kDt;
    REQUIRE(h.step(t_s, k, m) == Status::ok);
    REQUIRE(h.tracker.collect_live(live) == Status::ok);
    REQUIRE(h.tracker.collect_output(out) == Status::ok);
    REQUIRE(live.size() == (k >= 2 ? 2U : 1U));
    std::size_t outputs = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
      const TrackOutput& o = live[i];
      INFO("frame " << k << " track " << o.id);
      // The oracle: the tracker's own table (slot, history).
      REQUIRE(h.tracker.slot_alive(o.slot));
      const Track& t = h.tracker.track(o.slot);
      CHECK(t.id == o.id);
      if (i > 0) CHECK(o.slot > live[i - 1].slot);
      const bool updated = t.history.back().frame == k;
      CHECK(o.measurement == (updated ? t.history.back().measurement_index : kNoMeasurement));
      CHECK(o.state == t.x);
      CHECK(o.is_output == t.is_output);
      CHECK(o.phase == t.phase);
      const bool is_a = o.id == 1;
      CHECK(o.spawned == (is_a ? k == 0 : k == 2));
      if (is_a) {
        CHECK(o.measurement == (a_seen ? 70 + k : kNoMeasurement));
        CHECK(o.last_update_s == 1.5 + (a_seen ? k : 5U) * kDt);
      } else {
        CHECK(o.measurement == 90 + k);
        CHECK(o.last_update_s == t_s);
      }
      if (o.is_output) {
        REQUIRE(outputs < out.size());
        CHECK(out[outputs].id == o.id);
        CHECK(out[outputs].slot == o.slot);
        CHECK(out[outputs].measurement == o.measurement);
        ++outputs;
      }
    }
    CHECK(outputs == out.size());
  }
  otl::StaticVector<TrackOutput, 1> small;
  CHECK(h.tracker.collect_live(small) == Status::capacity_exceeded);
  CHECK(small.size() == 1);
}

TEST_CASE("redundancy removal keeps the oldest of overlapping outputs", "[track][output]") {
  TrackerHarness h;
  for (std::uint32_t k = 0; k < 6; ++k) h.step(k * kDt, k, {measurement(10.0F, 5.0F, 0)});
  // A second measurement 0.3 m away spawns a track whose output overlaps the old one.
  h.step(0.6, 6, {measurement(10.0F, 5.0F, 0), measurement(10.3F, 5.3F, 1, 2, 0.9F)});
  CHECK(h.report.tracks_spawned == 1);
  CHECK(h.report.tracks_redundant == 1);
  const auto alive = h.alive();
  REQUIRE(alive.size() == 1);
  CHECK(alive.front()->id == 1);
  CHECK(alive.front()->label == 2);  // the group's label goes to the kept track
  SECTION("well separated outputs all survive, also on the first frame") {
    TrackerHarness g;
    g.step(0.0, 0, {measurement(0.0F, 0.0F, 0), measurement(2.0F, 0.0F, 1), measurement(0.0F, 2.0F, 2)});
    CHECK(g.tracker.live_tracks() == 3);
    CHECK(g.report.tracks_redundant == 0);
  }
}

TEST_CASE("ego pose: a static object seen from a moving sensor is static in the world", "[track][ego]") {
  TrackerHarness h;
  for (std::uint32_t k = 0; k < 20; ++k) {
    const float ego_x = 1.0F * static_cast<float>(k);  // 10 m/s forward, yawed by 0.3 rad
    otl::RigidTransform pose;
    pose.rotation = Eigen::AngleAxisf(0.3F, Vec3f::UnitZ()).toRotationMatrix();
    pose.translation = Vec3f(ego_x * std::cos(0.3F), ego_x * std::sin(0.3F), 0.0F);
    const Vec3f world(40.0F, 10.0F, 0.0F);
    const Vec3f sensor = pose.inverse().apply(world);
    Measurement m = measurement(sensor.x(), sensor.y(), 0);
    m.z_m = sensor.z();
    h.step(k * kDt, k, {m}, &pose);
  }
  const auto alive = h.alive();
  REQUIRE(alive.size() == 1);
  CHECK(alive.front()->x(kPx) == Approx(40.0F).margin(0.02));
  CHECK(alive.front()->x(kPy) == Approx(10.0F).margin(0.02));
  CHECK(std::fabs(alive.front()->x(kSpeed)) < 0.05F);
  CHECK(alive.front()->is_static);
}

TEST_CASE("cap: max_tracks refuses spawns and keeps what fits", "[track][caps]") {
  TrackerConfig c;
  c.max_tracks = 4;
  TrackerHarness h(c);
  const std::vector<Measurement> m = row_of(6);
  CHECK(h.step(0.0, 0, m) == Status::capacity_exceeded);
  CHECK(h.report.tracks_spawned == 4);
  CHECK(h.report.spawns_refused == 2);
  CHECK((h.report.faults & kFaultTrackCap) != 0U);
  CHECK(h.tracker.live_tracks() == 4);
  CHECK(h.step(0.1, 1, m) == Status::capacity_exceeded);  // 4 tracks update, 2 still refused
  CHECK(h.tracker.live_tracks() == 4);
  for (const Track* t : h.alive()) CHECK(t->stage == 2);
}

TEST_CASE("cap: max_measurements drops the rest and counts it", "[track][caps]") {
  TrackerConfig c;
  c.max_measurements = 3;
  TrackerHarness h(c);
  CHECK(h.step(0.0, 0, row_of(5)) == Status::capacity_exceeded);
  CHECK(h.report.measurements_used == 3);
  CHECK(h.report.measurements_dropped == 2);
  CHECK((h.report.faults & kFaultMeasurementCap) != 0U);
  CHECK(h.tracker.live_tracks() == 3);
}

TEST_CASE("cap: max_gated_per_track keeps the smallest NIS", "[track][caps]") {
  TrackerConfig c;
  c.max_gated_per_track = 2;
  c.association = Association::all_gated;
  TrackerHarness h(c);
  h.step(0.0, 0, {measurement(10.0F, 5.0F, 0)});
  std::vector<Measurement> m;
  for (std::uint32_t i = 0; i < 5; ++i) m.push_back(measurement(10.0F + 0.1F * static_cast<float>(i), 5.0F, i));
  CHECK(h.step(0.1, 1, m) == Status::capacity_exceeded);
  CHECK(h.report.gated_overflow == 3);
  CHECK((h.report.faults & kFaultGatedCap) != 0U);
  const auto alive = h.alive();
  // The track took the nearest measurement for its second initialisation; in all_gated mode
  // every gated one is marked used, the 3 beyond the cap spawn new tracks.
  REQUIRE(!alive.empty());
  const Track* first = h.find(1);
  REQUIRE(first != nullptr);
  CHECK(first->carried.index == 0);
  CHECK(h.report.tracks_spawned == 3);
}

TEST_CASE("all_gated association: a confirmed track updates with several gated measurements", "[track][pda]") {
  TrackerConfig c;
  c.association = Association::all_gated;
  TrackerHarness h(c);
  for (std::uint32_t k = 0; k < 6; ++k) h.step(k * kDt, k, {measurement(10.0F, 5.0F, 0)});
  h.step(0.6, 6, {measurement(10.1F, 5.0F, 0), measurement(9.9F, 5.0F, 1)});
  const Track* t = h.find(1);
  REQUIRE(t != nullptr);
  CHECK(t->stage == 4);
  CHECK(t->x(kPx) == Approx(10.0F).margin(0.02));
  CHECK(h.report.tracks_spawned == 0);
}

TEST_CASE("bad input: non-finite measurements are skipped and counted", "[track][input]") {
  TrackerHarness h;
  Measurement bad = measurement(std::nanf(""), 1.0F, 0);
  Measurement inf = measurement(1.0F, INFINITY, 1);
  Measurement bad_score = measurement(3.0F, 1.0F, 2, 0, std::nanf(""));
  CHECK(h.step(0.0, 0, {bad, measurement(5.0F, 5.0F, 3), inf, bad_score}) == Status::non_finite_input);
  CHECK(h.report.measurements_non_finite == 3);
  CHECK(h.report.measurements_used == 1);
  CHECK((h.report.faults & kFaultNonFiniteMeasurement) != 0U);
  CHECK(h.tracker.live_tracks() == 1);
  for (const Track* t : h.alive()) CHECK(all_finite(t->x));
  SECTION("a finite measurement that overflows in the ego transform is skipped too") {
    otl::RigidTransform pose;
    pose.translation = Vec3f(3e38F, 0.0F, 0.0F);
    CHECK(h.step(0.1, 1, {measurement(3e38F, 0.0F, 7)}, &pose) == Status::non_finite_input);
    CHECK(h.report.measurements_non_finite == 1);
  }
}

TEST_CASE("bad input: dt <= 0, non-finite time or pose refuse the frame", "[track][input]") {
  TrackerHarness h;
  h.step(1.0, 0, {measurement(5.0F, 5.0F, 0)});
  h.step(1.1, 1, {measurement(5.5F, 5.0F, 0)});
  const StateVec x_before = h.alive().front()->x;
  const StateCov p_before = h.alive().front()->p;
  const std::uint8_t stage_before = h.alive().front()->stage;
  const auto unchanged = [&]() {
    const Track& now = *h.alive().front();
    return h.tracker.live_tracks() == 1 && now.x == x_before && now.p == p_before && now.stage == stage_before;
  };
  CHECK(h.step(1.1, 2, {measurement(6.0F, 5.0F, 0)}) == Status::time_not_increasing);
  CHECK((h.report.faults & kFaultTimeNotIncreasing) != 0U);
  CHECK(unchanged());
  CHECK(h.step(1.0, 2, {measurement(6.0F, 5.0F, 0)}) == Status::time_not_increasing);
  CHECK(unchanged());
  CHECK(h.step(std::nan(""), 2, {measurement(6.0F, 5.0F, 0)}) == Status::non_finite_input);
  CHECK(unchanged());
  otl::RigidTransform pose;
  pose.translation.x() = std::nanf("");
  CHECK(h.step(1.2, 2, {measurement(6.0F, 5.0F, 0)}, &pose) == Status::non_finite_input);
  CHECK((h.report.faults & kFaultNonFiniteTime) != 0U);
  CHECK(unchanged());
  CHECK(h.step(1.2, 2, {measurement(6.0F, 5.0F, 0)}) == Status::ok);  // time still usable
  CHECK(h.alive().front()->stage == 3);
}

TEST_CASE("numerical failure: a non-finite innovation drops the track with a counted status", "[track][numerics]") {
  TrackerConfig c;
  c.initial_speed_var_m2ps2 = 1e30F;  // predicted position variance ~1e28: det S overflows float
  c.explosion_threshold = 3e38F;
  TrackerHarness h(c);
  h.step(0.0, 0, {measurement(5.0F, 5.0F, 0)});
  CHECK(h.step(0.1, 1, {measurement(5.0F, 5.0F, 0)}) == Status::numerical_failure);
  CHECK(h.report.tracks_numerical == 1);
  CHECK((h.report.faults & kFaultNumerical) != 0U);
  for (const Track* t : h.alive()) {
    CHECK(all_finite(t->x));
    CHECK(all_finite(t->p));
  }
}

TEST_CASE("explosion: a covariance above the threshold kills the track", "[track][numerics]") {
  TrackerConfig c;
  c.explosion_threshold = 1.0F;  // det(P0) = 0.5 * 0.5 * 3 * 10 * 1 = 7.5 > 1
  TrackerHarness h(c);
  h.step(0.0, 0, {measurement(5.0F, 5.0F, 0)});
  CHECK(h.step(0.1, 1, {}) == Status::ok);
  CHECK(h.report.tracks_exploded == 1);
  CHECK((h.report.faults & kFaultExplosion) != 0U);
  CHECK(h.tracker.live_tracks() == 0);
}

TEST_CASE("reference process noise: Q frozen at yaw 0 and the first dt", "[track][quirks]") {
  TrackerConfig c;
  c.reference_process_noise = true;
  TrackerHarness h(c);
  h.step(0.0, 0, {measurement(5.0F, 5.0F, 0)});
  h.step(0.1, 1, {measurement(5.0F, 5.5F, 0)});
  CHECK(h.alive().front()->frozen_noise_dt_s == Approx(0.1F));
  h.step(0.25, 2, {measurement(5.0F, 6.25F, 0)});
  CHECK(h.alive().front()->id == 1);
  CHECK(h.alive().front()->frozen_noise_dt_s == Approx(0.1F));
  TrackerHarness fixed;
  fixed.step(0.0, 0, {measurement(5.0F, 5.0F, 0)});
  fixed.step(0.1, 1, {measurement(5.0F, 6.0F, 0)});
  CHECK(fixed.alive().front()->frozen_noise_dt_s == 0.0F);
}

TEST_CASE("zero heap allocations per frame after init", "[track][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  TrackerConfig c;
  c.association = Association::all_gated;
  TrackerHarness h(c);
  REQUIRE(h.status == Status::ok);
  otl::Pcg32 rng(6, 9);
  std::vector<std::vector<Measurement>> frames(40);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (std::uint32_t i = 0; i < 30; ++i) {
      frames[f].push_back(measurement(3.0F * static_cast<float>(i) + 0.1F * static_cast<float>(f),
                                      0.05F * static_cast<float>(rng.normal()), i));
    }
    frames[f].push_back(measurement(std::nanf(""), 0.0F, 99));
  }
  otl::StaticVector<TrackOutput, 128> out;
  std::size_t allocations = 0;
  {
    otl::test::AllocRegion region;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      FrameInput in;
      in.timestamp_s = static_cast<double>(f) * kDt;
      in.frame = static_cast<std::uint32_t>(f);
      in.measurements = otl::Span<const Measurement>(frames[f].data(), frames[f].size());
      FrameReport report;
      h.tracker.step(in, report);
      h.tracker.collect_output(out);
    }
    allocations = region.allocations();
  }
  CHECK(allocations == 0);
  CHECK(h.tracker.live_tracks() == 30);
}

TEST_CASE("second initialisation covariance: a 20 m/s target (fixed) vs the reference P", "[track][quirks]") {
  const auto run = [](bool reference) {
    TrackerConfig c;
    c.reference_second_init_covariance = reference;
    auto h = std::make_unique<TrackerHarness>(c);
    std::size_t exploded = 0;
    for (std::uint32_t k = 0; k < 6; ++k) {
      h->step(k * kDt, k, {measurement(2.0F * static_cast<float>(k), 3.0F, 0)});
      exploded += h->report.tracks_exploded;
    }
    return std::make_pair(std::move(h), exploded);
  };
  const auto fixed = run(false);
  REQUIRE(fixed.first->find(1) != nullptr);
  CHECK(fixed.first->find(1)->stage == 4);
  CHECK(fixed.first->find(1)->x(kSpeed) == Approx(20.0F).margin(0.5));
  CHECK(fixed.second == 0);
  // Reference: yaw variance 10 survives the second initialisation; the next prediction's
  // det S exceeds 1000 and the track is killed (and respawned) every third frame.
  const auto reference = run(true);
  CHECK(reference.second >= 1);
  CHECK(reference.first->find(1) == nullptr);
}

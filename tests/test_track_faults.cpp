// Tracker fault rules (docs/design/track.md, "Faults"): time gaps of 2, 11 and 50 frames,
// the coasting budget across a gap, backward and repeated timestamps, a clock that jumps
// back, frames without detections, NaN/Inf measurements, reset(), screen_time().  Three
// simulated targets at 10 Hz (test_track_support.hpp), measurement index = target index.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "otl/test/alloc_counter.hpp"
#include "test_track_support.hpp"

using namespace otl::track;
using namespace otl::track::test;
using otl::Status;
using otl::Vec2f;

namespace {

constexpr double kDt = 0.1;
constexpr int kFrames = 100;
/// Measurement noise, a third of the tracker's sigma_z (0.15 m): every frame's measurement
/// gates, so the fault rules alone decide the ids (the tracker's own association at full
/// noise is the scenario tests' subject).
constexpr float kNoiseM = 0.05F;

/// Per frame index: the noisy measurements of three targets (a 6 m/s car, a 4 m/s turning
/// car, a 1.4 m/s pedestrian; at least 9 m apart), index = target.
std::vector<std::vector<Measurement>> drive(std::uint64_t seed = 3) {
  const auto constant = [](double v) { return [v](double) { return v; }; };
  const std::vector<TargetTruth> truths = {
      integrate_target(0, kFrames, kDt, Vec2f(-20.0F, -20.0F), constant(6.0), constant(0.0)),
      integrate_target(0, kFrames, kDt, Vec2f(5.0F, -12.0F), constant(4.0), [](double t) { return 0.2 * t; }),
      integrate_target(0, kFrames, kDt, Vec2f(15.0F, 15.0F), constant(1.4), constant(-1.5)),
  };
  otl::Pcg32 rng(seed, 5);
  std::vector<std::vector<Measurement>> frames(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    for (std::size_t i = 0; i < truths.size(); ++i) {
      const Vec2f p = truths[i].at(f);
      frames[static_cast<std::size_t>(f)].push_back(
          measurement(p.x() + kNoiseM * static_cast<float>(rng.normal()), p.y() + kNoiseM * static_cast<float>(rng.normal()),
                      static_cast<std::uint32_t>(i)));
    }
  }
  return frames;
}

const std::vector<std::vector<Measurement>>& the_drive() {
  static const auto frames = drive();
  return frames;
}

/// One delivered frame: its timestamp, frame index (the measurements of that frame) and
/// whether its measurements are withheld (an empty frame).
struct Delivery {
  double t_s = 0.0;
  int frame = 0;
  bool empty = false;
};

/// Frames [0, kFrames) at f * kDt, without those in [gap_begin, gap_end).
std::vector<Delivery> regular(int gap_begin = kFrames, int gap_end = kFrames) {
  std::vector<Delivery> out;
  for (int f = 0; f < kFrames; ++f) {
    if (f < gap_begin || f >= gap_end) out.push_back(Delivery{f * kDt, f, false});
  }
  return out;
}

struct Run {
  std::vector<Status> status;         ///< per delivery
  std::vector<FrameReport> reports;   ///< per delivery
  std::vector<std::size_t> live_before;  ///< live tracks before each delivery
  /// target -> frame -> id of the confirmed track that took its measurement in that frame
  /// (the tracker's occasional miss spawns an Init track that dies again: not counted)
  std::map<std::uint32_t, std::map<int, std::uint32_t>> ids;
};

Run run(TrackerHarness& h, const std::vector<Delivery>& deliveries,
        const std::vector<std::vector<Measurement>>& frames = the_drive()) {
  Run r;
  for (const Delivery& d : deliveries) {
    static const std::vector<Measurement> kNone;
    const std::vector<Measurement>& m = d.empty ? kNone : frames[static_cast<std::size_t>(d.frame)];
    r.live_before.push_back(h.tracker.live_tracks());
    r.status.push_back(h.step(d.t_s, static_cast<std::uint32_t>(d.frame), m));
    r.reports.push_back(h.report);
    if ((h.report.faults & (kFaultTimeNotIncreasing | kFaultNonFiniteTime)) != 0U) continue;  // refused
    for (const Track* t : h.alive()) {
      if (t->stage < h.tracker.config().stable_stage) continue;
      if (t->history.size() == 0 || t->history.back().frame != static_cast<std::uint32_t>(d.frame)) continue;
      r.ids[t->history.back().measurement_index][d.frame] = t->id;
    }
  }
  return r;
}

/// The confirmed tracks' ids that took target i's measurements in frames [first, last].
std::set<std::uint32_t> ids_of(const Run& r, std::uint32_t target, int first, int last) {
  std::set<std::uint32_t> out;
  const auto it = r.ids.find(target);
  if (it == r.ids.end()) return out;
  for (const auto& kv : it->second) {
    if (kv.first >= first && kv.first <= last) out.insert(kv.second);
  }
  return out;
}

/// Frames in [first, last] where a confirmed track took target i's measurement.
int associated_frames(const Run& r, std::uint32_t target, int first, int last) {
  int n = 0;
  const auto it = r.ids.find(target);
  if (it == r.ids.end()) return 0;
  for (const auto& kv : it->second) n += kv.first >= first && kv.first <= last ? 1 : 0;
  return n;
}

std::size_t delivery_of(const std::vector<Delivery>& d, int frame) {
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i].frame == frame) return i;
  }
  FAIL("frame " << frame << " not delivered");
  return 0;
}

/// Every track of a and b equal: id, stage, lifetime, misses, state, covariance, modes.
bool same_tracks(const TrackerHarness& a, const TrackerHarness& b) {
  const auto ta = a.alive();
  const auto tb = b.alive();
  if (ta.size() != tb.size()) return false;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    const Track& x = *ta[i];
    const Track& y = *tb[i];
    if (x.id != y.id || x.stage != y.stage || x.lifetime != y.lifetime || x.misses != y.misses || x.x != y.x ||
        x.p != y.p) {
      return false;
    }
    for (int j = 0; j < kModelCount; ++j) {
      if (x.models[j].x != y.models[j].x || x.models[j].p != y.models[j].p ||
          x.mode_probability[j] != y.mode_probability[j]) {
        return false;
      }
    }
  }
  return true;
}

void check_one_id_each(const Run& r, int first, int last) {
  for (std::uint32_t target = 0; target < 3; ++target) {
    INFO("target " << target << " frames " << first << ".." << last);
    CHECK(ids_of(r, target, first, last).size() == 1);
  }
}

}  // namespace

TEST_CASE("gap of 2 frames below max_dt_s: one 0.3 s step, every target keeps its id", "[track][faults]") {
  TrackerHarness h;
  const std::vector<Delivery> d = regular(40, 42);
  const Run r = run(h, d);
  const FrameReport& after = r.reports[delivery_of(d, 42)];
  CHECK(r.status[delivery_of(d, 42)] == Status::ok);
  CHECK(after.faults == 0U);
  CHECK(after.dt_s == Approx(0.3));
  CHECK(after.frames_missed == 0U);
  for (const Status s : r.status) CHECK(s == Status::ok);
  check_one_id_each(r, 0, kFrames - 1);
}

TEST_CASE("gap of 2 frames above max_dt_s: confirmed tracks coast across, as if the frames came empty",
          "[track][faults]") {
  TrackerConfig c;
  c.max_dt_s = 0.25F;
  // A clutter measurement in frame 39 starts an Init track that the gap closes.
  std::vector<std::vector<Measurement>> frames = the_drive();
  frames[39].push_back(measurement(-40.0F, -40.0F, 7));
  TrackerHarness gap(c);
  const std::vector<Delivery> d = regular(40, 42);
  const Run r = run(gap, d, frames);
  const std::size_t at = delivery_of(d, 42);
  CHECK(r.status[at] == Status::ok);  // flagged, not an error
  CHECK(r.reports[at].faults == kFaultTimeGap);
  CHECK(r.reports[at].frames_missed == 2U);
  CHECK(r.reports[at].tracks_bridged == 3U);
  CHECK(r.reports[at].tracks_gap_closed == 1U);
  CHECK(r.reports[at].dt_s == Approx(0.3));
  CHECK(gap.tracker.frame_interval_s() == Approx(kDt));
  check_one_id_each(r, 0, kFrames - 1);

  SECTION("oracle: the same frames with 40 and 41 delivered empty give identical tracks") {
    std::vector<Delivery> bridged = regular(40, 42);
    bridged.resize(delivery_of(bridged, 42) + 1);
    std::vector<Delivery> empty = regular();
    empty[40].empty = true;
    empty[41].empty = true;
    empty.resize(43);
    TrackerHarness a(c);
    TrackerHarness b(c);
    run(a, bridged, frames);
    run(b, empty, frames);
    CHECK(a.tracker.live_tracks() == 3);
    CHECK(same_tracks(a, b));
  }
}

TEST_CASE("gap: a confirmed track coasts across at most lost_stage - stage - 1 missed frames",
          "[track][faults]") {
  TrackerConfig c;
  c.max_dt_s = 0.25F;
  for (const int missed : {5, 6}) {
    INFO("missed " << missed);
    TrackerHarness h(c);
    const std::vector<Delivery> d = regular(40, 40 + missed);
    const Run r = run(h, d);
    const FrameReport& rep = r.reports[delivery_of(d, 40 + missed)];
    CHECK(rep.frames_missed == static_cast<std::uint32_t>(missed));
    if (missed == 5) {  // stage 4 + 5 = 9 < lost_stage 10: coasts, re-detected, Stable again
      CHECK(rep.tracks_bridged == 3U);
      CHECK(rep.tracks_gap_closed == 0U);
      check_one_id_each(r, 0, kFrames - 1);
    } else {  // 4 + 6 = 10: would come out Lost, which dies on any next frame: closed now
      CHECK(rep.tracks_bridged == 0U);
      CHECK(rep.tracks_gap_closed == 3U);
      CHECK(rep.tracks_spawned == 3U);
      for (std::uint32_t target = 0; target < 3; ++target) {
        CHECK(ids_of(r, target, 0, 39).size() == 1);
        CHECK(ids_of(r, target, 40 + missed, kFrames - 1).size() == 1);
        CHECK(ids_of(r, target, 0, 39) != ids_of(r, target, 40 + missed, kFrames - 1));
      }
    }
  }
}

TEST_CASE("gaps of 11 and 50 frames: every track past its budget closes, new tracks start on the next frame",
          "[track][faults]") {
  for (const int missed : {11, 50}) {
    INFO("gap of " << missed << " frames");
    TrackerHarness h;
    const int after = 40 + missed;
    const std::vector<Delivery> d = regular(40, after);
    const Run r = run(h, d);
    const std::size_t at = delivery_of(d, after);
    const FrameReport& rep = r.reports[at];
    CHECK(r.status[at] == Status::ok);
    CHECK(rep.faults == kFaultTimeGap);
    CHECK(rep.dt_s == Approx((missed + 1) * kDt));
    CHECK(rep.frames_missed == static_cast<std::uint32_t>(missed));
    CHECK(rep.tracks_gap_closed == r.live_before[at]);
    CHECK(rep.tracks_gap_closed == 3U);
    CHECK(rep.tracks_bridged == 0U);
    CHECK(rep.tracks_spawned == 3U);  // the frame after the gap starts the new tracks
    CHECK(rep.live_tracks == 3U);
    for (std::size_t i = at + 1; i < d.size(); ++i) {
      CHECK(r.status[i] == Status::ok);
      CHECK(r.reports[i].faults == 0U);
    }
    CHECK(h.tracker.frame_interval_s() == Approx(kDt));  // the gap is not a frame interval
    check_one_id_each(r, 0, 39);
    check_one_id_each(r, after, kFrames - 1);
    for (std::uint32_t target = 0; target < 3; ++target) {
      CHECK(associated_frames(r, target, after + 3, after + 3) == 1);  // confirmed 3 frames after the gap
      CHECK(ids_of(r, target, 0, 39) != ids_of(r, target, after, kFrames - 1));
    }
  }
}

TEST_CASE("gap: the second frame after init (no frame interval yet) closes the Init tracks", "[track][faults]") {
  TrackerHarness h;
  h.step(0.0, 0, the_drive()[0]);
  CHECK(h.tracker.frame_interval_s() == 0.0);
  CHECK(h.step(5.0, 1, the_drive()[1]) == Status::ok);
  CHECK(h.report.faults == kFaultTimeGap);
  CHECK(h.report.frames_missed == 1U);
  CHECK(h.report.tracks_gap_closed == 3U);
  CHECK(h.report.tracks_spawned == 3U);
  CHECK(h.tracker.frame_interval_s() == 0.0);
}

TEST_CASE("gap: an enormous gap saturates frames_missed and closes every track at once", "[track][faults]") {
  TrackerHarness h;
  run(h, regular(20, kFrames));
  CHECK(h.step(1e12, 20, the_drive()[20]) == Status::ok);
  CHECK(h.report.frames_missed == 0xFFFFFFFFU);
  CHECK(h.report.tracks_gap_closed == 3U);
  CHECK(h.report.tracks_spawned == 3U);
}

TEST_CASE("backward timestamp: a stale frame is refused alone, the next frame continues", "[track][faults]") {
  TrackerHarness h;
  std::vector<Delivery> d = regular();
  d.insert(d.begin() + 30, Delivery{1.5, 15, false});  // a stale copy of frame 15
  const Run r = run(h, d);
  CHECK(r.status[30] == Status::time_not_increasing);
  CHECK(r.reports[30].faults == kFaultTimeNotIncreasing);
  CHECK(r.reports[30].live_tracks == 3U);
  CHECK(r.status[31] == Status::ok);
  CHECK(r.reports[31].faults == 0U);
  CHECK(r.reports[31].dt_s == Approx(kDt));
  check_one_id_each(r, 0, kFrames - 1);
  TrackerHarness clean;
  run(clean, regular());
  CHECK(same_tracks(h, clean));  // the refused frame changed nothing
}

TEST_CASE("backward clock jump: one frame refused, the clock re-anchors on the next", "[track][faults]") {
  SECTION("the clock restarts at 0 at frame 30") {
    TrackerHarness h;
    std::vector<Delivery> d = regular();
    for (Delivery& x : d) x.t_s = x.frame < 30 ? 100.0 + x.frame * kDt : (x.frame - 30) * kDt;
    const Run r = run(h, d);
    CHECK(r.status[30] == Status::time_not_increasing);
    CHECK(r.reports[30].faults == kFaultTimeNotIncreasing);
    CHECK(r.status[31] == Status::ok);
    CHECK(r.reports[31].faults == kFaultClockBack);
    CHECK(r.reports[31].dt_s == Approx(2 * kDt));  // refused frame taken as one interval on
    for (std::size_t i = 32; i < d.size(); ++i) {
      CHECK(r.status[i] == Status::ok);
      CHECK(r.reports[i].faults == 0U);
    }
    check_one_id_each(r, 0, kFrames - 1);  // frame 30 was a miss, nothing more
  }
  SECTION("two frames further back in a row: both refused, then re-anchored") {
    TrackerHarness h;
    h.step(10.0, 0, the_drive()[0]);
    h.step(10.1, 1, the_drive()[1]);
    CHECK(h.step(5.0, 2, the_drive()[2]) == Status::time_not_increasing);
    CHECK(h.step(4.0, 3, the_drive()[3]) == Status::time_not_increasing);
    CHECK(h.step(4.0, 3, the_drive()[3]) == Status::time_not_increasing);  // repeated: still refused
    CHECK(h.step(4.1, 4, the_drive()[4]) == Status::ok);
    CHECK(h.report.faults == kFaultClockBack);
    CHECK(h.report.dt_s == Approx(0.2));
    CHECK(h.step(4.2, 5, the_drive()[5]) == Status::ok);
    CHECK(h.report.faults == 0U);
  }
  SECTION("a jump back followed by a long pause is a gap too") {
    TrackerHarness h;
    run(h, regular(30, kFrames));  // last processed at 2.9 s
    CHECK(h.step(0.0, 30, the_drive()[30]) == Status::time_not_increasing);
    CHECK(h.step(2.0, 31, the_drive()[31]) == Status::ok);
    CHECK(h.report.faults == (kFaultClockBack | kFaultTimeGap));
    CHECK(h.report.dt_s == Approx(2.1));
    CHECK(h.report.frames_missed == 20U);  // (0.1 + 2.0) / 0.1 - 1
    CHECK(h.report.tracks_gap_closed == 3U);
  }
}

TEST_CASE("duplicated frames are refused and change nothing", "[track][faults]") {
  TrackerHarness twice;
  std::vector<Delivery> d;
  for (const Delivery& x : regular()) {
    d.push_back(x);
    d.push_back(x);
  }
  const Run r = run(twice, d);
  for (std::size_t i = 0; i < d.size(); ++i) {
    CHECK(r.status[i] == (i % 2 == 0 ? Status::ok : Status::time_not_increasing));
    if (i % 2 == 1) CHECK(r.reports[i].faults == kFaultTimeNotIncreasing);
    if (i % 2 == 0 && i > 0) CHECK(r.reports[i].faults == 0U);
  }
  TrackerHarness once;
  run(once, regular());
  CHECK(same_tracks(twice, once));
  CHECK(twice.tracker.live_tracks() == 3);
}

TEST_CASE("frames without detections: tracks coast and come back under their id", "[track][faults]") {
  TrackerHarness h;
  std::vector<Delivery> d = regular();
  for (int f = 40; f < 45; ++f) d[static_cast<std::size_t>(f)].empty = true;
  const Run r = run(h, d);
  for (int f = 40; f < 45; ++f) {
    CHECK(r.status[static_cast<std::size_t>(f)] == Status::ok);
    CHECK(r.reports[static_cast<std::size_t>(f)].faults == 0U);
    CHECK(r.reports[static_cast<std::size_t>(f)].live_tracks == 3U);
  }
  check_one_id_each(r, 0, kFrames - 1);
  SECTION("an empty first frame is a first frame like any other") {
    TrackerHarness e;
    CHECK(e.step(0.0, 0, {}) == Status::ok);
    CHECK(e.step(0.1, 1, the_drive()[1]) == Status::ok);
    CHECK(e.report.tracks_spawned == 3U);
  }
}

TEST_CASE("a NaN or infinite measurement is dropped alone, the rest of the frame is processed", "[track][faults]") {
  std::vector<std::vector<Measurement>> frames = the_drive();
  frames[30][0].x_m = std::nanf("");
  frames[30][1].box.yaw_rad = INFINITY;  // the box is output: not finite is not usable either
  TrackerHarness h;
  const Run r = run(h, regular(), frames);
  const FrameReport& rep = r.reports[30];
  CHECK(r.status[30] == Status::non_finite_input);
  CHECK(rep.faults == kFaultNonFiniteMeasurement);
  CHECK(rep.measurements_non_finite == 2U);
  CHECK(rep.measurements_used == 1U);
  CHECK(rep.live_tracks == 3U);
  CHECK(rep.tracks_spawned == 0U);
  CHECK(associated_frames(r, 2, 30, 30) == 1);  // the finite one updated its track
  CHECK(associated_frames(r, 0, 30, 30) == 0);
  CHECK(associated_frames(r, 1, 30, 30) == 0);
  CHECK(r.status[31] == Status::ok);
  check_one_id_each(r, 0, kFrames - 1);  // the two coasted one frame
  for (const Track* t : h.alive()) {
    CHECK(all_finite(t->x));
    CHECK(std::isfinite(t->output_yaw_rad));
  }
}

TEST_CASE("reset() forgets tracks and the clock, ids keep counting", "[track][faults]") {
  TrackerHarness h;
  run(h, regular(30, kFrames));
  CHECK(h.step(1.0, 30, the_drive()[30]) == Status::time_not_increasing);  // remembered
  const std::uint32_t next = h.tracker.next_id();
  h.tracker.reset();
  CHECK(h.tracker.live_tracks() == 0);
  CHECK(h.tracker.frame_interval_s() == 0.0);
  CHECK(h.tracker.next_id() == next);
  // The next frame is a first frame, whatever its time: no dt, no fault.
  CHECK(h.step(0.5, 31, the_drive()[31]) == Status::ok);
  CHECK(h.report.faults == 0U);
  CHECK(h.report.dt_s == 0.0);
  CHECK(h.report.tracks_spawned == 3U);
  CHECK(h.alive().front()->id == next);
  CHECK(h.step(0.4, 32, the_drive()[32]) == Status::time_not_increasing);  // the new clock's rules
}

TEST_CASE("screen_time refuses exactly what step refuses and changes nothing otherwise", "[track][faults]") {
  TrackerHarness screened;
  TrackerHarness plain;
  std::vector<Delivery> d = regular();
  for (Delivery& x : d) x.t_s = x.frame < 30 ? 100.0 + x.frame * kDt : (x.frame - 30) * kDt;
  d.insert(d.begin() + 50, d[49]);  // and a duplicate
  FrameReport report;
  for (const Delivery& x : d) {
    const Status screen = screened.tracker.screen_time(x.t_s, nullptr, report);
    const Status s = screened.step(x.t_s, static_cast<std::uint32_t>(x.frame), the_drive()[static_cast<std::size_t>(x.frame)]);
    const Status p = plain.step(x.t_s, static_cast<std::uint32_t>(x.frame), the_drive()[static_cast<std::size_t>(x.frame)]);
    CHECK(s == p);
    CHECK((screen == Status::ok) == (p == Status::ok));
    if (screen != Status::ok) CHECK(report.faults == plain.report.faults);
  }
  CHECK(same_tracks(screened, plain));
  Tracker uninitialised;
  CHECK(uninitialised.screen_time(0.0, nullptr, report) == Status::not_initialized);
}

TEST_CASE("the fault paths allocate nothing", "[track][faults][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  TrackerConfig c;
  c.max_dt_s = 0.25F;
  TrackerHarness h(c);
  std::vector<Delivery> d;
  for (const Delivery& x : regular(40, 42)) {
    if (x.frame < 60 || x.frame >= 80) d.push_back(x);  // 40-41: bridged gap, 60-79: closing gap
  }
  d.insert(d.begin() + 20, d[19]);                    // a duplicate
  d.insert(d.begin() + 30, Delivery{0.5, 5, false});  // a stale frame
  std::vector<FrameInput> inputs;
  for (const Delivery& x : d) {
    FrameInput in;
    in.timestamp_s = x.t_s;
    in.frame = static_cast<std::uint32_t>(x.frame);
    const auto& m = the_drive()[static_cast<std::size_t>(x.frame)];
    in.measurements = otl::Span<const Measurement>(m.data(), m.size());
    inputs.push_back(in);
  }
  FrameReport report;
  std::uint32_t faults = 0;
  std::size_t allocations = 0;
  {
    otl::test::AllocRegion region;
    for (const FrameInput& in : inputs) {
      h.tracker.step(in, report);
      faults |= report.faults;
    }
    allocations = region.allocations();
  }
  CHECK(allocations == 0);
  CHECK(faults == (kFaultTimeGap | kFaultTimeNotIncreasing));
}

// Bit-identical tracks (issue 21 item 4): a CRC of every live track's whole state, the step
// reports and the output set after every frame of fixed scenarios (tests/bench/
// track_scenario.hpp: the bench's lanes and a mixed drive), against the values of the
// tracker before its speed work (main at 396020e), per architecture (see Expected).  A
// change of any bit of any track changes the digest: a speed change must leave these numbers alone; a change of behaviour
// moves them and says why next to the new value.
#include <catch2/catch.hpp>

#include <cstdio>
#include <vector>

#include "bench/track_scenario.hpp"
#include "otl/core/static_vector.hpp"
#include "test_track_support.hpp"

using namespace otl::track;
using namespace otl::track::scenario;

namespace {

void add_outputs(Digest& d, const Tracker& tracker) {
  otl::StaticVector<TrackOutput, kMaxTracks> out;
  REQUIRE(tracker.collect_output(out) == otl::Status::ok);
  for (const TrackOutput& o : out) {
    d.add(o.id);
    d.add(static_cast<std::uint8_t>(o.phase));
    d.add_matrix(o.position);
    d.add(o.z_m);
    d.add_matrix(o.size_m);
    d.add(o.yaw_rad);
    d.add(o.speed_mps);
    d.add(o.yaw_rate_radps);
    d.add(static_cast<std::uint8_t>(o.is_static));
    d.add(o.label);
    d.add(o.label_score);
    d.add(static_cast<std::uint8_t>(o.model));
  }
}

/// Steps a fresh tracker through frames and digests its state after every frame.
std::uint32_t digest_run(const TrackerConfig& config, const std::vector<ScenarioFrame>& frames) {
  test::TrackerHarness h(config);
  REQUIRE(h.status == otl::Status::ok);
  Digest d;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameInput in = frames[f].input(static_cast<std::uint32_t>(f));
    h.tracker.step(in, h.report);
    add_report(d, h.report);
    add_tracker(d, h.tracker);
    add_outputs(d, h.tracker);
  }
  return d.value();
}

TrackerConfig lanes_config() {
  TrackerConfig c;
  c.max_tracks = kLaneTargets;
  return c;
}

/// Every reference behaviour switched the other way, textbook PDA over all gated.
TrackerConfig flipped_config() {
  TrackerConfig c;
  c.association = Association::all_gated;
  c.reference_process_noise = true;
  c.reference_missed_covariance = true;
  c.reference_pda_likelihood = false;
  c.reference_mode_update = true;
  c.reference_second_init_covariance = true;
  c.max_gated_per_track = 3;
  c.output_min_stage = 2;
  c.max_dt_s = 0.25F;  // the 0.4 s hole is a gap: confirmed tracks bridge it
  return c;
}

/// The digests before the speed work, per architecture: the tracks are not bit-identical
/// between x86-64 and aarch64 (main at 396020e gives these same two sets; the tracker calls
/// libm's sin, cos, atan2 and exp, whose last bits may differ between the two glibc builds),
/// each is stable.  Elsewhere (armhf, ...) no value is recorded:
/// the run is checked against a second run instead.
struct Expected {
  std::uint32_t x86_64;
  std::uint32_t aarch64;
};

void check_digest(const char* name, const TrackerConfig& config, const std::vector<ScenarioFrame>& frames,
                  Expected expected) {
  const std::uint32_t digest = digest_run(config, frames);
  char text[64];
  std::snprintf(text, sizeof text, "%s: digest 0x%08x", name, digest);
  INFO(text);
#if defined(__x86_64__)
  CHECK(digest == expected.x86_64);
#elif defined(__aarch64__)
  CHECK(digest == expected.aarch64);
#else
  (void)expected;
  WARN("no recorded digest for this architecture: checking a second run only");
  CHECK(digest == digest_run(config, frames));
#endif
}

}  // namespace

TEST_CASE("tracker digest: the bench's 64 lanes x 200 measurements, 60 frames", "[track][digest]") {
  const std::vector<ScenarioFrame> frames = lane_frames(60);
  check_digest("nearest", lanes_config(), frames, {0x96b99d08U, 0x087c2bb0U});
  TrackerConfig all = lanes_config();
  all.association = Association::all_gated;
  check_digest("all_gated", all, frames, {0xfdd98781U, 0x7b7f6215U});
  check_digest("default caps", TrackerConfig{}, frames, {0x8c3e96f3U, 0x867ccc15U});
}

TEST_CASE("tracker digest: mixed drive with ego pose, clock faults, gap, misses and clutter", "[track][digest]") {
  const std::vector<ScenarioFrame> frames = mixed_frames();
  check_digest("default", TrackerConfig{}, frames, {0xb01375e3U, 0x8f8d8038U});
  check_digest("flipped", flipped_config(), frames, {0xcda65927U, 0x12422f10U});
}

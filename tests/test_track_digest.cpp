// Bit-identical tracks (issue 21 item 4): a CRC of every live track's whole state, the step
// reports and the output set after every frame of fixed scenarios (tests/bench/
// track_scenario.hpp: the bench's lanes and a mixed drive), against the values of the
// tracker before its speed work (main at 396020e).  A change of any bit of any track
// changes the digest: a speed change must leave these numbers alone; a change of behaviour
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

void check_digest(const char* name, std::uint32_t digest, std::uint32_t expected) {
  char text[64];
  std::snprintf(text, sizeof text, "%s: digest 0x%08x", name, digest);
  INFO(text);
  CHECK(digest == expected);
}

}  // namespace

TEST_CASE("tracker digest: the bench's 64 lanes x 200 measurements, 60 frames", "[track][digest]") {
  const std::vector<ScenarioFrame> frames = lane_frames(60);
  check_digest("nearest", digest_run(lanes_config(), frames), 0x96b99d08U);
  TrackerConfig all = lanes_config();
  all.association = Association::all_gated;
  check_digest("all_gated", digest_run(all, frames), 0xfdd98781U);
  check_digest("default caps", digest_run(TrackerConfig{}, frames), 0x8c3e96f3U);
}

TEST_CASE("tracker digest: mixed drive with ego pose, clock faults, gap, misses and clutter", "[track][digest]") {
  const std::vector<ScenarioFrame> frames = mixed_frames();
  check_digest("default", digest_run(TrackerConfig{}, frames), 0xb01375e3U);
  check_digest("flipped", digest_run(flipped_config(), frames), 0xcda65927U);
}

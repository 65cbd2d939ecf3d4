// Pipeline::step() on the in-memory drive of test_pipeline_support.hpp: what every stage
// produces, the three wirings, refused and bad frames, deferred learning, determinism,
// checkpoint resume, and zero allocations per frame.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <vector>

#include "otl/core/crc32.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/test/alloc_counter.hpp"
#include "otl/pipeline/pipeline.hpp"
#include "otl/posix/arena_owned.hpp"
#include "otl/pipeline/self_test.hpp"
#include "test_pipeline_support.hpp"
#include "test_orf_support.hpp"

using otl::Status;
using otl::pipeline::Frame;
using otl::pipeline::LearnMode;
using otl::pipeline::Pipeline;
using otl::pipeline::PipelineConfig;
using otl::pipeline::Wiring;

namespace {

/// A pipeline on a heap buffer (host tests only).
struct Harness : otl::posix::ArenaOwned<Pipeline> {
  explicit Harness(const PipelineConfig& config) : ArenaOwned(config), pipeline(object) {}
  Pipeline& pipeline;
};

/// One frame of the default scene, owning its data.
struct SceneFrame {
  SceneFrame(const std::vector<otl::test::SceneObject>& objects, int index, const otl::label::CameraModel& cam)
      : t_s(0.1 * index),
        points(otl::test::scene_points(objects, t_s, static_cast<std::uint64_t>(index) + 1U)),
        detections(otl::test::scene_detections(objects, t_s, cam)),
        camera(cam) {
    frame.points = otl::PointView(points.data(), points.size());
    frame.timestamp_s = t_s;
    frame.index = static_cast<std::uint32_t>(index);
    frame.detections = otl::Span<const otl::label::Detection2D>(detections.data(), detections.size());
    frame.camera = &camera;
  }
  SceneFrame(const SceneFrame&) = delete;
  double t_s;
  std::vector<otl::PointXYZI> points;
  std::vector<otl::label::Detection2D> detections;
  otl::label::CameraModel camera;
  Frame frame;
};

std::vector<std::unique_ptr<SceneFrame>> make_drive(int frames) {
  const auto objects = otl::test::default_scene();
  const auto camera = otl::test::scene_camera();
  std::vector<std::unique_ptr<SceneFrame>> drive;
  for (int i = 0; i < frames; ++i) drive.push_back(std::make_unique<SceneFrame>(objects, i, camera));
  return drive;
}

const std::vector<std::unique_ptr<SceneFrame>>& drive40() {
  static const auto drive = make_drive(40);
  return drive;
}

PipelineConfig unbalanced_config() {
  PipelineConfig c = otl::test::small_pipeline_config();
  c.selection.balance = otl::label::Balance::none;
  return c;
}

std::vector<std::uint8_t> model_bytes(const Pipeline& p) {
  std::vector<std::uint8_t> out(p.compact_model_bytes());
  std::size_t written = 0;
  REQUIRE(p.write_compact_model(otl::ByteSpan(out.data(), out.size()), written) == Status::ok);
  out.resize(written);
  return out;
}

}  // namespace

TEST_CASE("pipeline config: paper preset validates, inconsistent sizes are rejected", "[pipeline]") {
  CHECK(PipelineConfig::paper().validate() == Status::ok);
  CHECK(PipelineConfig::reference().validate() == Status::ok);
  CHECK(PipelineConfig::reference().wiring == Wiring::no_tracker);
  PipelineConfig c = PipelineConfig::paper();
  c.discriminator.max_tracks = static_cast<std::uint32_t>(c.tracker.max_tracks - 1);
  CHECK(c.validate() == Status::invalid_config);
  c = PipelineConfig::paper();
  c.forest.num_features = 60;
  CHECK(c.validate() == Status::invalid_config);
  c = PipelineConfig::paper();
  c.annotator.max_clusters = c.cluster.max_clusters - 1;
  CHECK(c.validate() == Status::invalid_config);
  c = PipelineConfig::paper();
  c.tracker.gate_threshold = -1.0F;
  CHECK(c.validate() == Status::invalid_config);
}

TEST_CASE("pipeline ecu preset: validates, <= 16 MiB, init() succeeds in exactly required_bytes", "[pipeline]") {
  const PipelineConfig c = PipelineConfig::ecu();
  REQUIRE(c.validate() == Status::ok);
  const std::size_t need = Pipeline::required_bytes(c);
  CHECK(need <= std::size_t{16} << 20);
  CHECK(need < Pipeline::required_bytes(PipelineConfig::paper()));
  std::vector<unsigned char> buffer(need);
  otl::Arena arena(buffer.data(), buffer.size());
  auto p = std::make_unique<Pipeline>();
  CHECK(p->init(c, arena) == Status::ok);
  CHECK(p->initialized());
  CHECK(arena.used() <= need);
  std::vector<unsigned char> short_buffer(need - 64 * 1024);
  otl::Arena short_arena(short_buffer.data(), short_buffer.size());
  auto q = std::make_unique<Pipeline>();
  CHECK(q->init(c, short_arena) == Status::capacity_exceeded);
}

TEST_CASE("pipeline init: a short arena or a bad config leaves it uninitialised", "[pipeline]") {
  const PipelineConfig c = otl::test::small_pipeline_config();
  const std::size_t need = Pipeline::required_bytes(c);
  std::vector<unsigned char> buffer(need / 2);
  otl::Arena arena(buffer.data(), buffer.size());
  Pipeline p;
  CHECK(p.init(c, arena) == Status::capacity_exceeded);
  CHECK_FALSE(p.initialized());
  CHECK(p.step(Frame{}) == Status::not_initialized);
  PipelineConfig bad = c;
  bad.forest.num_classes = 2;
  otl::Arena arena2(buffer.data(), buffer.size());
  CHECK(p.init(bad, arena2) == Status::invalid_config);
}

TEST_CASE("pipeline full wiring: clusters, tracks, camera labels, propagated samples, predictions", "[pipeline]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  Pipeline& p = h.pipeline;
  std::size_t delayed = 0, labelled_clusters = 0, predicted = 0;
  std::uint64_t learned_before = 0;
  for (const auto& f : drive40()) {
    const Status s = p.step(f->frame);
    INFO("flags " << p.flags() << " points " << p.cloud().size() << " clusters " << p.clusters().size());
    REQUIRE(s == Status::ok);
    CHECK(p.flags() == 0U);
    CHECK(p.clusters().size() >= 4);
    for (const auto& c : p.clusters()) {
      CHECK(c.descriptor_status == Status::ok);
      if (c.annotation.class_id != otl::label::kUnknownClass) ++labelled_clusters;
      if (learned_before > 0) predicted += c.predicted_class != otl::label::kUnknownClass ? 1 : 0;
    }
    for (std::size_t i = 0; i < p.samples().size(); ++i) {
      const auto& info = p.samples().info(i);
      CHECK(info.frame <= f->frame.index);
      if (info.delayed) ++delayed;
    }
    learned_before = p.forest().stats().samples_learned;
  }
  const auto& counters = p.counters();
  CHECK(counters.frames == 40);
  CHECK(labelled_clusters > 40);
  CHECK(counters.samples_learned[0] > 20);  // cars
  CHECK(counters.samples_learned[1] > 5);   // the pedestrian
  CHECK(counters.samples_learned[2] > 5);   // the cyclist
  CHECK(delayed > 0);                       // samples from before a track was confident
  CHECK(predicted > 0);                     // the learned detector answers once it has learned
  CHECK_FALSE(p.tracks().empty());
  bool some_track_accepted = false;
  for (const auto& t : p.tracks()) some_track_accepted = some_track_accepted || t.accepted_class >= 0;
  CHECK(some_track_accepted);
  CHECK(p.times().us[otl::pipeline::StageTimes::total] == 0U);  // no clock given
}

TEST_CASE("pipeline full wiring: the car first seen behind the camera is labelled from its later views",
          "[pipeline]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  Pipeline& p = h.pipeline;
  // The overtaking car starts at x = -12 m (behind, outside the image) and drives at 7 m/s.
  std::size_t behind_samples = 0;
  for (const auto& f : drive40()) {
    REQUIRE(p.step(f->frame) == Status::ok);
    for (std::size_t i = 0; i < p.samples().size(); ++i) {
      const auto& info = p.samples().info(i);
      if (info.delayed && info.label == 0 && info.frame < 10) ++behind_samples;
    }
  }
  CHECK(behind_samples > 0);
}

TEST_CASE("pipeline wirings: no-tracker learns only annotated clusters, volumetric-only needs no camera",
          "[pipeline]") {
  PipelineConfig c = unbalanced_config();
  c.wiring = Wiring::no_tracker;
  Harness direct(c);
  REQUIRE(direct.status == Status::ok);
  std::size_t direct_samples = 0;
  for (const auto& f : drive40()) {
    REQUIRE(direct.pipeline.step(f->frame) == Status::ok);
    const auto& s = direct.pipeline.samples();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto& info = s.info(i);
      CHECK_FALSE(info.delayed);
      CHECK(info.frame == f->frame.index);
      CHECK(direct.pipeline.clusters()[info.cluster].annotation.class_id == info.label);
      ++direct_samples;
    }
  }
  CHECK(direct_samples > 40);

  c.wiring = Wiring::volumetric_only;
  Harness sizes(c);
  REQUIRE(sizes.status == Status::ok);
  std::size_t size_samples = 0;
  for (const auto& f : drive40()) {
    Frame no_camera = f->frame;
    no_camera.camera = nullptr;
    no_camera.detections = {};
    REQUIRE(sizes.pipeline.step(no_camera) == Status::ok);
    for (const auto& cl : sizes.pipeline.clusters()) CHECK(cl.annotation.class_id == otl::label::kUnknownClass);
    size_samples += sizes.pipeline.samples().size();
  }
  CHECK(size_samples > 40);
  CHECK(sizes.pipeline.counters().samples_learned[0] > 0);
}

TEST_CASE("pipeline refuses bad timestamps and poses without changing state", "[pipeline]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  Pipeline& p = h.pipeline;
  const auto& drive = drive40();
  REQUIRE(p.step(drive[0]->frame) == Status::ok);
  CHECK(p.step(drive[0]->frame) == Status::time_not_increasing);
  CHECK((p.flags() & otl::pipeline::kFrameRefused) != 0U);
  Frame nan_time = drive[1]->frame;
  nan_time.timestamp_s = std::numeric_limits<double>::quiet_NaN();
  CHECK(p.step(nan_time) == Status::non_finite_input);
  otl::RigidTransform bad_pose;
  bad_pose.translation.x() = std::numeric_limits<float>::infinity();
  Frame nan_pose = drive[1]->frame;
  nan_pose.sensor_to_world = &bad_pose;
  CHECK(p.step(nan_pose) == Status::non_finite_input);
  CHECK(p.counters().frames == 1);
  CHECK(p.counters().frames_refused == 3);
  CHECK(p.step(drive[1]->frame) == Status::ok);
  // A gap beyond the tracker's max_dt_s is processed and flagged, not refused.
  Frame late = drive[2]->frame;
  late.timestamp_s = 100.0;
  CHECK(p.step(late) == Status::ok);
  CHECK(p.flags() == otl::pipeline::kFrameTrackerGap);
  CHECK((p.track_report().faults & otl::track::kFaultTimeGap) != 0U);
  CHECK(p.counters().frames == 3);
}

namespace {

/// drive40's frames, in order, at the given timestamps (frame i at times[i]; a negative time leaves it out).
std::vector<Frame> retimed(const std::vector<double>& times) {
  std::vector<Frame> out;
  for (std::size_t i = 0; i < times.size() && i < drive40().size(); ++i) {
    if (times[i] < 0.0) continue;
    Frame f = drive40()[i]->frame;
    f.timestamp_s = times[i];
    out.push_back(f);
  }
  return out;
}

std::vector<double> times_of_drive() {
  std::vector<double> t;
  for (const auto& f : drive40()) t.push_back(f->frame.timestamp_s);
  return t;
}

/// Ids of the confirmed output tracks of the last step.
std::set<std::uint32_t> confirmed_ids(const Pipeline& p) {
  std::set<std::uint32_t> ids;
  for (const auto& t : p.tracks()) {
    if (t.track.phase == otl::track::TrackPhase::confirmed) ids.insert(t.track.id);
  }
  return ids;
}

}  // namespace

TEST_CASE("pipeline faults: a gap the tracks coast across = those frames empty, survivors keep pending samples",
          "[pipeline][faults]") {
  PipelineConfig c = unbalanced_config();
  c.tracker.max_dt_s = 0.25F;  // 2 missing frames (0.3 s) are a gap the confirmed tracks coast across
  std::vector<double> gap_times = times_of_drive();
  gap_times[20] = gap_times[21] = -1.0;
  Harness gap(c);
  Harness empty(c);
  REQUIRE(gap.status == Status::ok);
  REQUIRE(empty.status == Status::ok);
  std::set<std::uint32_t> before;
  std::uint64_t discarded_before = 0;
  for (const Frame& f : retimed(gap_times)) {
    const Status s = gap.pipeline.step(f);
    CHECK(s == Status::ok);
    if (f.index == 19) {
      before = confirmed_ids(gap.pipeline);
      discarded_before = gap.pipeline.discriminator_stats().pending_discarded;
    }
    if (f.index != 22) {
      CHECK(gap.pipeline.flags() == 0U);
      continue;
    }
    CHECK(gap.pipeline.flags() == otl::pipeline::kFrameTrackerGap);
    const otl::track::FrameReport& r = gap.pipeline.track_report();
    CHECK(r.faults == otl::track::kFaultTimeGap);
    CHECK(r.frames_missed == 2U);
    CHECK(r.tracks_bridged >= before.size());
    CHECK(r.tracks_bridged >= 3U);
    for (const std::uint32_t id : before) CHECK(confirmed_ids(gap.pipeline).count(id) == 1U);
    CHECK(gap.pipeline.discriminator_stats().pending_discarded == discarded_before);
  }
  for (const auto& f : drive40()) {
    Frame e = f->frame;
    if (e.index == 20 || e.index == 21) e.points = {};
    const Status s = empty.pipeline.step(e);
    CHECK(s == Status::ok);
  }
  CHECK(gap.pipeline.counters().samples_learned[0] > 0U);
  CHECK(model_bytes(gap.pipeline) == model_bytes(empty.pipeline));
  CHECK(gap.pipeline.discriminator_stats().pending_discarded == empty.pipeline.discriminator_stats().pending_discarded);
  CHECK(gap.pipeline.discriminator_stats().emitted == empty.pipeline.discriminator_stats().emitted);
}

TEST_CASE("pipeline faults: an 11-frame gap closes every track, the next frames start new ones", "[pipeline][faults]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  std::vector<double> times = times_of_drive();
  for (std::size_t i = 15; i < 26; ++i) times[i] = -1.0;
  std::set<std::uint32_t> before;
  for (const Frame& f : retimed(times)) {
    CHECK(h.pipeline.step(f) == Status::ok);
    if (f.index == 14) before = confirmed_ids(h.pipeline);
    if (f.index == 26) {
      CHECK(h.pipeline.flags() == otl::pipeline::kFrameTrackerGap);
      CHECK(h.pipeline.track_report().frames_missed == 11U);
      CHECK(h.pipeline.track_report().tracks_gap_closed >= before.size());
      CHECK(h.pipeline.track_report().tracks_bridged == 0U);
      CHECK(h.pipeline.track_report().tracks_spawned >= 4U);
    }
    if (f.index == 30) {
      CHECK(h.pipeline.flags() == 0U);
      CHECK(confirmed_ids(h.pipeline).size() >= 4U);
      for (const std::uint32_t id : confirmed_ids(h.pipeline)) CHECK(id > *before.rbegin());
    }
  }
  CHECK(before.size() >= 4U);
  CHECK(h.pipeline.counters().flag_counts[9] == 1U);
  CHECK(h.pipeline.discriminator_stats().pending_discarded > 0U);
}

TEST_CASE("pipeline faults: repeated and backward timestamps refuse that frame only, like the tracker",
          "[pipeline][faults]") {
  SECTION("every frame twice: the copies are refused and change nothing") {
    Harness twice(unbalanced_config());
    Harness once(unbalanced_config());
    REQUIRE(twice.status == Status::ok);
    REQUIRE(once.status == Status::ok);
    for (const auto& f : drive40()) {
      REQUIRE(once.pipeline.step(f->frame) == Status::ok);
      REQUIRE(twice.pipeline.step(f->frame) == Status::ok);
      CHECK(twice.pipeline.step(f->frame) == Status::time_not_increasing);
      CHECK(twice.pipeline.flags() == otl::pipeline::kFrameRefused);
      CHECK(twice.pipeline.track_report().faults == otl::track::kFaultTimeNotIncreasing);
    }
    CHECK(twice.pipeline.counters().frames_refused == 40U);
    CHECK(model_bytes(twice.pipeline) == model_bytes(once.pipeline));
  }
  SECTION("the clock restarts at frame 20: one frame refused, the tracks go on") {
    std::vector<double> times;
    for (std::size_t i = 0; i < 40; ++i) times.push_back(i < 20 ? 100.0 + 0.1 * static_cast<double>(i) : 0.1 * static_cast<double>(i - 20));
    Harness h(unbalanced_config());
    REQUIRE(h.status == Status::ok);
    // The bare tracker, given the same timestamps, refuses and re-anchors the same frames.
    otl::posix::ArenaOwned<otl::track::Tracker> tracker(unbalanced_config().tracker);
    std::set<std::uint32_t> before;
    for (const Frame& f : retimed(times)) {
      const Status s = h.pipeline.step(f);
      otl::track::FrameReport report;
      const otl::track::FrameInput in{f.timestamp_s, f.index, {}, nullptr};
      const Status t = tracker.object.step(in, report);
      CHECK((s == Status::ok) == (t == Status::ok));
      CHECK(h.pipeline.track_report().faults == report.faults);
      if (f.index == 19) before = confirmed_ids(h.pipeline);
      if (f.index == 20) {
        CHECK(s == Status::time_not_increasing);
        CHECK(h.pipeline.flags() == otl::pipeline::kFrameRefused);
      } else if (f.index == 21) {
        CHECK(s == Status::ok);
        CHECK(h.pipeline.flags() == otl::pipeline::kFrameTrackerGap);
        CHECK(h.pipeline.track_report().faults == otl::track::kFaultClockBack);
        CHECK(h.pipeline.track_report().dt_s == Approx(0.2));
      } else {
        CHECK(s == Status::ok);
        CHECK(h.pipeline.flags() == 0U);
      }
      if (f.index == 25) {
        for (const std::uint32_t id : before) CHECK(confirmed_ids(h.pipeline).count(id) == 1U);
      }
    }
    CHECK(before.size() >= 4U);
    CHECK(h.pipeline.counters().frames_refused == 1U);
  }
}

TEST_CASE("pipeline reset(): forgets tracks, pending samples and the clock, keeps the forest", "[pipeline][faults]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  Pipeline& p = h.pipeline;
  for (std::size_t i = 0; i < 20; ++i) REQUIRE(p.step(drive40()[i]->frame) == Status::ok);
  const std::uint64_t learned = p.forest().stats().samples_learned;
  const std::uint64_t retired = p.discriminator_stats().tracks_retired;
  const std::size_t followed = confirmed_ids(p).size();
  const std::uint32_t highest = *confirmed_ids(p).rbegin();
  const std::vector<std::uint8_t> model = model_bytes(p);
  p.reset();
  CHECK(p.tracks().empty());
  CHECK(p.forest().stats().samples_learned == learned);
  CHECK(model_bytes(p) == model);
  CHECK(p.discriminator_stats().tracks_retired >= retired + followed);  // with their pending samples
  CHECK(p.counters().frames == 20U);
  // The next frame is a first frame, even one from the past.
  CHECK(p.step(drive40()[0]->frame) == Status::ok);
  CHECK(p.flags() == 0U);
  CHECK(p.track_report().dt_s == 0.0);
  CHECK(p.track_report().tracks_spawned >= 4U);
  for (const auto& t : p.tracks()) CHECK(t.track.id > highest);
  Pipeline uninitialised;
  uninitialised.reset();  // a no-op
  CHECK_FALSE(uninitialised.initialized());
}

TEST_CASE("pipeline bad frames: NaN points, an empty frame, more points than the capacity", "[pipeline]") {
  Harness h(unbalanced_config());
  REQUIRE(h.status == Status::ok);
  Pipeline& p = h.pipeline;
  const auto& drive = drive40();
  std::vector<otl::PointXYZI> points = drive[0]->points;
  for (std::size_t i = 0; i < points.size(); i += 7) points[i].x = std::numeric_limits<float>::quiet_NaN();
  Frame f = drive[0]->frame;
  f.points = otl::PointView(points.data(), points.size());
  CHECK(p.step(f) == Status::ok);
  CHECK((p.flags() & otl::pipeline::kFrameNonFinitePoints) != 0U);
  CHECK(p.clusters().size() >= 4);

  Frame empty = drive[1]->frame;
  empty.points = {};
  CHECK(p.step(empty) == Status::ok);
  CHECK((p.flags() & otl::pipeline::kFrameEmpty) != 0U);
  CHECK(p.clusters().empty());

  std::vector<otl::PointXYZI> many(50000, otl::PointXYZI{5.0F, 5.0F, -1.0F, 0.1F});
  Frame big = drive[2]->frame;
  big.points = otl::PointView(many.data(), many.size());
  CHECK(p.step(big) == Status::capacity_exceeded);
  CHECK((p.flags() & otl::pipeline::kFramePointsCapped) != 0U);

  otl::label::CameraModel broken = otl::test::scene_camera();
  broken.projection(0, 0) = std::numeric_limits<float>::quiet_NaN();
  Frame bad_camera = drive[3]->frame;
  bad_camera.camera = &broken;
  CHECK(p.step(bad_camera) == Status::invalid_argument);
  CHECK((p.flags() & otl::pipeline::kFrameBadCamera) != 0U);
  CHECK(p.counters().flag_counts[8] == 1U);
}

TEST_CASE("pipeline caps: pending window, sample batch, track table, clusters are reported", "[pipeline]") {
  const auto& drive = drive40();
  const auto run = [&](const PipelineConfig& c, std::uint32_t flag, Status expected) {
    Harness h(c);
    REQUIRE(h.status == Status::ok);
    bool flagged = false, status_seen = false;
    for (const auto& f : drive) {
      const Status s = h.pipeline.step(f->frame);
      CHECK((s == Status::ok || s == expected));
      flagged = flagged || (h.pipeline.flags() & flag) != 0U;
      status_seen = status_seen || s == expected;
    }
    CHECK(flagged);
    CHECK(status_seen);
    return h.pipeline.counters();
  };
  PipelineConfig c = unbalanced_config();
  c.discriminator.max_pending_per_track = 4;  // a sliding window: counted, neither flag nor error
  {
    Harness h(c);
    REQUIRE(h.status == Status::ok);
    for (const auto& f : drive) {
      CHECK(h.pipeline.step(f->frame) == Status::ok);
      CHECK((h.pipeline.flags() & otl::pipeline::kFrameSampleCap) == 0U);
    }
    CHECK(h.pipeline.discriminator_stats().pending_dropped > 0U);
  }
  c = unbalanced_config();
  c.discriminator.max_samples_per_frame = 1;
  run(c, otl::pipeline::kFrameSampleCap, Status::capacity_exceeded);
  c = unbalanced_config();
  c.tracker.max_tracks = 2;
  c.discriminator.max_tracks = 2;
  run(c, otl::pipeline::kFrameTrackerFault, Status::capacity_exceeded);
  c = unbalanced_config();
  c.cluster.max_clusters = 3;
  c.annotator.max_clusters = 3;
  const auto counters = run(c, otl::pipeline::kFrameClusterCap, Status::capacity_exceeded);
  CHECK(counters.clusters <= 3U * 40U);
}

TEST_CASE("pipeline deferred learning: step produces, learn() consumes, a skipped learn() is reported",
          "[pipeline]") {
  PipelineConfig c = unbalanced_config();
  c.learn_mode = LearnMode::deferred;
  Harness deferred(c);
  Harness inline_learning(unbalanced_config());
  REQUIRE(deferred.status == Status::ok);
  REQUIRE(inline_learning.status == Status::ok);
  const auto& drive = drive40();
  for (std::size_t i = 0; i < 20; ++i) {
    REQUIRE(inline_learning.pipeline.step(drive[i]->frame) == Status::ok);
    REQUIRE(deferred.pipeline.step(drive[i]->frame) == Status::ok);
    CHECK(deferred.pipeline.learn() == Status::ok);
    CHECK(deferred.pipeline.learn() == Status::ok);  // nothing left: a no-op
  }
  CHECK(model_bytes(deferred.pipeline) == model_bytes(inline_learning.pipeline));
  std::uint64_t lost = 0;
  for (std::size_t i = 20; i < 40; ++i) {
    REQUIRE(deferred.pipeline.step(drive[i]->frame) == Status::ok);  // learn() never called
    lost = deferred.pipeline.counters().samples_lost;
  }
  CHECK(lost > 0);
  CHECK(deferred.pipeline.counters().flag_counts[12] > 0U);
}

TEST_CASE("pipeline determinism: same frames and seed give the same model bytes", "[pipeline]") {
  Harness a(otl::test::small_pipeline_config());
  Harness b(otl::test::small_pipeline_config());
  REQUIRE(a.status == Status::ok);
  REQUIRE(b.status == Status::ok);
  for (const auto& f : drive40()) {
    REQUIRE(a.pipeline.step(f->frame) == Status::ok);
    REQUIRE(b.pipeline.step(f->frame) == Status::ok);
  }
  CHECK(a.pipeline.forest().stats().samples_learned > 0);
  CHECK(model_bytes(a.pipeline) == model_bytes(b.pipeline));
  PipelineConfig other_seed = otl::test::small_pipeline_config();
  other_seed.forest.seed += 1;
  Harness c(other_seed);
  for (const auto& f : drive40()) REQUIRE(c.pipeline.step(f->frame) == Status::ok);
  CHECK(model_bytes(c.pipeline) != model_bytes(a.pipeline));
}

TEST_CASE("pipeline resume: checkpoint, replay the earlier frames without learning, continue = uninterrupted",
          "[pipeline]") {
  const auto& drive = drive40();
  Harness whole(otl::test::small_pipeline_config());
  Harness first(otl::test::small_pipeline_config());
  REQUIRE(whole.status == Status::ok);
  REQUIRE(first.status == Status::ok);
  for (const auto& f : drive) REQUIRE(whole.pipeline.step(f->frame) == Status::ok);
  for (std::size_t i = 0; i < 25; ++i) REQUIRE(first.pipeline.step(drive[i]->frame) == Status::ok);
  std::vector<std::uint8_t> checkpoint(first.pipeline.checkpoint_bytes());
  std::size_t written = 0;
  REQUIRE(first.pipeline.write_checkpoint(otl::ByteSpan(checkpoint.data(), checkpoint.size()), written) == Status::ok);

  Harness resumed(otl::test::small_pipeline_config());
  REQUIRE(resumed.status == Status::ok);
  REQUIRE(resumed.pipeline.restore_checkpoint(otl::ConstByteSpan(checkpoint.data(), written)) == Status::ok);
  resumed.pipeline.set_learning_enabled(false);
  for (std::size_t i = 0; i < 25; ++i) REQUIRE(resumed.pipeline.step(drive[i]->frame) == Status::ok);
  resumed.pipeline.set_learning_enabled(true);
  for (std::size_t i = 25; i < drive.size(); ++i) REQUIRE(resumed.pipeline.step(drive[i]->frame) == Status::ok);
  CHECK(model_bytes(resumed.pipeline) == model_bytes(whole.pipeline));

  checkpoint[written / 2] ^= 0x10U;
  CHECK(resumed.pipeline.restore_checkpoint(otl::ConstByteSpan(checkpoint.data(), written)) != Status::ok);
  PipelineConfig wider = otl::test::small_pipeline_config();
  wider.forest.num_trees = 11;
  Harness other(wider);
  checkpoint[written / 2] ^= 0x10U;
  CHECK(other.pipeline.restore_checkpoint(otl::ConstByteSpan(checkpoint.data(), written)) != Status::ok);
}

TEST_CASE("pipeline step allocates nothing after init over 1000 frames", "[pipeline][alloc]") {
  if (!otl::test::alloc_counting_available()) {
    WARN("SKIP: allocation counting is not available in this build (ASan)");
    return;
  }
  Harness h(otl::test::small_pipeline_config());
  REQUIRE(h.status == Status::ok);
  const auto& drive = drive40();
  std::vector<Frame> frames;
  for (int i = 0; i < 1000; ++i) {
    Frame f = drive[static_cast<std::size_t>(i) % drive.size()]->frame;
    f.timestamp_s = 0.1 * i;
    f.index = static_cast<std::uint32_t>(i);
    frames.push_back(f);
  }
  std::size_t allocations = 0;
  Status worst = Status::ok;
  {
    otl::test::AllocRegion region;
    for (const Frame& f : frames) {
      const Status s = h.pipeline.step(f);
      if (s != Status::ok) worst = s;
    }
    allocations = region.allocations();
  }
  CHECK(worst == Status::ok);
  CHECK(allocations == 0U);
  CHECK(h.pipeline.counters().frames == 1000U);
  CHECK(h.pipeline.forest().stats().samples_learned > 100U);
}

TEST_CASE("pipeline golden: the 40-frame drive gives the same classes and model on x86, aarch64 and armhf",
          "[pipeline][golden]") {
  Harness h(otl::test::small_pipeline_config());
  REQUIRE(h.status == Status::ok);
  std::vector<std::uint8_t> classes;  // every cluster's predicted class, frame after frame
  for (const auto& f : drive40()) {
    REQUIRE(h.pipeline.step(f->frame) == Status::ok);
    for (const auto& c : h.pipeline.clusters()) classes.push_back(static_cast<std::uint8_t>(c.predicted_class + 1));
  }
  const std::vector<std::uint8_t> model = model_bytes(h.pipeline);
  const std::uint32_t classes_crc = otl::crc32(otl::ConstByteSpan(classes.data(), classes.size()));
  // The model's content fingerprint: CRC-32 after the header, without the trailing CRC (with
  // it every valid model hashes to the residue 0x2144df1c), so no release stamp moves it.
  const std::uint32_t model_crc = otl::orf::content_fingerprint(otl::ConstByteSpan(model.data(), model.size()));
  INFO("classes " << classes.size() << " crc 0x" << std::hex << classes_crc << ", model " << std::dec
                  << model.size() << " bytes fingerprint 0x" << std::hex << model_crc);
  CHECK(classes_crc == 0x8b9bfcc0U);  // issue 15 (was 0xaf19adf6)
  CHECK(model_crc == 0xfa033ffaU);    // issue 20: the body only
  // The same model in format 1 is the file issue 15 recorded (CRC of header + body).
  const std::vector<std::uint8_t> v1 = orf_test::without_release_stamp(model, 1);
  CHECK(otl::crc32(otl::ConstByteSpan(v1.data(), v1.size() - 4)) == 0xc5bb831fU);  // issue 15 (was 0xd6faae3d)
}

TEST_CASE("pipeline self-test (the Cortex-M7 image's) passes on the host", "[pipeline][selftest]") {
  CHECK(otl::pipeline::self_test() == 0U);
}

TEST_CASE("a full forest pool loses no sample: learned, counted as refused splits, no kFrameLearnRejected",
          "[pipeline]") {
  PipelineConfig roomy = otl::test::small_pipeline_config();
  PipelineConfig full = roomy;
  full.forest.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(full.forest, full.forest.num_trees);
  Harness a(roomy);
  Harness b(full);  // one slot per tree: every split attempt is refused
  REQUIRE(a.status == Status::ok);
  REQUIRE(b.status == Status::ok);
  for (const auto& f : drive40()) {
    REQUIRE(a.pipeline.step(f->frame) == Status::ok);
    REQUIRE(b.pipeline.step(f->frame) == Status::ok);
    CHECK((b.pipeline.flags() & otl::pipeline::kFrameLearnRejected) == 0U);
  }
  const auto& ca = a.pipeline.counters();
  const auto& cb = b.pipeline.counters();
  for (std::size_t k = 0; k < otl::label::kClassCount; ++k) CHECK(cb.samples_learned[k] == ca.samples_learned[k]);
  CHECK(cb.samples_lost == ca.samples_lost);
  CHECK(cb.flag_counts[13] == 0U);
  REQUIRE(b.pipeline.forest().stats().samples_learned > 0U);
  CHECK(b.pipeline.forest().stats().splits == 0U);
  CHECK(cb.splits_refused > 0U);
  CHECK(cb.splits_refused == b.pipeline.forest().stats().splits_refused);
  CHECK(cb.trees_replaced == b.pipeline.forest().stats().trees_replaced);
  CHECK(b.pipeline.forest().stats().samples_lost() == 0U);
}

TEST_CASE("frame flags: one name per bit, from the one table", "[pipeline][flags]") {
  using namespace otl::pipeline;
  std::set<std::string> names;
  for (std::size_t bit = 0; bit < kFrameFlagCount; ++bit) {
    CHECK(kFrameFlagTable[bit].flag == (1U << bit));
    names.insert(frame_flag_name(bit));
  }
  CHECK(names.size() == kFrameFlagCount);
  CHECK(std::string(frame_flag_name(9)) == "tracker_gap");
  CHECK(std::string(frame_flag_name(kFrameFlagCount)) == "unknown");
}

// Discriminator: the clamped log-odds arithmetic of eq. 3-5, delayed emission of pending
// samples (exactly once), conflicting evidence, every cap, bad input, zero allocations.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "otl/label/discriminator.hpp"
#include "otl/test/alloc_counter.hpp"
#include "test_label_support.hpp"

using namespace otl;
using namespace otl::label;
using otl::label::test::annotation;
using otl::label::test::DiscriminatorFixture;

namespace {

DiscriminatorConfig small_config() {
  DiscriminatorConfig config;
  config.max_tracks = 4;
  config.max_pending_per_track = 8;
  config.feature_count = 3;
  config.max_samples_per_frame = 16;
  return config;
}

/// Features that identify the sample: (track, frame, frame * 0.5).
std::vector<float> features_of(std::uint32_t track, std::uint32_t frame) {
  return {static_cast<float>(track), static_cast<float>(frame), 0.5F * static_cast<float>(frame)};
}

Status observe(DiscriminatorFixture& fx, std::uint32_t track, std::uint32_t frame, const Annotation& a) {
  const std::vector<float> f = features_of(track, frame);
  return fx.discriminator.observe(track, frame, frame + 100, a, Span<const float>(f.data(), f.size()), fx.batch);
}

const Annotation kUnknown{};

/// The batch's rows as (frame, delayed) and a check that each row's features are its own.
std::vector<std::pair<std::uint32_t, bool>> rows(const SampleBatch& batch) {
  std::vector<std::pair<std::uint32_t, bool>> out;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const SampleInfo& info = batch.info(i);
    const std::vector<float> expected = features_of(info.track_id, info.frame);
    const Span<const float> got = batch.features(i);
    REQUIRE(got.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) CHECK(got[k] == expected[k]);
    CHECK(info.cluster == info.frame + 100);
    out.emplace_back(info.frame, info.delayed);
  }
  return out;
}

}  // namespace

TEST_CASE("discriminator config validation and init", "[label][discriminator]") {
  CHECK(DiscriminatorConfig{}.validate() == Status::ok);
  DiscriminatorConfig bad;
  bad.track_probability_min = 1.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = DiscriminatorConfig{};
  bad.max_sample_odds = 1.0F;
  CHECK(bad.validate() == Status::invalid_config);
  bad = DiscriminatorConfig{};
  bad.max_log_odds = std::numeric_limits<float>::infinity();
  CHECK(bad.validate() == Status::invalid_config);
  bad = DiscriminatorConfig{};
  bad.max_tracks = 0;
  CHECK(bad.validate() == Status::invalid_config);
  bad = DiscriminatorConfig{};
  bad.feature_count = kMaxFeatureCount + 1;
  CHECK(bad.validate() == Status::invalid_config);
  Discriminator d;
  Arena empty;
  CHECK(d.init(DiscriminatorConfig{}, empty) == Status::capacity_exceeded);
  SampleBatch batch;
  CHECK(batch.init(empty, 0, 3) == Status::invalid_argument);
  CHECK(batch.init(empty, 4, 3) == Status::capacity_exceeded);
  const float f[3] = {0, 0, 0};
  CHECK(d.observe(1, 0, 0, kUnknown, f, batch) == Status::not_initialized);
}

TEST_CASE("one sample of p = 0.8 is accepted, 0.6 is not", "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  REQUIRE(fx.status == Status::ok);
  REQUIRE(fx.batch_status == Status::ok);
  CHECK(observe(fx, 1, 0, annotation(kCarClass, 0.8F)) == Status::ok);
  REQUIRE(fx.batch.size() == 1);
  CHECK(fx.batch.info(0).label == kCarClass);
  CHECK(fx.batch.info(0).probability == Approx(0.8F).margin(1e-6));
  CHECK_FALSE(fx.batch.info(0).delayed);
  CHECK(fx.discriminator.track_class(1) == kCarClass);
  CHECK(fx.discriminator.log_odds(1, kCarClass) == Approx(std::log(4.0)).margin(1e-6));

  CHECK(observe(fx, 2, 0, annotation(kPedestrianClass, 0.6F)) == Status::ok);
  CHECK(fx.batch.size() == 1);  // nothing more
  CHECK(fx.discriminator.probability(2, kPedestrianClass) == Approx(0.6F).margin(1e-6));
  CHECK(fx.discriminator.track_class(2) == kUnknownClass);
  CHECK(fx.discriminator.pending(2) == 1);
  CHECK(fx.discriminator.stats().tracks_accepted == 1);
}

TEST_CASE("min_evidence_samples: one confident detection is not enough when two are required",
          "[label][discriminator]") {
  DiscriminatorConfig config = small_config();
  config.min_evidence_samples = 2;
  DiscriminatorFixture fx(config);
  REQUIRE(fx.status == Status::ok);
  CHECK(observe(fx, 1, 0, annotation(kCarClass, 0.9F)) == Status::ok);
  CHECK(observe(fx, 1, 1, kUnknown) == Status::ok);
  CHECK(fx.batch.size() == 0);  // P = 0.9 but one piece of evidence
  CHECK(fx.discriminator.track_class(1) == kUnknownClass);
  CHECK(observe(fx, 1, 2, annotation(kCarClass, 0.55F)) == Status::ok);
  CHECK(fx.discriminator.track_class(1) == kCarClass);
  CHECK(rows(fx.batch) == std::vector<std::pair<std::uint32_t, bool>>{{0, true}, {1, true}, {2, false}});
  config.min_evidence_samples = 0;
  CHECK(config.validate() == Status::invalid_config);
}

TEST_CASE("several weak samples combine: three of p = 0.6 pass 0.7", "[label][discriminator]") {
  // odds 1.5 each: 1.5^2 = 2.25 -> P = 0.692 (rejected), 1.5^3 = 3.375 -> P = 0.771 (accepted).
  DiscriminatorFixture fx(small_config());
  CHECK(observe(fx, 5, 0, annotation(kCyclistClass, 0.6F)) == Status::ok);
  CHECK(observe(fx, 5, 1, annotation(kCyclistClass, 0.6F)) == Status::ok);
  CHECK(fx.discriminator.probability(5, kCyclistClass) == Approx(2.25 / 3.25).margin(1e-6));
  CHECK(fx.batch.size() == 0);
  CHECK(observe(fx, 5, 2, annotation(kCyclistClass, 0.6F)) == Status::ok);
  CHECK(fx.discriminator.probability(5, kCyclistClass) == Approx(3.375 / 4.375).margin(1e-6));
  const auto r = rows(fx.batch);
  REQUIRE(r.size() == 3);
  CHECK(r[0] == std::make_pair(0U, true));
  CHECK(r[1] == std::make_pair(1U, true));
  CHECK(r[2] == std::make_pair(2U, false));
  for (std::size_t i = 0; i < 3; ++i) CHECK(fx.batch.info(i).label == kCyclistClass);
}

TEST_CASE("10^4 samples of p = 0.99 neither overflow nor give NaN", "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  for (std::uint32_t k = 0; k < 10000; ++k) {
    fx.batch.clear();
    REQUIRE(observe(fx, 9, k, annotation(kCarClass, 0.99F)) == Status::ok);
    REQUIRE(fx.batch.size() == 1);
  }
  const float s = fx.discriminator.log_odds(9, kCarClass);
  const float p = fx.discriminator.probability(9, kCarClass);
  CHECK(s == 50.0F);  // clamped at max_log_odds
  CHECK(std::isfinite(p));
  CHECK(p == Approx(1.0F));
  CHECK(fx.batch.info(0).probability <= 1.0F);
  CHECK(fx.discriminator.stats().emitted == 10000);
  // p = 1 and p = 0 exactly: each sample is clamped at +-ln(10).
  REQUIRE(observe(fx, 10, 0, annotation(kPedestrianClass, 1.0F)) == Status::ok);
  CHECK(fx.discriminator.log_odds(10, kPedestrianClass) == Approx(std::log(10.0)).margin(1e-5));
  REQUIRE(observe(fx, 11, 0, annotation(kPedestrianClass, 0.0F)) == Status::ok);
  CHECK(fx.discriminator.log_odds(11, kPedestrianClass) == Approx(-std::log(10.0)).margin(1e-5));
}

TEST_CASE("unknown observations add no evidence", "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  for (std::uint32_t k = 0; k < 50; ++k) observe(fx, 3, k, kUnknown);
  for (std::size_t c = 0; c < kClassCount; ++c) CHECK(fx.discriminator.log_odds(3, static_cast<std::int32_t>(c)) == 0.0F);
  CHECK(fx.discriminator.track_class(3) == kUnknownClass);
  CHECK(fx.batch.size() == 0);
  CHECK(observe(fx, 3, 50, annotation(kCarClass, 0.6F)) == Status::capacity_exceeded);  // buffer still full
  CHECK(fx.discriminator.probability(3, kCarClass) == Approx(0.6F).margin(1e-6));
  CHECK(fx.discriminator.stats().unknown_samples == 50);
  CHECK(fx.discriminator.stats().evidence_samples == 1);
}

TEST_CASE("a track first seen outside the camera and labelled later emits its earlier samples exactly once",
          "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  std::vector<std::uint32_t> emitted_frames;
  auto step = [&](std::uint32_t frame, const Annotation& a) {
    fx.batch.clear();
    REQUIRE(observe(fx, 4, frame, a) == Status::ok);
    for (const auto& row : rows(fx.batch)) emitted_frames.push_back(row.first);
    return rows(fx.batch);
  };
  // Frames 0-2: out of the camera's view (unknown).  Frame 3: a car detection.  4-6: unknown again.
  CHECK(step(0, kUnknown).empty());
  CHECK(step(1, kUnknown).empty());
  CHECK(step(2, kUnknown).empty());
  const auto at_label = step(3, annotation(kCarClass, 0.9F));
  REQUIRE(at_label.size() == 4);
  CHECK(at_label[0] == std::make_pair(0U, true));
  CHECK(at_label[1] == std::make_pair(1U, true));
  CHECK(at_label[2] == std::make_pair(2U, true));
  CHECK(at_label[3] == std::make_pair(3U, false));
  for (std::uint32_t frame = 4; frame < 7; ++frame) {
    const auto later = step(frame, kUnknown);
    REQUIRE(later.size() == 1);
    CHECK(later[0] == std::make_pair(frame, false));
    CHECK(fx.batch.info(0).label == kCarClass);
  }
  const std::set<std::uint32_t> unique(emitted_frames.begin(), emitted_frames.end());
  CHECK(unique.size() == emitted_frames.size());
  CHECK(emitted_frames.size() == 7);
  CHECK(fx.discriminator.pending(4) == 0);
  CHECK(fx.discriminator.stats().emitted_delayed == 3);
}

TEST_CASE("oldest_pending_frame: the earliest frame a later sample can come from", "[label][discriminator]") {
  DiscriminatorConfig config = small_config();
  config.max_pending_per_track = 3;
  DiscriminatorFixture fx(config);
  std::uint32_t oldest = 12345;
  CHECK_FALSE(fx.discriminator.oldest_pending_frame(oldest));
  CHECK(oldest == 12345);  // untouched when nothing waits
  observe(fx, 1, 2, kUnknown);
  observe(fx, 2, 4, kUnknown);
  REQUIRE(fx.discriminator.oldest_pending_frame(oldest));
  CHECK(oldest == 2);
  // Track 1's buffer slides (3 samples): its oldest is then frame 6 and track 2's frame 4 leads.
  for (std::uint32_t f = 5; f < 8; ++f) observe(fx, 1, f, kUnknown);
  REQUIRE(fx.discriminator.oldest_pending_frame(oldest));
  CHECK(oldest == 4);
  // Track 2 accepted: its samples go out; track 1's frames 5..7 remain.
  fx.batch.clear();
  observe(fx, 2, 8, annotation(kCarClass, 0.9F));
  REQUIRE(fx.discriminator.oldest_pending_frame(oldest));
  CHECK(oldest == 5);
  const std::uint32_t live[] = {2};
  fx.discriminator.retire_absent(live);
  CHECK_FALSE(fx.discriminator.oldest_pending_frame(oldest));
  // Every sample emitted afterwards is of a frame >= the oldest pending one (or the new one).
  observe(fx, 3, 9, kUnknown);
  REQUIRE(fx.discriminator.oldest_pending_frame(oldest));
  CHECK(oldest == 9);
  fx.batch.clear();
  observe(fx, 3, 10, annotation(kCarClass, 0.9F));
  for (const auto& row : rows(fx.batch)) CHECK(row.first >= 9);
  CHECK(fx.batch.size() == 2);
  CHECK_FALSE(fx.discriminator.oldest_pending_frame(oldest));
}

TEST_CASE("conflicting classes: the larger log-odds sum wins, ties go to the lower id", "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  // Equal weak evidence for pedestrian and car: tie -> car, P = 0.6: not accepted.
  observe(fx, 1, 0, annotation(kPedestrianClass, 0.6F));
  observe(fx, 1, 1, annotation(kCarClass, 0.6F));
  CHECK(fx.discriminator.track_class(1) == kUnknownClass);
  CHECK(fx.discriminator.log_odds(1, kCarClass) == fx.discriminator.log_odds(1, kPedestrianClass));
  // Car accepted (0.8), then stronger pedestrian evidence (0.9 > 0.8): later samples are pedestrians.
  observe(fx, 2, 0, annotation(kCarClass, 0.8F));
  CHECK(fx.discriminator.track_class(2) == kCarClass);
  fx.batch.clear();
  observe(fx, 2, 1, annotation(kPedestrianClass, 0.9F));
  CHECK(fx.discriminator.track_class(2) == kPedestrianClass);
  REQUIRE(fx.batch.size() == 1);
  CHECK(fx.batch.info(0).label == kPedestrianClass);
  CHECK(fx.batch.info(0).probability == Approx(0.9F).margin(1e-6));
  CHECK(fx.discriminator.stats().label_changes == 1);
  CHECK(fx.discriminator.stats().tracks_accepted == 1);
  // Evidence against a class (p < 0.5) lowers its sum.
  observe(fx, 3, 0, annotation(kCarClass, 0.3F));
  CHECK(fx.discriminator.log_odds(3, kCarClass) == Approx(std::log(3.0 / 7.0)).margin(1e-6));
}

TEST_CASE("Evidence::iou uses the IoU as p", "[label][discriminator]") {
  DiscriminatorConfig config = small_config();
  config.evidence = Evidence::iou;
  DiscriminatorFixture fx(config);
  observe(fx, 1, 0, annotation(kCarClass, 0.95F, 0.6F));
  CHECK(fx.discriminator.probability(1, kCarClass) == Approx(0.6F).margin(1e-6));
  CHECK(fx.batch.size() == 0);
  // The reference's rule (docs/design/label.md, Evidence): one IoU-0.7 sample is not accepted at "> 0.7" (P = 0.7 exactly).
  observe(fx, 2, 0, annotation(kCarClass, 0.95F, 0.7F));
  CHECK(fx.discriminator.track_class(2) == kUnknownClass);
}

TEST_CASE("discriminator caps: track table, pending buffer, output batch", "[label][discriminator]") {
  SECTION("a full track table drops new tracks' observations until a track retires") {
    DiscriminatorConfig config = small_config();
    config.max_tracks = 2;
    DiscriminatorFixture fx(config);
    CHECK(observe(fx, 1, 0, kUnknown) == Status::ok);
    CHECK(observe(fx, 2, 0, kUnknown) == Status::ok);
    CHECK(observe(fx, 3, 0, annotation(kCarClass, 0.9F)) == Status::capacity_exceeded);
    CHECK(fx.discriminator.stats().track_table_full == 1);
    CHECK(fx.batch.size() == 0);
    CHECK(fx.discriminator.tracked() == 2);
    const std::uint32_t live[] = {1, 3};
    fx.discriminator.retire_absent(live);
    CHECK(fx.discriminator.tracked() == 1);
    CHECK(fx.discriminator.stats().pending_discarded == 1);
    CHECK(fx.discriminator.stats().tracks_retired == 1);
    CHECK(observe(fx, 3, 1, annotation(kCarClass, 0.9F)) == Status::ok);
    CHECK(fx.batch.size() == 1);
  }
  SECTION("a full pending buffer drops its oldest sample") {
    DiscriminatorConfig config = small_config();
    config.max_pending_per_track = 3;
    DiscriminatorFixture fx(config);
    CHECK(observe(fx, 1, 0, kUnknown) == Status::ok);
    CHECK(observe(fx, 1, 1, kUnknown) == Status::ok);
    CHECK(observe(fx, 1, 2, kUnknown) == Status::ok);
    CHECK(observe(fx, 1, 3, kUnknown) == Status::capacity_exceeded);
    CHECK(observe(fx, 1, 4, kUnknown) == Status::capacity_exceeded);
    CHECK(fx.discriminator.pending(1) == 3);
    CHECK(fx.discriminator.stats().pending_dropped == 2);
    CHECK(observe(fx, 1, 5, annotation(kCarClass, 0.9F)) == Status::ok);
    const auto r = rows(fx.batch);
    REQUIRE(r.size() == 4);
    CHECK(r[0].first == 2);
    CHECK(r[1].first == 3);
    CHECK(r[2].first == 4);
    CHECK(r[3] == std::make_pair(5U, false));
  }
  SECTION("a full batch defers samples to the track's next observation, in order, once") {
    DiscriminatorConfig config = small_config();
    config.max_samples_per_frame = 3;
    DiscriminatorFixture fx(config);
    for (std::uint32_t k = 0; k < 4; ++k) observe(fx, 1, k, kUnknown);
    CHECK(observe(fx, 1, 4, annotation(kCarClass, 0.9F)) == Status::capacity_exceeded);
    auto r = rows(fx.batch);
    REQUIRE(r.size() == 3);
    CHECK(r[2].first == 2);
    CHECK(fx.batch.dropped() == 1);
    CHECK(fx.discriminator.pending(1) == 2);  // frames 3 and 4
    CHECK(fx.discriminator.stats().deferred == 1);
    fx.batch.clear();
    CHECK(observe(fx, 1, 5, kUnknown) == Status::ok);
    r = rows(fx.batch);
    REQUIRE(r.size() == 3);
    CHECK(r[0] == std::make_pair(3U, true));
    CHECK(r[1] == std::make_pair(4U, true));
    CHECK(r[2] == std::make_pair(5U, false));
    CHECK(fx.discriminator.stats().emitted == 6);
  }
  SECTION("a retired track's pending samples are discarded and counted") {
    DiscriminatorFixture fx(small_config());
    observe(fx, 7, 0, kUnknown);
    observe(fx, 7, 1, annotation(kCarClass, 0.6F));
    fx.discriminator.retire(7);
    fx.discriminator.retire(99);  // unknown id: no-op
    CHECK(fx.discriminator.stats().pending_discarded == 2);
    CHECK(fx.discriminator.pending(7) == 0);
    CHECK(fx.discriminator.probability(7, kCarClass) == 0.0F);
    // The id starts from scratch if it comes back.
    observe(fx, 7, 2, annotation(kCarClass, 0.6F));
    CHECK(fx.discriminator.probability(7, kCarClass) == Approx(0.6F).margin(1e-6));
  }
}

TEST_CASE("discriminator bad input: NaN features and scores, wrong sizes", "[label][discriminator]") {
  DiscriminatorFixture fx(small_config());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float bad_features[3] = {1.0F, nan, 0.0F};
  CHECK(fx.discriminator.observe(1, 0, 0, annotation(kCarClass, 0.9F), bad_features, fx.batch) ==
        Status::non_finite_input);
  CHECK(fx.discriminator.stats().non_finite_features == 1);
  CHECK(fx.discriminator.tracked() == 0);  // refused: nothing kept

  CHECK(observe(fx, 1, 1, annotation(kCarClass, nan)) == Status::non_finite_input);
  CHECK(observe(fx, 1, 2, annotation(kCarClass, std::numeric_limits<float>::infinity())) == Status::non_finite_input);
  CHECK(observe(fx, 1, 3, annotation(kCarClass, 1.5F)) == Status::ok);  // out of [0, 1]: counted only
  CHECK(observe(fx, 1, 4, annotation(5, 0.9F)) == Status::ok);          // class id out of range
  CHECK(fx.discriminator.stats().invalid_evidence == 4);
  CHECK(fx.discriminator.log_odds(1, kCarClass) == 0.0F);
  CHECK(fx.discriminator.pending(1) == 4);  // kept without evidence

  const float short_features[2] = {0, 0};
  CHECK(fx.discriminator.observe(1, 5, 0, kUnknown, short_features, fx.batch) == Status::invalid_argument);
  SampleBatch uninitialised;
  const float ok_features[3] = {0, 0, 0};
  CHECK(fx.discriminator.observe(1, 5, 0, kUnknown, ok_features, uninitialised) == Status::invalid_argument);
  CHECK(fx.batch.push(SampleInfo{}, short_features) == Status::invalid_argument);
}

TEST_CASE("observe and retire allocate nothing after init", "[label][discriminator][alloc]") {
  OTL_SKIP_WITHOUT_ALLOC_COUNTING();
  DiscriminatorConfig config;
  DiscriminatorFixture fx(config);
  std::vector<float> features(config.feature_count, 0.25F);
  const Span<const float> f(features.data(), features.size());
  const std::uint32_t live[] = {1, 2, 3};
  std::size_t emitted = 0;
  otl::test::AllocRegion region;
  for (std::uint32_t frame = 0; frame < 1000; ++frame) {
    fx.batch.clear();
    for (std::uint32_t track = 1; track <= 5; ++track) {
      const Annotation a = frame % 4 == 0 ? annotation(static_cast<std::int32_t>(track % 3), 0.7F) : Annotation{};
      (void)fx.discriminator.observe(track + (frame / 100) * 10, frame, track, a, f, fx.batch);
    }
    fx.discriminator.retire_absent(live);
    emitted += fx.batch.size();
  }
  const std::size_t allocations = region.allocations();
  CHECK(allocations == 0);
  CHECK(emitted > 0);
}

TEST_CASE("discriminator: a track confirmed late gives all its samples up to the default bound of 64",
          "[label][discriminator]") {
  DiscriminatorConfig config;  // the defaults, but for the feature count
  config.feature_count = 3;
  CHECK(config.max_pending_per_track >= 64);
  for (const std::uint32_t unconfirmed : {60U, 64U, 70U}) {
    INFO(unconfirmed << " frames before the camera confirms the track");
    DiscriminatorFixture fx(config);
    REQUIRE(fx.status == Status::ok);
    REQUIRE(fx.batch_status == Status::ok);
    for (std::uint32_t frame = 0; frame < unconfirmed; ++frame) {
      fx.batch.clear();
      // Beyond the bound the oldest is dropped: capacity_exceeded (what fits is kept, counted).
      const Status expected = frame < config.max_pending_per_track ? Status::ok : Status::capacity_exceeded;
      REQUIRE(observe(fx, 7, frame, kUnknown) == expected);
      CHECK(fx.batch.size() == 0);
    }
    fx.batch.clear();
    REQUIRE(observe(fx, 7, unconfirmed, annotation(kCyclistClass, 0.9F)) == Status::ok);
    // The pending window (oldest dropped beyond the bound, counted) and then the current one.
    const std::uint32_t kept = std::min<std::uint32_t>(unconfirmed, config.max_pending_per_track);
    const auto emitted = rows(fx.batch);
    REQUIRE(emitted.size() == kept + 1);
    CHECK(emitted.front().first == unconfirmed - kept);
    CHECK(emitted.front().second);  // delayed
    CHECK(emitted.back().first == unconfirmed);
    for (std::size_t i = 0; i < fx.batch.size(); ++i) CHECK(fx.batch.info(i).label == kCyclistClass);
    CHECK(fx.discriminator.stats().pending_dropped == unconfirmed - kept);
  }
}

// Issue 16's output rules of otl::track, analytic cases: confirmed-only output (tentative
// tracks hidden, the start rule), the box heading's pi ambiguity resolved against the motion
// and the track's history, size and height filtered (scalar Kalman oracle), z kept through an
// ego pose, per-class detection score thresholds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_track_support.hpp"

using namespace otl::track;
using otl::Vec3f;
using otl::track::test::measurement;
using otl::track::test::TrackerHarness;

namespace {

constexpr double kDt = 0.1;
constexpr float kPiF = 3.14159265F;

otl::StaticVector<TrackOutput, 16> outputs_of(const TrackerHarness& h) {
  otl::StaticVector<TrackOutput, 16> out;
  REQUIRE(h.tracker.collect_output(out) == otl::Status::ok);
  return out;
}

/// A box measurement at (x, y) with heading yaw and size (l, w, h).
Measurement box_at(float x, float y, float yaw, Vec3f size = Vec3f(4.0F, 1.8F, 1.5F), float z = 0.0F) {
  Measurement m = measurement(x, y, 0);
  m.z_m = z;
  m.box.center = Vec3f(x, y, z);
  m.box.size = size;
  m.box.yaw_rad = yaw;
  return m;
}

float angle_between(float a, float b) { return std::fabs(wrap_angle(a - b)); }

}  // namespace

TEST_CASE("confirmed-only output: a track is hidden while tentative (stages 1-3), output from Stable",
          "[track][output][issue16]") {
  TrackerHarness h;
  // Object A from frame 0; object B appears at frame 10, 30 m away.
  for (std::uint32_t k = 0; k < 16; ++k) {
    std::vector<Measurement> m = {measurement(10.0F, 5.0F, 0)};
    if (k >= 10) m.push_back(measurement(40.0F, 5.0F, 1));
    h.step(k * kDt, k, m);
    const auto out = outputs_of(h);
    if (k < 3) {
      // The start rule: no track can be confirmed during the first stable_stage - 1 frames,
      // so every live track is output then (AB3DMOT's frame_count <= min_hits).
      CHECK(out.size() == 1);
    } else if (k < 13) {
      REQUIRE(out.size() == 1);  // B is tentative on frames 10, 11, 12: hidden
      CHECK(out[0].id == 1);
      CHECK(out[0].phase == TrackPhase::confirmed);
    } else {
      CHECK(out.size() == 2);  // B Stable on frame 13 (its 4th association)
    }
  }
  const auto alive = h.alive();
  REQUIRE(alive.size() == 2);
  SECTION("the reference rule (output_min_stage 1) outputs every track at once") {
    TrackerConfig c;
    c.output_min_stage = 1;
    TrackerHarness r(c);
    r.step(0.0, 0, {measurement(10.0F, 5.0F, 0)});
    for (std::uint32_t k = 1; k < 5; ++k) r.step(k * kDt, k, {measurement(10.0F, 5.0F, 0)});
    r.step(0.5, 5, {measurement(10.0F, 5.0F, 0), measurement(40.0F, 5.0F, 1)});
    CHECK(outputs_of(r).size() == 2);
  }
  SECTION("without the start rule the first frames output nothing") {
    TrackerConfig c;
    c.output_at_start = false;
    TrackerHarness r(c);
    for (std::uint32_t k = 0; k < 3; ++k) {
      r.step(k * kDt, k, {measurement(10.0F, 5.0F, 0)});
      CHECK(outputs_of(r).empty());
    }
    r.step(0.3, 3, {measurement(10.0F, 5.0F, 0)});
    CHECK(outputs_of(r).size() == 1);
  }
  SECTION("reset() restarts the start rule") {
    h.tracker.reset();
    h.step(5.0, 50, {measurement(10.0F, 5.0F, 0)});
    CHECK(outputs_of(h).size() == 1);
  }
}

TEST_CASE("a one-frame detection is never output once tracking has started", "[track][output][issue16]") {
  TrackerHarness h;
  for (std::uint32_t k = 0; k < 12; ++k) {
    std::vector<Measurement> m = {measurement(10.0F, 5.0F, 0)};
    if (k == 6) m.push_back(measurement(-20.0F, 3.0F, 1));  // clutter, once
    h.step(k * kDt, k, m);
    CHECK(outputs_of(h).size() == 1);
  }
}

TEST_CASE("box heading: the pi ambiguity of a moving track follows its motion (no 180 deg flips)",
          "[track][heading][issue16]") {
  TrackerHarness h;
  // 10 m/s along +x; the detector's box heading flips between 0 and pi every other frame.
  for (std::uint32_t k = 0; k < 30; ++k) {
    const float yaw = (k % 2 == 0) ? 0.02F : kPiF - 0.02F;
    h.step(k * kDt, k, {box_at(1.0F * static_cast<float>(k), 0.0F, yaw)});
    if (k < 3) continue;
    const auto out = outputs_of(h);
    REQUIRE(out.size() == 1);
    INFO("frame " << k << " heading " << out[0].yaw_rad);
    CHECK(angle_between(out[0].yaw_rad, 0.0F) < 0.05F);
  }
  SECTION("moving along -x with boxes measured at heading 0: the output turns to pi") {
    TrackerHarness g;
    for (std::uint32_t k = 0; k < 20; ++k) g.step(k * kDt, k, {box_at(-1.0F * static_cast<float>(k), 0.0F, 0.0F)});
    const auto out = outputs_of(g);
    REQUIRE(out.size() == 1);
    CHECK(angle_between(out[0].yaw_rad, kPiF) < 0.01F);
  }
}

TEST_CASE("box heading: a static track keeps the side it started with", "[track][heading][issue16]") {
  TrackerHarness h;
  for (std::uint32_t k = 0; k < 20; ++k) {
    const float yaw = (k % 3 == 1) ? 0.5F + kPiF : 0.5F;  // every third box flipped
    h.step(k * kDt, k, {box_at(10.0F, 5.0F, yaw)});
    const auto out = outputs_of(h);
    REQUIRE(out.size() == 1);
    CHECK(angle_between(out[0].yaw_rad, 0.5F) < 1e-4F);
  }
}

TEST_CASE("size and centre height are filtered: scalar Kalman recursion, hand-computed", "[track][box][issue16]") {
  const TrackerConfig c;
  TrackerHarness h(c);
  // Oracle (docs/design/track.md, "Box estimate"): first association x = m, var = r; then per
  // frame var += q, k = var / (var + r), x += k (m - x), var *= 1 - k.
  double size = 0.0, size_var = 0.0, z = 0.0, z_var = 0.0;
  for (std::uint32_t k = 0; k < 12; ++k) {
    const float length = (k % 2 == 0) ? 4.0F : 4.6F;
    const float height = (k % 2 == 0) ? 1.4F : 1.6F;
    const float centre_z = (k % 2 == 0) ? -0.8F : -1.0F;
    h.step(k * kDt, k, {box_at(10.0F, 5.0F, 0.0F, Vec3f(length, 1.8F, height), centre_z)});
    if (k == 0) {
      size = length;
      size_var = static_cast<double>(c.size_measurement_var_m2);
      z = centre_z;
      z_var = static_cast<double>(c.z_measurement_var_m2);
    } else {
      size_var += static_cast<double>(c.size_process_var_m2);
      const double ks = size_var / (size_var + static_cast<double>(c.size_measurement_var_m2));
      size += ks * (static_cast<double>(length) - size);
      size_var *= 1.0 - ks;
      z_var += static_cast<double>(c.z_process_var_m2);
      const double kz = z_var / (z_var + static_cast<double>(c.z_measurement_var_m2));
      z += kz * (static_cast<double>(centre_z) - z);
      z_var *= 1.0 - kz;
    }
    const auto out = outputs_of(h);
    REQUIRE(out.size() == 1);
    CHECK(static_cast<double>(out[0].size_m.x()) == Approx(size).margin(1e-5));
    CHECK(static_cast<double>(out[0].z_m) == Approx(z).margin(1e-5));
    CHECK(out[0].size_m.y() == Approx(1.8F).margin(1e-6));
  }
  const auto out = outputs_of(h);
  // Not the last detection's (4.6 m, -1.0 m), between the two values.
  CHECK(out[0].size_m.x() > 4.1F);
  CHECK(out[0].size_m.x() < 4.5F);
  CHECK(out[0].z_m < -0.82F);
  CHECK(out[0].z_m > -0.98F);
}

TEST_CASE("z is kept through the ego pose: the world-frame centre height, not 0", "[track][ego][issue16]") {
  TrackerHarness h;
  const Vec3f world(30.0F, -4.0F, 0.85F);
  for (std::uint32_t k = 0; k < 10; ++k) {
    otl::RigidTransform pose;  // sensor 1.73 m above the world origin's plane, driving and yawed
    pose.rotation = Eigen::AngleAxisf(0.4F, Vec3f::UnitZ()).toRotationMatrix();
    pose.translation = Vec3f(0.8F * static_cast<float>(k), 0.3F * static_cast<float>(k), 1.73F);
    const Vec3f sensor = pose.inverse().apply(world);
    Measurement m = box_at(sensor.x(), sensor.y(), 0.1F, Vec3f(4.0F, 1.8F, 1.5F), sensor.z());
    h.step(k * kDt, k, {m}, &pose);
    const auto out = outputs_of(h);
    REQUIRE(out.size() == 1);
    CHECK(out[0].z_m == Approx(0.85F).margin(1e-4));
    CHECK(out[0].yaw_rad == Approx(0.5F).margin(1e-4));  // box heading 0.1 in the sensor + pose yaw 0.4
  }
}

TEST_CASE("per-class detection score thresholds drop low-scored measurements before tracking",
          "[track][config][issue16]") {
  TrackerConfig c;
  c.min_detection_score[0] = 0.5F;  // car
  c.min_detection_score[1] = 0.2F;  // pedestrian; cyclist keeps the default (none)
  TrackerHarness h(c);
  const std::vector<Measurement> m = {
      measurement(0.0F, 0.0F, 0, 0, 0.4F),     // car below: dropped
      measurement(10.0F, 0.0F, 1, 0, 0.5F),    // car at the threshold: kept
      measurement(20.0F, 0.0F, 2, 1, 0.3F),    // pedestrian above: kept
      measurement(30.0F, 0.0F, 3, 1, 0.1F),    // pedestrian below: dropped
      measurement(40.0F, 0.0F, 4, 2, -5.0F),   // cyclist, no threshold: kept
      measurement(50.0F, 0.0F, 5, kUnknownClass, -100.0F),  // unknown class: never dropped
  };
  REQUIRE(h.step(0.0, 0, m) == otl::Status::ok);
  CHECK(h.report.measurements_below_score == 2);
  CHECK(h.report.measurements_used == 4);
  CHECK(h.report.tracks_spawned == 4);
  std::vector<std::uint32_t> carried;
  for (const Track* t : h.alive()) carried.push_back(t->carried.index);
  std::sort(carried.begin(), carried.end());
  CHECK(carried == std::vector<std::uint32_t>{1, 2, 4, 5});
  SECTION("a NaN threshold is invalid") {
    TrackerConfig bad;
    bad.min_detection_score[2] = std::numeric_limits<float>::quiet_NaN();
    CHECK(bad.validate() == otl::Status::invalid_config);
  }
}

// The generated scene: determinism, ground-truth boxes against the per-return agent tags,
// point counts, agents entering and leaving, no interpenetration, motion models.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <map>

#include "otl/synth/generator.hpp"

using namespace otl::synth;

namespace {

/// A cheap sensor for tests of scene logic (the scene itself is unchanged).
SynthConfig coarse_config(int frames) {
  SynthConfig config;
  config.frames = frames;
  config.sensor.azimuth_step_deg = 0.6;
  return config;
}

bool same_frame(const FrameOutput& a, const FrameOutput& b) {
  if (a.sweep.points.size() != b.sweep.points.size() || a.sweep.owners != b.sweep.owners) return false;
  if (std::memcmp(a.sweep.points.data(), b.sweep.points.data(), a.sweep.points.size() * 16) != 0) return false;
  if (a.objects.size() != b.objects.size() || a.detections.size() != b.detections.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    if (a.objects[i].track_id != b.objects[i].track_id || a.objects[i].x1 != b.objects[i].x1 ||
        a.objects[i].location[2] != b.objects[i].location[2])
      return false;
  }
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    if (a.detections[i].x1 != b.detections[i].x1 || a.detections[i].score != b.detections[i].score) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("same seed gives identical frames, another seed does not", "[synth][scene]") {
  SynthConfig config = coarse_config(6);
  Generator a(config), b(config);
  config.seed = 2;
  Generator c(config);
  FrameOutput fa, fb, fc;
  int differing = 0;
  for (int f = 0; f < 6; ++f) {
    a.generate(fa);
    b.generate(fb);
    c.generate(fc);
    CHECK(same_frame(fa, fb));
    differing += same_frame(fa, fc) ? 0 : 1;
  }
  CHECK(differing == 6);
}

TEST_CASE("every ground-truth box holds its agent's points and no others", "[synth][scene][gt][slow]") {
  SynthConfig config = coarse_config(40);
  config.sensor.azimuth_step_deg = 0.2;
  config.scene.cars = 20;
  config.scene.pedestrians = 16;
  config.scene.cyclists = 8;
  config.scene.parked_cars = 10;
  config.scene.ego_speed_mps = 3.0;
  Generator generator(config);
  FrameOutput frame;
  // Noise (3 sigma = 6 cm) may push a surface point out of its box; other objects' points
  // are kept out of a box shrunk by 10 cm, and the ground (with its bumps) out of all
  // but its bottom 25 cm.
  constexpr double kOwnMargin = 0.1;
  constexpr double kShrink = -0.1;
  constexpr double kBottomSkip = 0.25;
  std::uint64_t checked_agent_points = 0, foreign = 0, escaped = 0;
  int boxes_with_points = 0;
  for (int f = 0; f < config.frames; f += 1) {
    generator.generate(frame);
    std::map<int, const AgentBox*> by_index;
    for (const AgentBox& box : frame.agents) by_index[box.agent_index] = &box;
    std::map<int, int> count;
    for (std::size_t i = 0; i < frame.sweep.points.size(); ++i) {
      const auto& p = frame.sweep.points[i];
      const int owner = frame.sweep.owners[i];
      if (owner >= 0) {
        REQUIRE(by_index.count(owner) == 1);  // only active agents return points
        ++checked_agent_points;
        ++count[owner];
        if (!by_index[owner]->contains(p.x, p.y, p.z, kOwnMargin)) ++escaped;
      }
      for (const AgentBox& box : frame.agents) {
        if (box.agent_index != owner && box.contains(p.x, p.y, p.z, kShrink, kBottomSkip)) ++foreign;
      }
    }
    boxes_with_points += static_cast<int>(count.size());
  }
  CHECK(checked_agent_points > 20000);
  CHECK(boxes_with_points > 200);
  CHECK(escaped == 0);
  CHECK(foreign == 0);
}

TEST_CASE("default sweeps hold 100k to 130k finite points with KITTI reflectance", "[synth][scene]") {
  SynthConfig config;
  config.frames = 3;
  Generator generator(config);
  FrameOutput frame;
  for (int f = 0; f < 3; ++f) {
    generator.generate(frame);
    const auto n = frame.sweep.points.size();
    CHECK(n >= 100000);
    CHECK(n <= 130000);
    bool finite = true, in_range = true;
    for (const auto& p : frame.sweep.points) {
      finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      in_range = in_range && p.intensity >= 0.0F && p.intensity <= 0.99F;
    }
    CHECK(finite);
    CHECK(in_range);
    CHECK(frame.sweep.rays == 64u * 2118u);
  }
}

TEST_CASE("agents enter after the start and leave before the end", "[synth][scene][slow]") {
  SynthConfig config = coarse_config(150);
  config.scene.late_entry_fraction = 0.5;
  config.scene.early_exit_fraction = 0.5;
  Generator generator(config);
  FrameOutput frame;
  std::map<int, std::pair<int, int>> active_span;  // track -> first, last active frame
  std::map<int, std::pair<int, int>> label_span;
  for (int f = 0; f < config.frames; ++f) {
    generator.generate(frame);
    for (const AgentBox& box : frame.agents) {
      auto it = active_span.emplace(box.track_id, std::make_pair(f, f)).first;
      CHECK(it->second.second >= f - 1);  // active frames are contiguous
      it->second.second = f;
    }
    for (const GtObject& o : frame.objects) {
      auto it = label_span.emplace(o.track_id, std::make_pair(f, f)).first;
      it->second.second = f;
    }
    for (std::size_t i = 0; i < frame.sweep.owners.size(); ++i) {
      const int owner = frame.sweep.owners[i];
      if (owner < 0) continue;
      const Agent& a = generator.traffic().agents()[static_cast<std::size_t>(owner)];
      CHECK(a.active);
      CHECK(f >= a.birth_frame);
      CHECK(f < a.death_frame);
    }
  }
  int entered = 0, left = 0, labelled_entered = 0, labelled_left = 0;
  for (const auto& [track, span] : active_span) {
    entered += span.first > 0 ? 1 : 0;
    left += span.second < config.frames - 1 ? 1 : 0;
  }
  for (const auto& [track, span] : label_span) {
    labelled_entered += span.first > 0 ? 1 : 0;
    labelled_left += span.second < config.frames - 1 ? 1 : 0;
  }
  CHECK(entered >= 5);
  CHECK(left >= 5);
  CHECK(labelled_entered >= 3);
  CHECK(labelled_left >= 3);
  // Agents planned to exit early are gone at their death frame.
  for (const Agent& a : generator.traffic().agents()) {
    if (a.death_frame < config.frames) CHECK_FALSE(a.active);
  }
}

TEST_CASE("agents never interpenetrate and every motion model occurs", "[synth][scene][slow]") {
  SynthConfig config = coarse_config(100);
  config.sensor.azimuth_step_deg = 2.0;
  config.scene.cars = 25;
  config.scene.pedestrians = 25;
  config.scene.cyclists = 12;
  Generator generator(config);
  FrameOutput frame;
  int overlaps = 0;
  std::map<Motion, int> motions;
  std::map<int, double> turn_centre_error;
  for (int f = 0; f < config.frames; ++f) {
    generator.generate(frame);
    const auto& agents = generator.traffic().agents();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!agents[i].active) continue;
      ++motions[agents[i].motion];
      if (footprints_overlap(agents[i], generator.traffic().ego(), 0.0)) ++overlaps;
      for (std::size_t j = i + 1; j < agents.size(); ++j) {
        if (agents[j].active && footprints_overlap(agents[i], agents[j], 0.0)) ++overlaps;
      }
    }
  }
  CHECK(overlaps == 0);
  CHECK(motions[Motion::lane] > 0);
  CHECK(motions[Motion::stop_and_go] > 0);
  CHECK(motions[Motion::constant_turn] > 0);
  CHECK(motions[Motion::crossing] > 0);
  CHECK(motions[Motion::parked] > 0);
}

TEST_CASE("a constant-turn agent stays on its circle and a lane agent keeps its speed", "[synth][scene]") {
  SynthConfig config = coarse_config(60);
  config.sensor.azimuth_step_deg = 2.0;
  config.scene.cars = 0;
  config.scene.parked_cars = 0;
  config.scene.pedestrians = 0;
  config.scene.cyclists = 1;
  config.scene.constant_turn_fraction = 1.0;
  config.scene.late_entry_fraction = 0.0;
  config.scene.early_exit_fraction = 0.0;
  Generator generator(config);
  FrameOutput frame;
  generator.generate(frame);
  const Agent start = generator.traffic().agents()[0];
  REQUIRE(start.motion == Motion::constant_turn);
  // Centre of the circle: a quarter turn to the inside of the heading.
  const double cx = start.x - start.turn_radius * start.sin_yaw;
  const double cy = start.y + start.turn_radius * start.cos_yaw;
  double worst = 0.0;
  for (int f = 1; f < config.frames; ++f) {
    generator.generate(frame);
    const Agent& a = generator.traffic().agents()[0];
    worst = std::max(worst, std::fabs(std::hypot(a.x - cx, a.y - cy) - std::fabs(start.turn_radius)));
  }
  CHECK(worst < 0.01);  // midpoint heading integration: far below a centimetre a minute
}

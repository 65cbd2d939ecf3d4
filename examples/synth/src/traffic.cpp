#include "otl/synth/traffic.hpp"

#include <algorithm>
#include <cmath>

#include "otl/synth/det_trig.hpp"

namespace otl::synth {
namespace {

constexpr double kGuardMargin_m = 0.1;   // footprints never come closer than this
constexpr double kCorridorMargin_m = 0.1;
constexpr double kHeadway_s = 1.2;
constexpr double kAcceleration_mps2 = 2.0;
constexpr MaterialSample kBicycleReflector{0.95, 0.0};

struct Rect {
  double cx, cy, half_length, half_width, c, s;
};

Rect rect_of(const Agent& a, double margin) noexcept {
  return {a.x, a.y, 0.5 * a.length + margin, 0.5 * a.width + margin, a.cos_yaw, a.sin_yaw};
}

Rect rect_of(const Primitive& p, double margin) noexcept {
  if (p.kind == Primitive::Kind::cylinder) return {p.cx, p.cy, p.radius + margin, p.radius + margin, 1.0, 0.0};
  return {p.cx, p.cy, p.half_length + margin, p.half_width + margin, p.cos_yaw, p.sin_yaw};
}

/// Half extent of r projected on the unit axis (ax, ay).
double projected_radius(const Rect& r, double ax, double ay) noexcept {
  return r.half_length * std::fabs(r.c * ax + r.s * ay) + r.half_width * std::fabs(-r.s * ax + r.c * ay);
}

bool rects_overlap(const Rect& a, const Rect& b) noexcept {
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  const double axes[4][2] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
  for (const auto& axis : axes) {
    const double distance = std::fabs(dx * axis[0] + dy * axis[1]);
    if (distance > projected_radius(a, axis[0], axis[1]) + projected_radius(b, axis[0], axis[1])) return false;
  }
  return true;
}

double uniform(Pcg32& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform_double(); }
bool chance(Pcg32& rng, double p) { return rng.uniform_double() < p; }

}  // namespace

const char* kitti_type(AgentClass cls) noexcept {
  switch (cls) {
    case AgentClass::car: return "Car";
    case AgentClass::van: return "Van";
    case AgentClass::pedestrian: return "Pedestrian";
    case AgentClass::cyclist: return "Cyclist";
  }
  return "DontCare";
}

const char* to_string(Motion motion) noexcept {
  switch (motion) {
    case Motion::lane: return "lane";
    case Motion::stop_and_go: return "stop_and_go";
    case Motion::constant_turn: return "constant_turn";
    case Motion::crossing: return "crossing";
    case Motion::parked: return "parked";
  }
  return "unknown";
}

void Agent::set_yaw(double new_yaw) noexcept {
  yaw = wrap_angle(new_yaw);
  cos_yaw = det_cos(yaw);
  sin_yaw = det_sin(yaw);
}

bool footprints_overlap(const Agent& a, const Agent& b, double margin) noexcept {
  return rects_overlap(rect_of(a, margin), rect_of(b, margin));
}

Traffic::Traffic(const SynthConfig& config, const Ground& ground, Pcg32& rng)
    : config_(config), ground_(ground), layout_(StreetLayout::from(config.scene)) {
  ego_.track_id = -1;
  ego_.cls = AgentClass::car;
  ego_.length = 4.6;
  ego_.width = 1.8;
  ego_.height = 1.6;
  ego_.x = 0.0;
  ego_.y = -layout_.car_lane_y;
  ego_.set_yaw(0.0);
  ego_.desired_speed = config.scene.ego_speed_mps;
  ego_.speed = ego_.desired_speed;
  ego_.active = true;
  const double drive = ego_x_at(config.frames);
  x_min_ = -160.0;
  x_max_ = drive + 160.0;
  plan_agents(rng);
}

double Traffic::ego_x_at(int frame) const noexcept {
  return config_.scene.ego_speed_mps * config_.scene.frame_period_s * static_cast<double>(frame);
}

Agent Traffic::make_agent(AgentClass cls, Pcg32& rng) {
  Agent a;
  a.track_id = next_track_id_++;
  a.cls = cls;
  // Size ranges (m) by class, in AgentClass order: length, width, height.
  static constexpr double kSizes[4][3][2] = {{{3.5, 4.8}, {1.6, 1.9}, {1.4, 1.65}},     // car
                                             {{4.6, 5.5}, {1.85, 2.05}, {1.9, 2.3}},    // van
                                             {{0.6, 0.9}, {0.5, 0.7}, {1.5, 1.95}},     // pedestrian
                                             {{1.65, 1.9}, {0.5, 0.7}, {1.6, 1.85}}};   // cyclist
  const auto& size = kSizes[static_cast<int>(cls)];
  a.length = uniform(rng, size[0][0], size[0][1]);
  a.width = uniform(rng, size[1][0], size[1][1]);
  a.height = uniform(rng, size[2][0], size[2][1]);
  const SceneConfig& scene = config_.scene;
  a.length *= scene.object_scale;
  a.width *= scene.object_scale;
  a.height *= scene.object_scale * scene.object_height_scale;
  const bool vehicle = cls == AgentClass::car || cls == AgentClass::van;
  a.skin_or_paint = sample_material(vehicle ? Material::car_paint : Material::skin, rng);
  a.clothing_or_glass = sample_material(vehicle ? Material::glass : Material::clothing, rng);
  a.trousers_or_plate = sample_material(vehicle ? Material::plate : Material::clothing, rng);
  a.metal = sample_material(cls == AgentClass::cyclist ? Material::metal : Material::reflector, rng);
  a.gait_phase = uniform(rng, 0.0, 2.0 * kPi);
  a.go_time_s = uniform(rng, 3.0, 8.0);
  a.stop_time_s = uniform(rng, 2.0, 5.0);
  a.cycle_offset_s = uniform(rng, 0.0, a.go_time_s + a.stop_time_s);
  return a;
}

std::uint32_t Traffic::entry_window(int frames) const noexcept {
  const double window = config_.scene.entry_window_fraction;
  // 0.7 is the historical default: its integer form keeps the drives of that default unchanged.
  if (window == 0.7) return static_cast<std::uint32_t>(frames * 7 / 10);
  return std::max<std::uint32_t>(1U, static_cast<std::uint32_t>(std::floor(window * frames)));
}

bool Traffic::out_of_reach(const Agent& agent) const noexcept {
  const double reach = config_.scene.retire_distance_m;
  return reach > 0.0 && std::fabs(agent.x - ego_.x) > reach;
}

void Traffic::plan_lifetime(Agent& agent, Pcg32& rng) const {
  const int frames = config_.frames;
  agent.birth_frame = 0;
  agent.death_frame = frames;
  if (frames > 10 && chance(rng, config_.scene.late_entry_fraction)) {
    agent.birth_frame = 1 + static_cast<int>(rng.uniform_u32(entry_window(frames)));
  }
  if (frames > 10 && chance(rng, config_.scene.early_exit_fraction)) {
    const int min_life = std::max(5, frames / 10);
    const int span = std::max(1, frames - agent.birth_frame - min_life);
    agent.death_frame = std::min(frames, agent.birth_frame + min_life + static_cast<int>(rng.uniform_u32(
                                                                            static_cast<std::uint32_t>(span))));
  }
}

void Traffic::place_lane_agent(Agent& agent, Pcg32& rng) {
  const bool cyclist = agent.cls == AgentClass::cyclist;
  const bool same_direction = chance(rng, 0.6);
  const double lane = cyclist ? layout_.bike_lane_y : layout_.car_lane_y;
  agent.y = same_direction ? -lane : lane;
  agent.set_yaw(same_direction ? 0.0 : kPi);
  agent.desired_speed = cyclist ? uniform(rng, 3.0, 7.0) : uniform(rng, 5.0, 12.0);
  agent.motion = chance(rng, config_.scene.stop_and_go_fraction) ? Motion::stop_and_go : Motion::lane;
  const double ego_x = ego_x_at(agent.birth_frame);
  // Present from the start: anywhere around the ego; late entries come from beyond view.
  if (agent.birth_frame == 0) {
    agent.x = ego_x + uniform(rng, -50.0, 90.0);
  } else {
    const double side = chance(rng, 0.5) ? 1.0 : -1.0;  // one draw per statement (see world.cpp)
    agent.x = ego_x + side * uniform(rng, 50.0, 100.0);
  }
}

void Traffic::place_pedestrian(Agent& agent, Pcg32& rng) {
  const double ego_x = ego_x_at(agent.birth_frame);
  agent.desired_speed = uniform(rng, 0.8, 1.7);
  if (chance(rng, config_.scene.crossing_fraction)) {
    const double side = chance(rng, 0.5) ? 1.0 : -1.0;
    agent.motion = Motion::crossing;
    agent.x = ego_x + uniform(rng, 12.0, 45.0);
    agent.y = side * layout_.walk_lanes_y[0];
    agent.set_yaw(side > 0.0 ? -kPi / 2.0 : kPi / 2.0);
    agent.crossing_target_y = -side * layout_.walk_lanes_y[0];
    agent.heading_after_crossing = chance(rng, 0.5) ? 0.0 : kPi;
    crossings_.push_back(agent.x);
    return;
  }
  const double side = chance(rng, 0.5) ? 1.0 : -1.0;
  const std::uint32_t lane = rng.uniform_u32(2);
  agent.motion = chance(rng, 0.2) ? Motion::stop_and_go : Motion::lane;
  agent.y = side * layout_.walk_lanes_y[lane];
  agent.set_yaw(chance(rng, 0.5) ? 0.0 : kPi);
  agent.x = ego_x + uniform(rng, -40.0, 70.0);
}

void Traffic::place_on_plaza(Agent& agent, Pcg32& rng) {
  const SceneConfig& scene = config_.scene;
  const bool cyclist = agent.cls == AgentClass::cyclist;
  const double radius = cyclist ? uniform(rng, 5.0, 10.0) : uniform(rng, 2.0, 6.0);
  const double margin = radius + 2.0;
  const double cx = uniform(rng, scene.plaza_start_m + margin, scene.plaza_start_m + scene.plaza_length_m - margin);
  const double cy = uniform(rng, layout_.plaza_y0 + margin, layout_.plaza_y1 - margin);
  const double angle = uniform(rng, -kPi, kPi);
  const double direction = chance(rng, 0.5) ? 1.0 : -1.0;
  agent.motion = Motion::constant_turn;
  agent.desired_speed = cyclist ? uniform(rng, 2.5, 5.0) : uniform(rng, 0.8, 1.5);
  agent.turn_radius = direction * radius;
  agent.x = cx + radius * det_cos(angle);
  agent.y = cy + radius * det_sin(angle);
  agent.set_yaw(angle + direction * kPi / 2.0);
}

void Traffic::place_parked(Agent& agent, Pcg32& rng) {
  agent.motion = Motion::parked;
  agent.birth_frame = 0;
  agent.death_frame = config_.frames;
  const double side = chance(rng, 0.5) ? 1.0 : -1.0;
  agent.y = side * layout_.parking_y;
  agent.set_yaw(chance(rng, 0.8) ? (side < 0.0 ? 0.0 : kPi) : (side < 0.0 ? kPi : 0.0));
  agent.x = uniform(rng, -30.0, ego_x_at(config_.frames) + 60.0);
}

void Traffic::plan_walker_or_rider(AgentClass cls, Pcg32& rng) {
  Agent a = make_agent(cls, rng);
  plan_lifetime(a, rng);
  if (config_.scene.plaza && chance(rng, config_.scene.constant_turn_fraction)) {
    place_on_plaza(a, rng);
  } else if (cls == AgentClass::pedestrian) {
    place_pedestrian(a, rng);
  } else {
    place_lane_agent(a, rng);
  }
  agents_.push_back(a);
}

void Traffic::plan_agents(Pcg32& rng) {
  const SceneConfig& scene = config_.scene;
  for (int i = 0; i < scene.pedestrians; ++i) plan_walker_or_rider(AgentClass::pedestrian, rng);
  for (int i = 0; i < scene.cyclists; ++i) plan_walker_or_rider(AgentClass::cyclist, rng);
  for (int i = 0; i < scene.cars; ++i) {
    Agent a = make_agent(chance(rng, scene.van_fraction) ? AgentClass::van : AgentClass::car, rng);
    plan_lifetime(a, rng);
    place_lane_agent(a, rng);
    agents_.push_back(a);
  }
  for (int i = 0; i < scene.parked_cars; ++i) {
    Agent a = make_agent(chance(rng, scene.van_fraction) ? AgentClass::van : AgentClass::car, rng);
    // Parking spots: away from crossings and from other parked cars (retry a few times).
    for (int attempt = 0; attempt < 20; ++attempt) {
      place_parked(a, rng);
      bool clash = false;
      for (double x : crossings_) clash = clash || std::fabs(x - a.x) < 0.5 * a.length + 2.0;
      for (const Agent& other : agents_) {
        clash = clash || (other.motion == Motion::parked && footprints_overlap(a, other, 0.5));
      }
      if (!clash) break;
    }
    agents_.push_back(a);
  }
}

void Traffic::set_static_obstacles(const StaticWorld& world) {
  obstacles_.clear();
  for (const Primitive& p : world.primitives) {
    const double ground = ground_.height(p.cx, p.cy);
    const bool on_ground = p.z0 < ground;  // trunks, poles, bushes, walls; not crowns or signs
    const bool curb = p.z1 - ground < 0.5 && p.half_width < 0.1 && p.kind == Primitive::Kind::box;
    if (on_ground && !curb) obstacles_.push_back(p);
  }
}

bool Traffic::blocked(const Agent& agent, const Agent* self) const {
  const Rect mine = rect_of(agent, kGuardMargin_m);
  if (self != &ego_ && rects_overlap(mine, rect_of(ego_, kGuardMargin_m))) return true;
  for (const Agent& other : agents_) {
    if (&other == self || !other.active) continue;
    if (rects_overlap(mine, rect_of(other, kGuardMargin_m))) return true;
  }
  for (const Primitive& p : obstacles_) {
    if (std::fabs(p.cx - agent.x) > 25.0) continue;
    if (rects_overlap(mine, rect_of(p, kGuardMargin_m))) return true;
  }
  return false;
}

double Traffic::headway_speed(const Agent& agent, const Agent* self) const {
  const double standstill_gap = (agent.cls == AgentClass::car || agent.cls == AgentClass::van) ? 2.0 : 0.6;
  double limit = 1e9;
  auto consider = [&](const Agent& other) {
    if (&other == self || !other.active) return;
    const double dx = other.x - agent.x;
    const double dy = other.y - agent.y;
    const double ahead = dx * agent.cos_yaw + dy * agent.sin_yaw;
    const double lateral = -dx * agent.sin_yaw + dy * agent.cos_yaw;
    const double cos_rel = std::fabs(agent.cos_yaw * other.cos_yaw + agent.sin_yaw * other.sin_yaw);
    const double sin_rel = std::fabs(agent.cos_yaw * other.sin_yaw - agent.sin_yaw * other.cos_yaw);
    const double other_along = 0.5 * (other.length * cos_rel + other.width * sin_rel);
    const double other_across = 0.5 * (other.length * sin_rel + other.width * cos_rel);
    if (ahead <= 0.0 || std::fabs(lateral) > 0.5 * agent.width + other_across + kCorridorMargin_m) return;
    const double gap = ahead - 0.5 * agent.length - other_along;
    limit = std::min(limit, std::max(0.0, (gap - standstill_gap) / kHeadway_s));
  };
  if (self != &ego_) consider(ego_);
  for (const Agent& other : agents_) consider(other);
  return limit;
}

void Traffic::move(Agent& agent, double time_s) {
  const double dt = config_.scene.frame_period_s;
  if (agent.motion == Motion::parked) return;
  double target = agent.desired_speed;
  if (agent.motion == Motion::stop_and_go) {
    const double cycle = agent.go_time_s + agent.stop_time_s;
    const double phase = std::fmod(time_s + agent.cycle_offset_s, cycle);
    if (phase >= agent.go_time_s) target = 0.0;
  }
  // Crossing pedestrians have right of way: vehicles keep the headway, they do not.
  if (agent.motion != Motion::crossing) target = std::min(target, headway_speed(agent, &agent));
  agent.speed = target > agent.speed ? std::min(target, agent.speed + kAcceleration_mps2 * dt) : target;

  Agent next = agent;
  const double step = agent.speed * dt;
  if (agent.motion == Motion::constant_turn && agent.turn_radius != 0.0) {
    next.set_yaw(agent.yaw + step / agent.turn_radius);
  }
  const double mid_cos = 0.5 * (agent.cos_yaw + next.cos_yaw);
  const double mid_sin = 0.5 * (agent.sin_yaw + next.sin_yaw);
  next.x = agent.x + step * mid_cos;
  next.y = agent.y + step * mid_sin;
  if (agent.motion == Motion::crossing &&
      (next.y - agent.crossing_target_y) * (agent.y - agent.crossing_target_y) <= 0.0) {
    next.y = agent.crossing_target_y;
    next.motion = Motion::lane;
    next.set_yaw(agent.heading_after_crossing);
  }
  if (agent.cls == AgentClass::pedestrian) next.gait_phase = std::fmod(agent.gait_phase + step * (2.0 * kPi / 1.4), 2.0 * kPi);
  if (step > 0.0 && blocked(next, &agent)) {
    agent.speed = 0.0;  // yield: stay put this frame
    return;
  }
  agent = next;
}

void Traffic::step(int frame) {
  const double time_s = config_.scene.frame_period_s * static_cast<double>(frame);
  if (frame > 0) move(ego_, time_s);
  for (Agent& agent : agents_) {
    if (agent.finished) continue;
    if (agent.active &&
        (frame >= agent.death_frame || agent.x < x_min_ + 10.0 || agent.x > x_max_ - 10.0 || out_of_reach(agent))) {
      agent.active = false;
      agent.finished = true;
      continue;
    }
    if (!agent.active && frame >= agent.birth_frame) {
      if (frame >= agent.death_frame) {
        agent.finished = true;
        continue;
      }
      if (out_of_reach(agent)) continue;  // waits until the ego comes near
      if (blocked(agent, &agent)) {
        agent.birth_frame = frame + 1;  // the spot is taken: enter a frame later
        continue;
      }
      agent.active = true;
      agent.speed = agent.motion == Motion::parked ? 0.0 : agent.desired_speed;
      continue;
    }
    if (agent.active && frame > 0) move(agent, time_s);
  }
}

void Traffic::append_parts(std::size_t index, std::vector<Primitive>& out) const {
  const Agent& a = agents_[index];
  const int owner = static_cast<int>(index);
  const double g = ground_.height(a.x, a.y);
  const double c = a.cos_yaw;
  const double s = a.sin_yaw;
  // Box part at (along, across) from the centre, z from lo to hi above the ground.
  auto part = [&](double along, double across, double lo, double hi, double length, double width,
                  const MaterialSample& material) {
    out.push_back(Primitive::box(a.x + along * c - across * s, a.y + along * s + across * c, g + lo, g + hi, length,
                                 width, c, s, material, owner));
  };
  const double l = a.length;
  const double w = a.width;
  const double h = a.height;
  switch (a.cls) {
    case AgentClass::car:
    case AgentClass::van: {
      const bool van = a.cls == AgentClass::van;
      const double body_top = (van ? 0.5 : 0.55) * h;
      const double cabin_length = (van ? 0.78 : 0.5) * l;
      const double cabin_shift = (van ? -0.1 : -0.06) * l;
      part(0.0, 0.0, 0.12, body_top, l - 0.04, w, a.skin_or_paint);
      part(cabin_shift, 0.0, body_top, h - 0.05, cabin_length, 0.92 * w, a.clothing_or_glass);
      part(cabin_shift, 0.0, h - 0.05, h, cabin_length, 0.92 * w, a.skin_or_paint);
      part(0.5 * l - 0.02, 0.0, 0.35, 0.46, 0.04, 0.52, a.trousers_or_plate);   // front plate
      part(-0.5 * l + 0.02, 0.0, 0.4, 0.51, 0.04, 0.52, a.trousers_or_plate);   // rear plate
      part(-0.5 * l + 0.02, 0.35 * w, 0.6, 0.75, 0.04, 0.2, a.metal);           // tail reflectors
      part(-0.5 * l + 0.02, -0.35 * w, 0.6, 0.75, 0.04, 0.2, a.metal);
      break;
    }
    case AgentClass::pedestrian: {
      const double swing = 0.5 * (l - 0.16) * det_sin(a.gait_phase) * (config_.scene.pedestrian_gait ? 1.0 : 0.0);
      const double hip = 0.47 * h;
      part(swing, 0.22 * w, 0.0, hip, 0.14, 0.15, a.trousers_or_plate);
      part(-swing, -0.22 * w, 0.0, hip, 0.14, 0.15, a.trousers_or_plate);
      part(0.0, 0.0, hip, 0.85 * h, 0.26, 0.8 * w, a.clothing_or_glass);
      out.push_back(Primitive::cylinder(a.x, a.y, g + 0.85 * h, g + h, 0.095, a.skin_or_paint, owner));
      break;
    }
    case AgentClass::cyclist: {
      const double wheel = 0.66;
      part(0.5 * l - 0.5 * wheel, 0.0, 0.0, wheel, wheel, 0.06, a.metal);
      part(-0.5 * l + 0.5 * wheel, 0.0, 0.0, wheel, wheel, 0.06, a.metal);
      part(0.0, 0.0, 0.35, 0.8, l - wheel, 0.07, a.metal);
      part(-0.5 * l + 0.02, 0.0, 0.75, 0.8, 0.04, 0.06, kBicycleReflector);
      part(-0.05 * l, 0.0, 0.3 * h, 0.55 * h, 0.32, 0.6 * w, a.trousers_or_plate);
      part(-0.1 * l, 0.0, 0.55 * h, 0.86 * h, 0.36, 0.85 * w, a.clothing_or_glass);
      out.push_back(Primitive::cylinder(a.x - 0.02 * l * c, a.y - 0.02 * l * s, g + 0.86 * h, g + h, 0.1,
                                        a.skin_or_paint, owner));
      break;
    }
  }
}

}  // namespace otl::synth

#pragma once
// Agents (cars, vans, pedestrians, cyclists, parked cars) and the ego vehicle: planning
// from the seed, motion per frame, and their shape as primitives.
//
// Motion models: lane (constant velocity along the road), stop-and-go (a go/stop duty
// cycle), constant turn (circles on the plaza), crossing (pedestrians cross the road, then
// walk along it), parked.  Every mover keeps a headway to whatever is ahead in its
// corridor, and a move that would make two footprints (or a footprint and a pole, trunk,
// bush or wall) overlap is refused, so agents never interpenetrate: each ground-truth box
// holds only its own agent's surfaces.

#include <cstdint>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/synth/config.hpp"
#include "otl/synth/world.hpp"

namespace otl::synth {

enum class AgentClass : std::uint8_t { car, van, pedestrian, cyclist };
enum class Motion : std::uint8_t { lane, stop_and_go, constant_turn, crossing, parked };

/// KITTI type name: "Car", "Van", "Pedestrian", "Cyclist".
const char* kitti_type(AgentClass cls) noexcept;
const char* to_string(Motion motion) noexcept;

struct Agent {
  int track_id = 0;
  AgentClass cls = AgentClass::car;
  Motion motion = Motion::lane;
  double length = 0.0, width = 0.0, height = 0.0;  ///< m, length along the heading
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< world pose of the footprint centre
  double cos_yaw = 1.0, sin_yaw = 0.0;
  double speed = 0.0;
  double desired_speed = 0.0;
  double turn_radius = 0.0;  ///< constant turn: signed radius (> 0 turns left)
  double crossing_target_y = 0.0;
  double heading_after_crossing = 0.0;
  double go_time_s = 0.0, stop_time_s = 0.0, cycle_offset_s = 0.0;  ///< stop-and-go duty cycle
  double gait_phase = 0.0;
  int birth_frame = 0;  ///< active on frames [birth_frame, death_frame)
  int death_frame = 0;
  bool active = false;
  bool finished = false;
  MaterialSample skin_or_paint, clothing_or_glass, trousers_or_plate, metal;

  void set_yaw(double new_yaw) noexcept;
};

class Traffic {
 public:
  /// Plans the agents and the ego path from the scene config (uses rng sequentially).
  Traffic(const SynthConfig& config, const Ground& ground, Pcg32& rng);

  /// x positions of pedestrian crossings (kept free of poles and trees).
  const std::vector<double>& crossings() const noexcept { return crossings_; }
  /// World x range the traffic can reach (the static world must cover it).
  double x_min() const noexcept { return x_min_; }
  double x_max() const noexcept { return x_max_; }

  /// Obstacles for the overlap guard: every static primitive standing on the ground.
  void set_static_obstacles(const StaticWorld& world);

  /// Advances to `frame` (0 spawns the initial agents; call with 0, 1, 2, ... in order).
  void step(int frame);

  const std::vector<Agent>& agents() const noexcept { return agents_; }
  const Agent& ego() const noexcept { return ego_; }

  /// Appends agent `index`'s parts (world frame, owner = index).
  void append_parts(std::size_t index, std::vector<Primitive>& out) const;

 private:
  void plan_agents(Pcg32& rng);
  /// A pedestrian or cyclist: on the plaza (constant turn) or on the street.
  void plan_walker_or_rider(AgentClass cls, Pcg32& rng);
  Agent make_agent(AgentClass cls, Pcg32& rng);
  void place_lane_agent(Agent& agent, Pcg32& rng);
  void place_pedestrian(Agent& agent, Pcg32& rng);
  void place_on_plaza(Agent& agent, Pcg32& rng);
  void place_parked(Agent& agent, Pcg32& rng);
  void plan_lifetime(Agent& agent, Pcg32& rng) const;
  /// Frames over which late entries are drawn (SceneConfig::entry_window_fraction).
  std::uint32_t entry_window(int frames) const noexcept;
  /// SceneConfig::retire_distance_m: too far from the ego to be simulated.
  bool out_of_reach(const Agent& agent) const noexcept;
  double ego_x_at(int frame) const noexcept;
  bool blocked(const Agent& agent, const Agent* self) const;
  double headway_speed(const Agent& agent, const Agent* self) const;
  void move(Agent& agent, double time_s);

  SynthConfig config_;
  Ground ground_;
  StreetLayout layout_;
  std::vector<Agent> agents_;
  Agent ego_;
  std::vector<Primitive> obstacles_;
  std::vector<double> crossings_;
  double x_min_ = 0.0, x_max_ = 0.0;
  int next_track_id_ = 0;
};

/// True when the footprints of a and b, each grown by margin (m), overlap (separating axes).
bool footprints_overlap(const Agent& a, const Agent& b, double margin) noexcept;

}  // namespace otl::synth

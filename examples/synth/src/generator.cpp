#include "otl/synth/generator.hpp"

#include "otl/synth/det_trig.hpp"

namespace otl::synth {
namespace {

Ground make_ground(const SynthConfig& config) {
  Ground g;
  g.slope = config.scene.ground_slope;
  g.bump_amplitude_m = config.scene.bump_amplitude_m;
  g.bump_cell_m = config.scene.bump_cell_m;
  g.bump_seed = config.seed * 0x9E3779B97F4A7C15ULL + 0x5851F42D4C957F2DULL;
  g.road_half_width_m = config.scene.road_half_width_m;
  return g;
}

constexpr std::uint64_t kSceneStream = 1;
constexpr std::uint64_t kFrameStreamBase = 4096;

}  // namespace

Generator::Generator(const SynthConfig& config)
    : config_(config),
      ground_(make_ground(config)),
      scene_rng_(config.seed, kSceneStream),
      traffic_(config_, ground_, scene_rng_),
      world_(build_static_world(config_.scene, ground_, traffic_.x_min(), traffic_.x_max(), traffic_.crossings(),
                                scene_rng_)),
      lidar_(config.sensor),
      camera_(KittiCalibration::tracking_0000()),
      detector_(config.detector) {
  traffic_.set_static_obstacles(world_);
}

int Generator::step_ego(FrameOutput& out) {
  const int frame = next_++;
  traffic_.step(frame);
  const Agent& ego = traffic_.ego();
  out.frame = frame;
  out.pose.x = ego.x;
  out.pose.y = ego.y;
  out.pose.z = ground_.height(ego.x, ego.y) + config_.sensor.mount_height_m;
  out.pose.cos_yaw = ego.cos_yaw;
  out.pose.sin_yaw = ego.sin_yaw;
  out.ego_speed_mps = ego.speed;
  out.ego_yaw_rad = ego.yaw;
  return frame;
}

void Generator::skip(FrameOutput& out) {
  step_ego(out);
  out.sweep.clear();
  out.agents.clear();
  out.objects.clear();
  out.detections.clear();
}

void Generator::generate(FrameOutput& out) {
  const int frame = step_ego(out);
  const Agent& ego = traffic_.ego();

  world_scratch_.clear();
  world_.select_near(ego.x, config_.sensor.max_range_m + 10.0, world_scratch_);
  out.agents.clear();
  const std::vector<Agent>& agents = traffic_.agents();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    if (!a.active) continue;
    traffic_.append_parts(i, world_scratch_);
    AgentBox box;
    box.agent_index = static_cast<int>(i);
    box.track_id = a.track_id;
    box.cls = a.cls;
    out.pose.to_sensor(a.x, a.y, ground_.height(a.x, a.y), box.cx, box.cy, box.z_bottom);
    box.length = a.length;
    box.width = a.width;
    box.height = a.height;
    box.yaw = wrap_angle(a.yaw - ego.yaw);
    box.cos_yaw = a.cos_yaw * ego.cos_yaw + a.sin_yaw * ego.sin_yaw;
    box.sin_yaw = a.sin_yaw * ego.cos_yaw - a.cos_yaw * ego.sin_yaw;
    out.agents.push_back(box);
  }
  sensor_primitives_.clear();
  for (const Primitive& p : world_scratch_) sensor_primitives_.push_back(to_sensor_frame(p, out.pose));

  Pcg32 lidar_rng(config_.seed, kFrameStreamBase + 2 * static_cast<std::uint64_t>(frame));
  out.sweep.clear();
  lidar_.cast(sensor_primitives_, ground_, out.pose, lidar_rng, out.sweep);

  points_per_agent_.assign(agents.size(), 0);
  for (int owner : out.sweep.owners) {
    if (owner >= 0) ++points_per_agent_[static_cast<std::size_t>(owner)];
  }
  camera_.label(out.agents, sensor_primitives_, points_per_agent_, out.objects);
  Pcg32 detector_rng(config_.seed, kFrameStreamBase + 2 * static_cast<std::uint64_t>(frame) + 1);
  detector_.detect(out.objects, detector_rng, out.detections);
}

}  // namespace otl::synth

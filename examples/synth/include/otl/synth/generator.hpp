#pragma once
// One synthetic drive, frame by frame: traffic step, LiDAR sweep, camera ground truth,
// simulated detections.  Random streams: the scene is planned from Pcg32(seed, 1); frame
// f's sweep uses stream 4096 + 2f and its detections 4097 + 2f, so each frame's noise
// depends only on (seed, frame) and on the traffic state.

#include <vector>

#include "otl/synth/camera.hpp"
#include "otl/synth/config.hpp"
#include "otl/synth/detector.hpp"
#include "otl/synth/lidar.hpp"
#include "otl/synth/traffic.hpp"
#include "otl/synth/world.hpp"

namespace otl::synth {

struct FrameOutput {
  int frame = 0;
  SensorPose pose;        ///< velodyne origin in the world
  double ego_speed_mps = 0.0;
  double ego_yaw_rad = 0.0;
  Sweep sweep;                          ///< sensor frame; owners are agent indices
  std::vector<AgentBox> agents;         ///< every active agent, sensor frame
  std::vector<GtObject> objects;        ///< camera ground truth (label_02)
  std::vector<Detection> detections;    ///< simulated 2D detector
};

class Generator {
 public:
  /// config must be valid (config.validate() empty).
  explicit Generator(const SynthConfig& config);

  int frames() const noexcept { return config_.frames; }
  int next_frame() const noexcept { return next_; }
  /// Generates frame next_frame() and advances; call at most frames() times.
  void generate(FrameOutput& out);
  /// Advances over frame next_frame() without casting it: out gets the frame number, the
  /// ego's pose and speed, and no sweep, agents, objects or detections.  The traffic (and
  /// so every later frame) is the same as after generate(), since each frame's sweep and
  /// detections draw from their own random streams.
  void skip(FrameOutput& out);

  const SynthConfig& config() const noexcept { return config_; }
  const Ground& ground() const noexcept { return ground_; }
  const Traffic& traffic() const noexcept { return traffic_; }
  const StaticWorld& world() const noexcept { return world_; }
  const Camera& camera() const noexcept { return camera_; }

 private:
  /// Steps the traffic to the next frame and sets out's frame, pose and ego fields.
  int step_ego(FrameOutput& out);

  SynthConfig config_;
  Ground ground_;
  Pcg32 scene_rng_;
  Traffic traffic_;
  StaticWorld world_;
  LidarModel lidar_;
  Camera camera_;
  Detector detector_;
  int next_ = 0;
  std::vector<Primitive> world_scratch_;
  std::vector<Primitive> sensor_primitives_;
  std::vector<int> points_per_agent_;
};

}  // namespace otl::synth

#pragma once
// Camera model: KITTI tracking sequence 0000's calibration (built-in copy) and a
// 1242 x 375 image.  Produces the ground-truth label of every agent the camera sees:
// the 2D box (projection of its parts' corners, clipped to the image), truncation (share
// of that box outside the image) and occlusion (share of camera rays through the box
// that reach the agent but hit something nearer first), plus the KITTI 3D box fields.

#include <string>
#include <vector>

#include "otl/synth/lidar.hpp"
#include "otl/synth/traffic.hpp"

namespace otl::synth {

constexpr int kImageWidth = 1242;
constexpr int kImageHeight = 375;

struct KittiCalibration {
  double p[4][12];          ///< P0..P3, row-major 3x4
  double r_rect[9];         ///< row-major 3x3
  double tr_velo_cam[12];   ///< row-major 3x4
  double tr_imu_velo[12];   ///< row-major 3x4

  /// The numbers of KITTI tracking training calib/0000.txt.
  static const KittiCalibration& tracking_0000() noexcept;

  /// Velodyne point -> rectified camera-0 coordinates.
  void velo_to_rect(const double velo[3], double rect[3]) const noexcept;
  /// Rectified point -> image_02 pixel; false when not in front of the camera (depth <= 0.1 m).
  bool project(const double rect[3], double& u, double& v) const noexcept;
  /// Camera-2 centre in the velodyne frame, and the unit ray through pixel (u, v).
  void camera_ray(double u, double v, Ray& ray) const noexcept;
  /// The file text, in the tracking layout (P0..P3 with colons, R_rect, Tr_velo_cam, Tr_imu_velo).
  std::string tracking_text() const;
};

/// One ground-truth object of a frame (camera-visible agent).
struct GtObject {
  int agent_index = -1;
  int track_id = -1;
  AgentClass cls = AgentClass::car;
  double x1 = 0.0, y1 = 0.0, x2 = 0.0, y2 = 0.0;  ///< clipped 2D box, pixels
  double truncated_fraction = 0.0;
  int truncation_level = 0;  ///< KITTI tracking: 0 none, 1 partly (< 50 %), 2 heavily
  double visible_fraction = 1.0;
  int occlusion_level = 0;  ///< KITTI: 0 fully visible (>= 90 %), 1 partly (>= 50 %), 2 largely
  double height = 0.0, width = 0.0, length = 0.0;
  double location[3] = {0.0, 0.0, 0.0};  ///< bottom centre, rectified camera coordinates
  double rotation_y = 0.0;
  double alpha = 0.0;
  int lidar_points = 0;  ///< returns tagged with this agent in the sweep
};

/// An active agent's box in the sensor frame (every active agent, seen or not).
struct AgentBox {
  int agent_index = -1;
  int track_id = -1;
  AgentClass cls = AgentClass::car;
  double cx = 0.0, cy = 0.0, z_bottom = 0.0;
  double length = 0.0, width = 0.0, height = 0.0;
  double yaw = 0.0, cos_yaw = 1.0, sin_yaw = 0.0;

  /// True when sensor-frame point (x, y, z) lies inside the box grown by margin (m) on
  /// every side (negative margin: shrunk), with the bottom raised by bottom_skip (m).
  bool contains(double x, double y, double z, double margin, double bottom_skip = 0.0) const noexcept;
};

class Camera {
 public:
  explicit Camera(const KittiCalibration& calibration) : calibration_(calibration) {}

  /// Ground truth for one frame.  primitives: the frame's primitives in the sensor frame
  /// (agent parts carry owner = agent index); boxes: every active agent.
  void label(const std::vector<AgentBox>& boxes, const std::vector<Primitive>& primitives,
             const std::vector<int>& points_per_agent, std::vector<GtObject>& out) const;

  const KittiCalibration& calibration() const noexcept { return calibration_; }

  static constexpr int kVisibilitySamples = 10;  ///< per side of the box: 100 rays an object

 private:
  bool image_box(const std::vector<Primitive>& primitives, int owner, double box[4]) const;
  double visible_fraction(const std::vector<Primitive>& primitives, int owner, const double box[4]) const;

  KittiCalibration calibration_;
};

}  // namespace otl::synth

#pragma once
// A small procedural drive for the pipeline tests, generated in memory (no files): flat
// ground, a few box-shaped objects of the three classes moving on straight lines, a KITTI-like
// forward camera, and a perfect 2D detector (each visible object's true box, projected).

#include <cstdint>
#include <vector>

#include "otl/core/geometry.hpp"
#include "otl/core/random.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/camera.hpp"
#include "otl/pipeline/pipeline_config.hpp"

namespace otl::test {

struct SceneObject {
  std::int32_t class_id = 0;  ///< 0 car, 1 pedestrian, 2 cyclist
  Vec3f size = Vec3f::Zero();  ///< length, width, height
  Vec2f start = Vec2f::Zero();  ///< centre at t = 0, sensor frame
  Vec2f velocity = Vec2f::Zero();
  Box3 box_at(double t_s) const {
    Box3 b;
    b.center = Vec3f(start.x() + static_cast<float>(t_s) * velocity.x(),
                     start.y() + static_cast<float>(t_s) * velocity.y(), kGroundZ + 0.5F * size.z());
    b.size = size;
    b.yaw_rad = 0.0F;
    return b;
  }
  static constexpr float kGroundZ = -1.73F;
};

/// KITTI-like camera: looks along +x of the velodyne frame, 1242 x 375 px, f = 720 px.
inline label::CameraModel scene_camera() {
  label::CameraModel camera;
  camera.velo_to_camera.rotation << 0.0F, -1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 1.0F, 0.0F, 0.0F;
  camera.velo_to_camera.translation = Vec3f(0.0F, -0.08F, -0.27F);
  camera.projection << 720.0F, 0.0F, 621.0F, 0.0F, 0.0F, 720.0F, 187.5F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F;
  camera.image_width_px = 1242.0F;
  camera.image_height_px = 375.0F;
  return camera;
}

/// The default scene: a car and a cyclist ahead, a pedestrian crossing, a car overtaking from
/// behind (outside the camera's view first), a parked car to the side.
inline std::vector<SceneObject> default_scene() {
  return {
      {0, Vec3f(4.2F, 1.8F, 1.5F), Vec2f(14.0F, 2.5F), Vec2f(3.0F, 0.0F)},
      {2, Vec3f(1.8F, 0.6F, 1.7F), Vec2f(10.0F, -3.0F), Vec2f(2.5F, 0.0F)},
      {1, Vec3f(0.6F, 0.6F, 1.75F), Vec2f(9.0F, -9.0F), Vec2f(0.0F, 1.2F)},
      {0, Vec3f(4.0F, 1.7F, 1.45F), Vec2f(-12.0F, -2.5F), Vec2f(7.0F, 0.0F)},
      {0, Vec3f(4.4F, 1.8F, 1.5F), Vec2f(6.0F, 7.0F), Vec2f(0.0F, 0.0F)},
  };
}

/// Points of one frame: a ground lattice plus every object's side faces and top (0.1 m pitch),
/// seeded jitter so the voxel grid sees realistic sub-voxel noise.
inline std::vector<PointXYZI> scene_points(const std::vector<SceneObject>& objects, double t_s, std::uint64_t seed) {
  std::vector<PointXYZI> points;
  Pcg32 rng(seed);
  // Ground: a 0.4 m lattice between 3 and 20 m (no trigonometry: the same bits everywhere).
  for (int i = -50; i <= 50; ++i) {
    for (int j = -50; j <= 50; ++j) {
      const float x = 0.4F * static_cast<float>(i);
      const float y = 0.4F * static_cast<float>(j);
      const float r2 = x * x + y * y;
      if (r2 < 9.0F || r2 > 400.0F) continue;
      points.push_back({x, y, SceneObject::kGroundZ + 0.02F * rng.uniform_float(), 0.2F});
    }
  }
  for (const SceneObject& o : objects) {
    const Box3 b = o.box_at(t_s);
    const Vec3f lo = b.center - 0.5F * b.size;
    const Vec3f hi = b.center + 0.5F * b.size;
    const float intensity = o.class_id == 0 ? 0.6F : 0.3F;
    auto add = [&](float x, float y, float z) {
      points.push_back({x + 0.01F * rng.uniform_float(), y + 0.01F * rng.uniform_float(), z, intensity});
    };
    for (float z = lo.z() + 0.05F; z < hi.z(); z += 0.1F) {
      for (float x = lo.x(); x <= hi.x(); x += 0.1F) {
        add(x, lo.y(), z);
        add(x, hi.y(), z);
      }
      for (float y = lo.y(); y <= hi.y(); y += 0.1F) {
        add(lo.x(), y, z);
        add(hi.x(), y, z);
      }
    }
    for (float x = lo.x(); x <= hi.x(); x += 0.1F) {
      for (float y = lo.y(); y <= hi.y(); y += 0.1F) add(x, y, hi.z());
    }
  }
  return points;
}

/// A perfect detector: the projection of every object whose box is in front of the camera.
inline std::vector<label::Detection2D> scene_detections(const std::vector<SceneObject>& objects, double t_s,
                                                        const label::CameraModel& camera) {
  std::vector<label::Detection2D> out;
  for (const SceneObject& o : objects) {
    label::Detection2D d;
    if (!label::project_box(o.box_at(t_s), camera, 0.1F, d.box)) continue;
    d.class_id = o.class_id;
    d.score = 0.9F;
    out.push_back(d);
  }
  return out;
}

/// A pipeline configuration small enough for unit tests (10 trees, small pools), paper
/// parameters otherwise.
inline pipeline::PipelineConfig small_pipeline_config() {
  pipeline::PipelineConfig c = pipeline::PipelineConfig::paper();
  c.preprocess.max_input_points = 40000;
  c.cluster.max_input_points = 40000;
  c.cluster.max_clusters = 64;
  c.annotator.max_clusters = 64;
  c.tracker.max_tracks = 32;
  c.discriminator.max_tracks = 32;
  c.discriminator.max_pending_per_track = 32;  // the overtaking car waits ~20 frames for the camera
  c.forest.num_trees = 10;
  c.forest.memory_budget_bytes = otl::orf::Forest::budget_for_leaf_slots(c.forest, 10 * 128);  // 255 nodes a tree
  return c;
}

}  // namespace otl::test

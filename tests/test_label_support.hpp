#pragma once
// Shared fixtures of the label tests: a pinhole camera, boxes, arena-backed objects.

#include <catch2/catch.hpp>

#include <cstddef>
#include <vector>

#include "otl/core/arena.hpp"
#include "otl/label/annotator.hpp"
#include "otl/label/camera.hpp"
#include "otl/label/discriminator.hpp"
#include "otl/posix/arena_owned.hpp"

namespace otl::label::test {

/// Pinhole: f px, principal point (cx, cy), image w x h; LiDAR (x fwd, y left, z up) ->
/// camera (x right, y down, z fwd).  A LiDAR point (X, Y, Z) lands at
/// u = cx - f Y / X, v = cy - f Z / X.
inline CameraModel pinhole(float f = 100.0F, float cx = 50.0F, float cy = 50.0F, float w = 100.0F,
                           float h = 100.0F) {
  CameraModel camera;
  camera.velo_to_camera.rotation << 0.0F, -1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 1.0F, 0.0F, 0.0F;
  camera.projection << f, 0.0F, cx, 0.0F, 0.0F, f, cy, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F;
  camera.image_width_px = w;
  camera.image_height_px = h;
  return camera;
}

inline Box3 make_box(Vec3f center, Vec3f size, float yaw_rad = 0.0F) {
  Box3 box;
  box.center = center;
  box.size = size;
  box.yaw_rad = yaw_rad;
  return box;
}

inline Box3 cube(float x, float y, float z, float side) { return make_box(Vec3f(x, y, z), Vec3f(side, side, side)); }

inline cluster::Cluster cluster_with_box(const Box3& box) {
  cluster::Cluster c;
  c.box = box;
  c.centroid = box.center;
  c.count = 100;
  return c;
}

inline Box2 rect(float x1, float y1, float x2, float y2) {
  Box2 b;
  b.x1 = x1;
  b.y1 = y1;
  b.x2 = x2;
  b.y2 = y2;
  return b;
}

/// CHECKs each side of got against (x1, y1, x2, y2) within tol.
inline void check_rect(const Box2& got, float x1, float y1, float x2, float y2, float tol) {
  CHECK(got.x1 == Approx(x1).margin(tol));
  CHECK(got.y1 == Approx(y1).margin(tol));
  CHECK(got.x2 == Approx(x2).margin(tol));
  CHECK(got.y2 == Approx(y2).margin(tol));
}

inline Detection2D detection(Box2 box, std::int32_t class_id, float score) {
  Detection2D d;
  d.box = box;
  d.class_id = class_id;
  d.score = score;
  return d;
}

/// Annotator with its storage.
struct AnnotatorFixture : otl::posix::ArenaOwned<Annotator> {
  explicit AnnotatorFixture(const AnnotatorConfig& config = AnnotatorConfig{})
      : ArenaOwned(config), annotator(object) {}
  Annotator& annotator;
};

/// Discriminator plus a batch of config.max_samples_per_frame rows.
struct DiscriminatorFixture {
  explicit DiscriminatorFixture(const DiscriminatorConfig& config)
      : buffer(Discriminator::required_bytes(config) + SampleBatch::required_bytes(config)),
        arena(buffer.data(), buffer.size()) {
    status = discriminator.init(config, arena);
    batch_status = batch.init(arena, config);
  }
  std::vector<unsigned char> buffer;
  Arena arena;
  Discriminator discriminator;
  SampleBatch batch;
  Status status = Status::not_initialized;
  Status batch_status = Status::not_initialized;
};

inline Annotation annotation(std::int32_t class_id, float score, float iou_value = 0.0F) {
  Annotation a;
  a.class_id = class_id;
  a.detection_score = score;
  a.iou = iou_value;
  return a;
}

}  // namespace otl::label::test

#include "otl/label/self_test.hpp"

#include <cmath>

#include "otl/label/annotator.hpp"
#include "otl/label/camera.hpp"
#include "otl/label/discriminator.hpp"
#include "otl/label/sample_selector.hpp"
#include "otl/label/size_template.hpp"

namespace otl::label {
namespace {

bool near(float a, float b, float tol) noexcept { return std::fabs(a - b) <= tol; }

/// Pinhole f = 100 px, principal point (50, 50), 100 x 100 image; LiDAR x forward -> camera z.
CameraModel pinhole() noexcept {
  CameraModel camera;
  camera.velo_to_camera.rotation << 0.0F, -1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 1.0F, 0.0F, 0.0F;
  camera.projection << 100.0F, 0.0F, 50.0F, 0.0F, 0.0F, 100.0F, 50.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F;
  camera.image_width_px = 100.0F;
  camera.image_height_px = 100.0F;
  return camera;
}

Box3 cube(float x, float y, float side) noexcept {
  Box3 box;
  box.center = Vec3f(x, y, 0.0F);
  box.size = Vec3f(side, side, side);
  return box;
}

/// 2 m cube at 10 m: its near face (z = 9) spans +-1 m -> 50 +- 100/9 px.
bool projection_ok() noexcept {
  Box2 r;
  if (!project_box(cube(10.0F, 0.0F, 2.0F), pinhole(), 0.1F, r)) return false;
  const float e = 100.0F / 9.0F;
  return near(r.x1, 50.0F - e, 1e-3F) && near(r.x2, 50.0F + e, 1e-3F) && near(r.y1, 50.0F - e, 1e-3F) &&
         near(r.y2, 50.0F + e, 1e-3F);
}

/// Behind: not projected.  Straddling the near plane z = 1: clipped, so its rectangle is the
/// near-plane cross-section (+-1 m at z = 1 -> 50 +- 100 px, clipped to the image).
bool clipping_ok() noexcept {
  Box2 r;
  const CameraModel camera = pinhole();
  if (project_box_visibility(cube(-10.0F, 0.0F, 2.0F), camera, 0.1F, r) != BoxVisibility::behind_camera) return false;
  if (!project_box(cube(1.0F, 0.0F, 2.0F), camera, 1.0F, r)) return false;
  return near(r.x1, 0.0F, 1e-4F) && near(r.x2, 100.0F, 1e-4F) && near(r.y1, 0.0F, 1e-4F) && near(r.y2, 100.0F, 1e-4F);
}

/// Two cubes side by side, one detection exactly on the first: the first wins it.
bool annotator_ok() noexcept {
  alignas(16) static unsigned char buffer[4096];
  AnnotatorConfig config;
  config.max_clusters = 4;
  config.max_detections = 4;
  config.max_candidates = 16;
  if (Annotator::required_bytes(config) > sizeof(buffer)) return false;
  Arena arena(buffer, sizeof(buffer));
  static Annotator annotator;
  if (annotator.init(config, arena) != Status::ok) return false;
  cluster::Cluster clusters[2];
  clusters[0].box = cube(10.0F, 0.0F, 2.0F);
  clusters[1].box = cube(10.0F, -0.5F, 2.0F);
  Detection2D detection;
  const CameraModel camera = pinhole();
  if (!project_box(clusters[0].box, camera, 0.1F, detection.box)) return false;
  detection.class_id = kCarClass;
  detection.score = 0.9F;
  Annotation out[2];
  if (annotator.annotate(Span<const cluster::Cluster>(clusters, 2), Span<const Detection2D>(&detection, 1), camera,
                         Span<Annotation>(out, 2)) != Status::ok) {
    return false;
  }
  return out[0].class_id == kCarClass && near(out[0].iou, 1.0F, 1e-6F) && out[1].class_id == kUnknownClass;
}

/// An unknown sample then p = 0.8: accepted (0.8 > 0.7), both samples out once, unknown delayed.
bool discriminator_ok() noexcept {
  alignas(16) static unsigned char buffer[4096];
  DiscriminatorConfig config;
  config.max_tracks = 2;
  config.max_pending_per_track = 2;
  config.feature_count = 2;
  config.max_samples_per_frame = 4;
  if (Discriminator::required_bytes(config) + SampleBatch::required_bytes(config) > sizeof(buffer)) return false;
  Arena arena(buffer, sizeof(buffer));
  static Discriminator discriminator;
  static SampleBatch batch;
  if (discriminator.init(config, arena) != Status::ok || batch.init(arena, config) != Status::ok) return false;
  const float features[2] = {1.0F, 2.0F};
  Annotation unknown;
  Annotation car;
  car.class_id = kCarClass;
  car.detection_score = 0.8F;
  if (discriminator.observe(7, 0, 0, unknown, features, batch) != Status::ok || batch.size() != 0) return false;
  batch.clear();
  if (discriminator.observe(7, 1, 3, car, features, batch) != Status::ok || batch.size() != 2) return false;
  return batch.info(0).delayed && batch.info(0).frame == 0 && !batch.info(1).delayed && batch.info(1).cluster == 3 &&
         batch.info(1).label == kCarClass && near(batch.info(1).probability, 0.8F, 1e-5F);
}

/// The reference preset keeps every cyclist and the same seed repeats its decisions.
bool selector_ok() noexcept {
  SampleSelector a;
  SampleSelector b;
  if (a.init(SampleSelectorConfig::reference_preset()) != Status::ok ||
      b.init(SampleSelectorConfig::reference_preset()) != Status::ok) {
    return false;
  }
  for (int i = 0; i < 64; ++i) {
    const std::int32_t c = i % 3;
    const bool kept = a.keep(c);
    if (kept != b.keep(c) || (c == kCyclistClass && !kept)) return false;
  }
  return a.kept(kCarClass) < a.offered(kCarClass);
}

bool size_template_ok() noexcept {
  const SizeTemplateConfig config;
  Box3 car;
  car.size = Vec3f(3.9F, 1.6F, 1.3F);
  Box3 pedestrian;
  pedestrian.size = Vec3f(0.8F, 0.7F, 1.6F);
  Box3 cyclist;
  cyclist.size = Vec3f(0.6F, 1.8F, 1.5F);  // width first: the order of the two sizes does not matter
  return classify_by_size(car, config) == kCarClass && classify_by_size(pedestrian, config) == kPedestrianClass &&
         classify_by_size(cyclist, config) == kCyclistClass;
}

}  // namespace

std::uint32_t self_test() noexcept {
  std::uint32_t failures = 0;
  if (!projection_ok()) failures |= kLabelSelfTestProjection;
  if (!clipping_ok()) failures |= kLabelSelfTestClipping;
  if (!annotator_ok()) failures |= kLabelSelfTestAnnotator;
  if (!discriminator_ok()) failures |= kLabelSelfTestDiscriminator;
  if (!selector_ok()) failures |= kLabelSelfTestSelector;
  if (!size_template_ok()) failures |= kLabelSelfTestSizeTemplate;
  return failures;
}

}  // namespace otl::label

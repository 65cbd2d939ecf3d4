#include "otl/pipeline/self_test.hpp"

#include "otl/pipeline/pipeline.hpp"

namespace otl::pipeline {
namespace {

constexpr std::size_t kMaxPoints = 2048;
constexpr int kFrames = 12;
constexpr std::size_t kBufferBytes = 1536U * 1024U;

/// The smallest configuration that still runs every stage: 4 trees of 63 nodes, 16
/// clusters, 8 tracks, no ground removal (the built-in scene has no ground).
PipelineConfig small_config() noexcept {
  PipelineConfig c = PipelineConfig::paper();
  c.preprocess.max_input_points = kMaxPoints;
  c.preprocess.remove_ground = false;
  c.cluster.max_input_points = kMaxPoints;
  c.cluster.max_clusters = 16;
  c.cluster.min_points = 10;
  c.annotator.max_clusters = 16;
  c.annotator.max_detections = 8;
  c.annotator.max_candidates = 32;
  c.tracker.max_tracks = 8;
  c.tracker.max_measurements = 16;
  c.discriminator.max_tracks = 8;
  c.discriminator.max_pending_per_track = 4;
  c.discriminator.max_samples_per_frame = 16;
  c.selection.balance = label::Balance::none;
  c.forest.num_trees = 4;
  c.forest.counter_threshold = 5;
  c.forest.memory_budget_bytes = orf::Forest::budget_for_leaf_slots(c.forest, 4 * 32);  // 32 leaves per tree
  return c;
}

label::CameraModel camera() noexcept {
  label::CameraModel cam;
  cam.velo_to_camera.rotation << 0.0F, -1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 1.0F, 0.0F, 0.0F;
  cam.projection << 500.0F, 0.0F, 500.0F, 0.0F, 0.0F, 500.0F, 150.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F;
  cam.image_width_px = 1000.0F;
  cam.image_height_px = 300.0F;
  return cam;
}

/// Two objects: a car-sized box at (12 + 0.2 t, 3) and a pedestrian-sized one at (9, -3 + 0.1 t).
Box3 object_box(int object, int frame) noexcept {
  Box3 b;
  const float t = static_cast<float>(frame);
  b.center = object == 0 ? Vec3f(12.0F + 0.2F * t, 3.0F, -0.9F) : Vec3f(9.0F, -3.0F + 0.1F * t, -0.85F);
  b.size = object == 0 ? Vec3f(4.0F, 1.8F, 1.5F) : Vec3f(0.6F, 0.6F, 1.7F);
  return b;
}

/// The box's four side faces on a 0.15 m lattice.
std::size_t box_points(const Box3& b, float intensity, PointXYZI* out, std::size_t room) noexcept {
  std::size_t n = 0;
  const Vec3f lo = b.center - 0.5F * b.size;
  const Vec3f hi = b.center + 0.5F * b.size;
  const auto add = [&](float x, float y, float z) {
    if (n < room) out[n++] = PointXYZI{x, y, z, intensity};
  };
  for (float z = lo.z() + 0.05F; z < hi.z(); z += 0.15F) {
    for (float x = lo.x(); x <= hi.x(); x += 0.15F) {
      add(x, lo.y(), z);
      add(x, hi.y(), z);
    }
    for (float y = lo.y(); y <= hi.y(); y += 0.15F) {
      add(lo.x(), y, z);
      add(hi.x(), y, z);
    }
  }
  return n;
}

}  // namespace

std::uint32_t self_test() noexcept {
  alignas(64) static unsigned char buffer[kBufferBytes];
  static PointXYZI points[kMaxPoints];
  static Pipeline pipeline;
  const PipelineConfig config = small_config();
  Arena arena(buffer, sizeof(buffer));
  if (Pipeline::required_bytes(config) > sizeof(buffer) || pipeline.init(config, arena) != Status::ok) {
    return kPipelineSelfTestInit;
  }
  const label::CameraModel cam = camera();
  std::uint32_t failures = 0;
  bool labelled_both = true;
  bool accepted = false;
  bool predicted = false;
  for (int frame = 0; frame < kFrames; ++frame) {
    label::Detection2D detections[2];
    std::size_t n = 0;
    for (int object = 0; object < 2; ++object) {
      const Box3 box = object_box(object, frame);
      n += box_points(box, object == 0 ? 0.6F : 0.3F, points + n, kMaxPoints - n);
      if (!label::project_box(box, cam, 0.1F, detections[object].box)) failures |= kPipelineSelfTestLabels;
      detections[object].class_id = object;  // 0 car, 1 pedestrian
      detections[object].score = 0.9F;
    }
    Frame f;
    f.points = PointView(points, n);
    f.timestamp_s = 0.1 * frame;
    f.index = static_cast<std::uint32_t>(frame);
    f.detections = Span<const label::Detection2D>(detections, 2);
    f.camera = &cam;
    if (pipeline.step(f) != Status::ok) failures |= kPipelineSelfTestStep;
    if (pipeline.clusters().size() != 2) failures |= kPipelineSelfTestClusters;
    std::size_t labelled = 0;
    for (const ClusterOutput& c : pipeline.clusters()) {
      labelled += c.annotation.class_id != label::kUnknownClass ? 1U : 0U;
      predicted = predicted || c.predicted_class != label::kUnknownClass;
    }
    labelled_both = labelled_both && labelled == 2;
    for (const TrackOutput& t : pipeline.tracks()) accepted = accepted || t.accepted_class != label::kUnknownClass;
  }
  if (!labelled_both || !accepted) failures |= kPipelineSelfTestLabels;
  if (pipeline.forest().stats().samples_learned == 0 || !predicted) failures |= kPipelineSelfTestLearning;
  alignas(8) static std::uint8_t model[16384];
  std::size_t written = 0;
  if (pipeline.compact_model_bytes() > sizeof(model) ||
      pipeline.write_compact_model(ByteSpan(model, sizeof(model)), written) != Status::ok || written == 0) {
    failures |= kPipelineSelfTestModel;
  }
  return failures;
}

}  // namespace otl::pipeline

// otl_pipeline_*: the pipeline handle in a caller buffer, the frame step and the read-out.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>

#include "capi_internal.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/span.hpp"

namespace otl::capi {
namespace {

using pipeline::Pipeline;
using pipeline::PipelineConfig;

static_assert(alignof(otl_pipeline) <= OTL_PIPELINE_ALIGNMENT, "OTL_PIPELINE_ALIGNMENT too small for the handle");
constexpr std::uint32_t kPackedStride = sizeof(PointXYZI);
static_assert(kPackedStride == 16 && sizeof(float) == 4, "packed points are float x, y, z, intensity");

bool aligned(const void* p, std::size_t alignment) noexcept {
  return reinterpret_cast<std::uintptr_t>(p) % alignment == 0;
}

/// Bytes past the handle: the pipeline's arena and the two staging arrays.
std::size_t arena_bytes(const PipelineConfig& config, const otl_config& cfg) noexcept {
  return Pipeline::required_bytes(config) + Arena::bytes_for<PointXYZI>(cfg.max_strided_points) +
         Arena::bytes_for<label::Detection2D>(std::size_t{config.annotator.max_detections} + 1U);
}

void to_mat3(const float (&rows)[9], Mat3f& m) noexcept {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = rows[3 * r + c];
  }
}

RigidTransform to_transform(const float (&rotation)[9], const float (&translation)[3]) noexcept {
  RigidTransform t;
  to_mat3(rotation, t.rotation);
  t.translation = Vec3f(translation[0], translation[1], translation[2]);
  return t;
}

label::CameraModel to_camera(const otl_camera& c) noexcept {
  label::CameraModel camera;
  camera.velo_to_camera = to_transform(c.velo_to_camera_rotation, c.velo_to_camera_translation_m);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 4; ++col) camera.projection(r, col) = c.projection[4 * r + col];
  }
  camera.image_width_px = c.image_width_px;
  camera.image_height_px = c.image_height_px;
  return camera;
}

/// The frame's points as a packed view: in place when packed, else copied into staging
/// (capped at its capacity; capped = true then).
otl_status point_view(otl_pipeline& h, const otl_points& in, PointView& out, bool& capped) noexcept {
  capped = false;
  if (in.count == 0) {
    out = PointView();
    return OTL_OK;
  }
  if (in.data == nullptr) return OTL_NULL_POINTER;
  if (in.stride_bytes < kPackedStride || in.stride_bytes % 4U != 0) return OTL_INVALID_ARGUMENT;
  if (!aligned(in.data, alignof(float))) return OTL_MISALIGNED;
  if (in.stride_bytes == kPackedStride) {
    out = PointView(static_cast<const PointXYZI*>(in.data), in.count);
    return OTL_OK;
  }
  if (h.strided_capacity == 0) return OTL_INVALID_ARGUMENT;  // strided input not configured
  const std::uint32_t n = in.count < h.strided_capacity ? in.count : h.strided_capacity;
  const unsigned char* record = static_cast<const unsigned char*>(in.data);
  for (std::uint32_t i = 0; i < n; ++i, record += in.stride_bytes) {
    std::memcpy(&h.strided_points[i], record, sizeof(PointXYZI));
  }
  capped = n < in.count;
  out = PointView(h.strided_points, n);
  return OTL_OK;
}

}  // namespace

otl_status check_handle(const otl_pipeline* p) noexcept {
  if (p == nullptr) return OTL_NULL_POINTER;
  if (!aligned(p, OTL_PIPELINE_ALIGNMENT)) return OTL_MISALIGNED;
  if (p->magic != kPipelineMagic) return OTL_NOT_INITIALIZED;
  return OTL_OK;
}

}  // namespace otl::capi

using namespace otl;  // NOLINT: the extern "C" bodies below speak the library's types
using otl::capi::check_handle;
using otl::capi::to_c;

extern "C" {

size_t otl_pipeline_required_bytes(const otl_config* cfg) {
  pipeline::PipelineConfig config;
  if (cfg == nullptr || capi::to_pipeline_config(*cfg, config) != Status::ok) return 0;
  return sizeof(otl_pipeline) + capi::arena_bytes(config, *cfg);
}

otl_status otl_pipeline_init(void* buffer, size_t size, const otl_config* cfg, otl_pipeline** out) {
  if (out == nullptr) return OTL_NULL_POINTER;
  *out = nullptr;
  if (buffer == nullptr || cfg == nullptr) return OTL_NULL_POINTER;
  if (!capi::aligned(buffer, OTL_PIPELINE_ALIGNMENT)) return OTL_MISALIGNED;
  // A failed init leaves no usable handle behind, also where an earlier init succeeded: the
  // magic word (the handle's first member) is cleared before anything else can fail.
  if (size >= sizeof(std::uint32_t)) std::memset(buffer, 0, sizeof(std::uint32_t));
  pipeline::PipelineConfig config;
  if (capi::to_pipeline_config(*cfg, config) != Status::ok) return OTL_INVALID_CONFIG;
  if (size < otl_pipeline_required_bytes(cfg)) return OTL_BUFFER_TOO_SMALL;

  otl_pipeline* h = ::new (buffer) otl_pipeline();
  unsigned char* const bytes = static_cast<unsigned char*>(buffer);
  Arena arena(bytes + sizeof(otl_pipeline), size - sizeof(otl_pipeline));
  const Status s = h->pipeline.init(config, arena);
  if (s != Status::ok) return to_c(s);
  h->strided_capacity = cfg->max_strided_points;
  h->strided_points = arena.allocate<PointXYZI>(h->strided_capacity);
  h->detection_capacity = config.annotator.max_detections + 1U;
  h->detections = arena.allocate<label::Detection2D>(h->detection_capacity);
  if ((h->strided_capacity > 0 && h->strided_points == nullptr) || h->detections == nullptr) {
    return OTL_BUFFER_TOO_SMALL;  // required_bytes() covers both: unreachable unless it is wrong
  }
  h->magic = capi::kPipelineMagic;
  *out = h;
  return OTL_OK;
}

otl_status otl_pipeline_step(otl_pipeline* p, const otl_frame* frame) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (frame == nullptr) return OTL_NULL_POINTER;
  if (frame->detection_count > 0 && frame->detections == nullptr) return OTL_NULL_POINTER;
  if (!capi::aligned(frame->detections, alignof(float)) || !capi::aligned(frame->camera, alignof(float)) ||
      !capi::aligned(frame->sensor_to_world, alignof(float))) {
    return OTL_MISALIGNED;
  }
  pipeline::Frame f;
  bool capped = false;
  const otl_status points = capi::point_view(*p, frame->points, f.points, capped);
  if (points != OTL_OK) return points;

  const std::uint32_t n = frame->detection_count < p->detection_capacity ? frame->detection_count : p->detection_capacity;
  for (std::uint32_t i = 0; i < n; ++i) {
    const otl_detection& d = frame->detections[i];
    label::Detection2D& out = p->detections[i];
    out.box = Box2{d.x1_px, d.y1_px, d.x2_px, d.y2_px};
    out.class_id = d.class_id;
    out.score = d.score;
  }
  label::CameraModel camera;
  if (frame->camera != nullptr) camera = capi::to_camera(*frame->camera);
  RigidTransform pose;
  if (frame->sensor_to_world != nullptr) {
    pose = capi::to_transform(frame->sensor_to_world->rotation, frame->sensor_to_world->translation_m);
  }
  f.timestamp_s = frame->timestamp_s;
  f.index = frame->index;
  f.sensor_to_world = frame->sensor_to_world != nullptr ? &pose : nullptr;
  f.detections = Span<const label::Detection2D>(p->detections, n);
  f.camera = frame->camera != nullptr ? &camera : nullptr;

  Status s = p->pipeline.step(f);
  p->extra_flags = 0;
  if (capped && (p->pipeline.flags() & pipeline::kFrameRefused) == 0) {
    p->extra_flags = pipeline::kFramePointsCapped;
    if (s == Status::ok) s = Status::capacity_exceeded;
  }
  return to_c(s);
}

otl_status otl_pipeline_learn(otl_pipeline* p) {
  const otl_status handle = check_handle(p);
  return handle != OTL_OK ? handle : to_c(p->pipeline.learn());
}

otl_status otl_pipeline_reset(otl_pipeline* p) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  p->pipeline.reset();
  return OTL_OK;
}

otl_status otl_pipeline_set_learning(otl_pipeline* p, bool enabled) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  p->pipeline.set_learning_enabled(enabled);
  return OTL_OK;
}

otl_status otl_pipeline_frame_flags(const otl_pipeline* p, uint32_t* flags) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (flags == nullptr) return OTL_NULL_POINTER;
  *flags = p->pipeline.flags() | p->extra_flags;
  return OTL_OK;
}

otl_status otl_pipeline_clusters(const otl_pipeline* p, otl_cluster* out, uint32_t capacity, uint32_t* count) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (count == nullptr || (out == nullptr && capacity > 0)) return OTL_NULL_POINTER;
  if (!capi::aligned(out, alignof(otl_cluster))) return OTL_MISALIGNED;
  const Span<const pipeline::ClusterOutput> clusters = p->pipeline.clusters();
  *count = static_cast<std::uint32_t>(clusters.size());
  if (out == nullptr) return OTL_OK;  // a count query
  for (std::size_t i = 0; i < clusters.size() && i < capacity; ++i) {
    const pipeline::ClusterOutput& c = clusters[i];
    otl_cluster& o = out[i];
    for (int k = 0; k < 3; ++k) {
      o.center_m[k] = c.cluster.box.center[k];
      o.size_m[k] = c.cluster.box.size[k];
      o.centroid_m[k] = c.cluster.centroid[k];
    }
    o.yaw_rad = c.cluster.box.yaw_rad;
    o.point_count = c.cluster.count;
    o.camera_class = c.annotation.class_id;
    o.track_id = c.track_id;
    o.predicted_class = c.predicted_class;
    o.confidence = c.confidence;
    for (std::size_t k = 0; k < OTL_CLASS_COUNT; ++k) o.distribution[k] = c.distribution[k];
  }
  return capacity < *count ? OTL_BUFFER_TOO_SMALL : OTL_OK;
}

otl_status otl_pipeline_tracks(const otl_pipeline* p, otl_track* out, uint32_t capacity, uint32_t* count) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (count == nullptr || (out == nullptr && capacity > 0)) return OTL_NULL_POINTER;
  if (!capi::aligned(out, alignof(otl_track))) return OTL_MISALIGNED;
  const Span<const pipeline::TrackOutput> tracks = p->pipeline.tracks();
  *count = static_cast<std::uint32_t>(tracks.size());
  if (out == nullptr) return OTL_OK;  // a count query
  for (std::size_t i = 0; i < tracks.size() && i < capacity; ++i) {
    const pipeline::TrackOutput& t = tracks[i];
    otl_track& o = out[i];
    o.id = t.track.id;
    o.position_m[0] = t.track.position.x();
    o.position_m[1] = t.track.position.y();
    o.speed_mps = t.track.speed_mps;
    o.yaw_rad = t.track.yaw_rad;
    o.cluster = t.cluster;
    o.accepted_class = t.accepted_class;
    o.probability = t.probability;
    o.predicted_class = t.predicted_class;
    o.confidence = t.confidence;
  }
  return capacity < *count ? OTL_BUFFER_TOO_SMALL : OTL_OK;
}

otl_status otl_pipeline_cluster_features(const otl_pipeline* p, uint32_t cluster, float* out, uint32_t capacity) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (out == nullptr) return OTL_NULL_POINTER;
  if (!capi::aligned(out, alignof(float))) return OTL_MISALIGNED;
  const Span<const pipeline::ClusterOutput> clusters = p->pipeline.clusters();
  if (cluster >= clusters.size() || clusters[cluster].descriptor_status != Status::ok) return OTL_NOT_FOUND;
  const Span<const float> features = p->pipeline.features(cluster);
  if (capacity < features.size()) return OTL_BUFFER_TOO_SMALL;
  for (std::size_t i = 0; i < features.size(); ++i) out[i] = features[i];
  return OTL_OK;
}

otl_status otl_pipeline_samples_learned(const otl_pipeline* p, uint64_t* samples) {
  const otl_status handle = check_handle(p);
  if (handle != OTL_OK) return handle;
  if (samples == nullptr) return OTL_NULL_POINTER;
  *samples = p->pipeline.forest().stats().samples_learned;
  return OTL_OK;
}

}  // extern "C"
